// GCC 12 warns (-Warray-bounds, a false positive) inside Eigen's SSE loads in umeyama(), which
// PCL's SAC-IA instantiates here; see Registration.cpp.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "pose/KeypointRegistration.h"

#include <cmath>
#include <exception>
#include <string>

#include <pcl/common/io.h>
#include <pcl/correspondence.h>
#include <pcl/features/board.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/keypoints/sift_keypoint.h>
#include <pcl/recognition/cg/hough_3d.h>
#include <pcl/registration/ia_ransac.h>
#include <pcl/registration/transformation_estimation_svd.h>
#include <pcl/search/kdtree.h>

#include "pose/CloudPreparation.h"

namespace lasergrasp::core {

namespace {

using Point = pcl::PointXYZRGB;
using Cloud = CloudXYZRGB;
using Normals = pcl::PointCloud<pcl::Normal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;
using Frames = pcl::PointCloud<pcl::ReferenceFrame>;

/// One cloud's way through the stages.
struct Side {
    Cloud::Ptr points;       ///< finite, downsampled
    Normals::Ptr normals;    ///< of `points`
    Cloud::Ptr keypoints;    ///< SIFT3D keypoints
    Features::Ptr features;  ///< FPFH at the keypoints
    Frames::Ptr frames;      ///< BOARD frame at the keypoints
};

std::string invalidSettings(const KeypointSettings& s) {
    if (!(s.voxelLeafM > 0.0)) return "voxel leaf must be positive";
    if (!(s.normalRadiusM > 0.0) || !(s.fpfhRadiusM > 0.0) || !(s.lrfRadiusM > 0.0))
        return "radii must be positive";
    if (!(s.siftMinScaleM > 0.0) || s.siftOctaves < 1 || s.siftScalesPerOctave < 1 ||
        !(s.siftMinContrast >= 0.0))
        return "SIFT scales must be positive";
    if (!(s.maxDescriptorDistance > 0.0)) return "descriptor distance must be positive";
    if (!(s.houghBinSizeM > 0.0) || !(s.houghThreshold > 0.0)) return "Hough bin must be positive";
    if (s.sacIterations < 1 || s.sacRandomness < 1 || !(s.sacMaxCorrespondenceM > 0.0) ||
        !(s.sacMinSampleDistanceM >= 0.0) || !(s.inlierDistanceM > 0.0))
        return "SAC-IA iterations and distances must be positive";
    return "";
}

/// SIFT3D on the curvature: pcl::SIFTKeypoint reads a PointNormal's curvature as its intensity.
Cloud::Ptr siftKeypoints(const Cloud& points, const Normals& normals, const KeypointSettings& s) {
    auto withNormals = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
    withNormals->resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        auto& p = (*withNormals)[i];
        p.getVector3fMap() = points[i].getVector3fMap();
        p.getNormalVector3fMap() = normals[i].getNormalVector3fMap();
        p.curvature = normals[i].curvature;
    }
    pcl::SIFTKeypoint<pcl::PointNormal, pcl::PointWithScale> sift;
    sift.setInputCloud(withNormals);
    sift.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointNormal>>());
    sift.setScales(float(s.siftMinScaleM), s.siftOctaves, s.siftScalesPerOctave);
    sift.setMinimumContrast(float(s.siftMinContrast));
    pcl::PointCloud<pcl::PointWithScale> found;
    sift.compute(found);
    auto keypoints = std::make_shared<Cloud>();
    pcl::copyPointCloud(found, *keypoints);
    return keypoints;
}

Frames::Ptr boardAt(const Side& side, double radius) {
    auto frames = std::make_shared<Frames>();
    pcl::BOARDLocalReferenceFrameEstimation<Point, pcl::Normal, pcl::ReferenceFrame> rf;
    rf.setFindHoles(true);  // partial views: the border of a view is a hole, as in PCL's example
    rf.setRadiusSearch(radius);
    rf.setInputCloud(side.keypoints);
    rf.setInputNormals(side.normals);
    rf.setSearchSurface(side.points);
    rf.compute(*frames);
    return frames;
}

bool finiteFeature(const pcl::FPFHSignature33& f) {
    for (float v : f.histogram) {
        if (!std::isfinite(v)) return false;
    }
    return true;
}

bool finiteFrame(const pcl::ReferenceFrame& f) {
    for (float v : f.rf) {
        if (!std::isfinite(v)) return false;
    }
    return true;
}

/// Each source keypoint's nearest target keypoint in FPFH space, when within `maxDistance` and
/// both keypoints have a finite descriptor and local frame (Hough voting needs the frames).
pcl::CorrespondencesPtr matchFeatures(const Side& src, const Side& tgt, double maxDistance) {
    auto matches = std::make_shared<pcl::Correspondences>();
    pcl::KdTreeFLANN<pcl::FPFHSignature33> tree;
    tree.setInputCloud(tgt.features);  // its point representation skips non-finite descriptors
    pcl::Indices index(1);
    std::vector<float> sqDistance(1);
    const double maxSq = maxDistance * maxDistance;
    for (std::size_t i = 0; i < src.features->size(); ++i) {
        if (!finiteFeature((*src.features)[i]) || !finiteFrame((*src.frames)[i])) continue;
        if (tree.nearestKSearch((*src.features)[i], 1, index, sqDistance) != 1) continue;
        if (sqDistance[0] > maxSq || !finiteFrame((*tgt.frames)[index[0]])) continue;
        matches->emplace_back(int(i), index[0], sqDistance[0]);
    }
    return matches;
}

/// The largest group of correspondences that vote for one object centre in Hough space.
pcl::Correspondences largestHoughGroup(const Side& src, const Side& tgt,
                                       const pcl::CorrespondencesConstPtr& matches,
                                       const KeypointSettings& s) {
    pcl::Hough3DGrouping<Point, Point, pcl::ReferenceFrame, pcl::ReferenceFrame> hough;
    hough.setHoughBinSize(s.houghBinSizeM);
    hough.setHoughThreshold(s.houghThreshold);
    hough.setUseInterpolation(true);
    hough.setUseDistanceWeight(false);
    hough.setInputCloud(src.keypoints);
    hough.setInputRf(src.frames);
    hough.setSceneCloud(tgt.keypoints);
    hough.setSceneRf(tgt.frames);
    hough.setModelSceneCorrespondences(matches);
    std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> transforms;
    std::vector<pcl::Correspondences> groups;
    hough.recognize(transforms, groups);
    pcl::Correspondences largest;
    for (auto& g : groups) {
        if (g.size() > largest.size()) largest = std::move(g);
    }
    return largest;
}

/// `cloud`'s elements at the given side of each correspondence, in correspondence order.
template <typename CloudT>
typename CloudT::Ptr pick(const CloudT& cloud, const pcl::Correspondences& group, bool query) {
    auto out = std::make_shared<CloudT>();
    out->reserve(group.size());
    for (const auto& c : group) out->push_back(cloud[query ? c.index_query : c.index_match]);
    return out;
}

/// Refits `transform` by least squares to the grouped correspondences it explains (within the
/// SAC-IA truncation distance). SAC-IA keeps the transform of its best three-keypoint sample, and
/// a keypoint sits on a voxel centroid, off its counterpart by up to half a leaf; the refit
/// averages that error over the whole group. False when fewer than three fit.
bool refitToInliers(const Side& src, const Side& tgt, const pcl::Correspondences& group,
                    const KeypointSettings& s, Eigen::Matrix4f& transform) {
    pcl::Correspondences inliers;
    const Eigen::Affine3f moved(transform);
    const float maxDistance = float(s.sacMaxCorrespondenceM);
    for (const auto& c : group) {
        const Eigen::Vector3f p = moved * (*src.keypoints)[c.index_query].getVector3fMap();
        if ((p - (*tgt.keypoints)[c.index_match].getVector3fMap()).norm() <= maxDistance)
            inliers.push_back(c);
    }
    if (inliers.size() < 3) return false;
    pcl::registration::TransformationEstimationSVD<Point, Point> svd;
    svd.estimateRigidTransformation(*src.keypoints, *tgt.keypoints, inliers, transform);
    return true;
}

std::string countStatus(const char* which, int count, const char* what, int minimum) {
    return std::string(which) + ": " + std::to_string(count) + " " + what + ", need at least " +
           std::to_string(minimum);
}

RegistrationResult registerUnchecked(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                     const KeypointSettings& s) {
    RegistrationResult r;
    if (const auto why = invalidSettings(s); !why.empty()) {
        r.status = "invalid keypoint settings: " + why;
        return r;
    }
    auto& t = r.timings;
    const Cloud::Ptr targetFull = finitePoints(target);
    Side src, tgt;
    timeStage(t, "downsample", [&] {
        src.points = voxelDownsample(finitePoints(source), s.voxelLeafM);
        tgt.points = voxelDownsample(targetFull, s.voxelLeafM);
    });
    r.sourcePoints = int(src.points->size());
    r.targetPoints = int(tgt.points->size());
    const char* points = "points after removing non-finite ones and downsampling";
    if (r.sourcePoints < s.minPoints) {
        r.status = countStatus("source", r.sourcePoints, points, s.minPoints);
        return r;
    }
    if (r.targetPoints < s.minPoints) {
        r.status = countStatus("target", r.targetPoints, points, s.minPoints);
        return r;
    }

    timeStage(t, "normals", [&] {
        src.normals = estimateNormals(src.points, s.normalRadiusM);
        tgt.normals = estimateNormals(tgt.points, s.normalRadiusM);
    });
    timeStage(t, "keypoints", [&] {
        src.keypoints = siftKeypoints(*src.points, *src.normals, s);
        tgt.keypoints = siftKeypoints(*tgt.points, *tgt.normals, s);
    });
    r.sourceKeypoints = int(src.keypoints->size());
    r.targetKeypoints = int(tgt.keypoints->size());
    // Fewer keypoints than this cannot carry a consistent group (SAC-IA needs 3); falling back
    // to all points would hide that the object has too little curvature structure for SIFT3D.
    const int minKeypoints = std::max(s.minKeypoints, 3);
    if (r.sourceKeypoints < minKeypoints) {
        r.status = countStatus("source", r.sourceKeypoints, "SIFT3D keypoints", minKeypoints);
        return r;
    }
    if (r.targetKeypoints < minKeypoints) {
        r.status = countStatus("target", r.targetKeypoints, "SIFT3D keypoints", minKeypoints);
        return r;
    }

    timeStage(t, "features", [&] {
        src.features = estimateFpfh(src.keypoints, src.points, src.normals, s.fpfhRadiusM);
        tgt.features = estimateFpfh(tgt.keypoints, tgt.points, tgt.normals, s.fpfhRadiusM);
    });
    timeStage(t, "frames", [&] {
        src.frames = boardAt(src, s.lrfRadiusM);
        tgt.frames = boardAt(tgt, s.lrfRadiusM);
    });
    pcl::CorrespondencesPtr matches;
    timeStage(t, "correspondences",
              [&] { matches = matchFeatures(src, tgt, s.maxDescriptorDistance); });
    r.correspondences = int(matches->size());
    if (r.correspondences < 3) {
        r.status = countStatus("matching", r.correspondences,
                               "FPFH correspondences within the descriptor distance", 3);
        return r;
    }

    pcl::Correspondences group;
    timeStage(t, "grouping", [&] { group = largestHoughGroup(src, tgt, matches, s); });
    r.groupedCorrespondences = int(group.size());
    if (r.groupedCorrespondences < 3) {
        r.status = countStatus("Hough grouping", r.groupedCorrespondences,
                               "correspondences in the largest consistent group", 3);
        return r;
    }

    const bool aligned = timeStage(t, "alignment", [&] {
        pcl::SampleConsensusInitialAlignment<Point, Point, pcl::FPFHSignature33> sac;
        sac.setInputSource(pick(*src.keypoints, group, true));
        sac.setSourceFeatures(pick(*src.features, group, true));
        sac.setInputTarget(pick(*tgt.keypoints, group, false));
        sac.setTargetFeatures(pick(*tgt.features, group, false));
        sac.setNumberOfSamples(3);
        sac.setMinSampleDistance(float(s.sacMinSampleDistanceM));
        sac.setCorrespondenceRandomness(std::min(s.sacRandomness, r.groupedCorrespondences));
        sac.setMaxCorrespondenceDistance(s.sacMaxCorrespondenceM);
        sac.setMaximumIterations(s.sacIterations);
        Cloud moved;
        sac.align(moved);
        r.transform = sac.getFinalTransformation();
        return sac.hasConverged() && refitToInliers(src, tgt, group, s, r.transform);
    });
    r.coarseTransform = r.transform;
    if (!aligned) {
        r.status = "SAC-IA found no transform for the " + std::to_string(r.groupedCorrespondences) +
                   " grouped correspondences";
        return r;
    }
    timeStage(t, "fitness",
              [&] { measureFitness(*src.points, *targetFull, s.inlierDistanceM, r); });
    r.converged = true;
    r.status = "registered by " + std::to_string(r.groupedCorrespondences) + " of " +
               std::to_string(r.correspondences) + " keypoint matches: " + fitnessText(r);
    return r;
}

}  // namespace

KeypointSettings KeypointSettings::fromParameters(const ParameterSet& p) {
    KeypointSettings s;
    s.voxelLeafM = p.get(param::pose_keypoints_voxel_leaf_m);
    s.minPoints = p.get(param::pose_keypoints_min_points);
    s.normalRadiusM = p.get(param::pose_keypoints_normal_radius_m);
    s.siftMinScaleM = p.get(param::pose_keypoints_sift_min_scale_m);
    s.siftOctaves = p.get(param::pose_keypoints_sift_octaves);
    s.siftScalesPerOctave = p.get(param::pose_keypoints_sift_scales_per_octave);
    s.siftMinContrast = p.get(param::pose_keypoints_sift_min_contrast);
    s.minKeypoints = p.get(param::pose_keypoints_min_keypoints);
    s.fpfhRadiusM = p.get(param::pose_keypoints_fpfh_radius_m);
    s.maxDescriptorDistance = p.get(param::pose_keypoints_max_descriptor_distance);
    s.lrfRadiusM = p.get(param::pose_keypoints_lrf_radius_m);
    s.houghBinSizeM = p.get(param::pose_keypoints_hough_bin_size_m);
    s.houghThreshold = p.get(param::pose_keypoints_hough_threshold);
    s.sacIterations = p.get(param::pose_keypoints_sac_iterations);
    s.sacMinSampleDistanceM = p.get(param::pose_keypoints_sac_min_sample_distance_m);
    s.sacMaxCorrespondenceM = p.get(param::pose_keypoints_sac_max_correspondence_m);
    s.sacRandomness = p.get(param::pose_keypoints_sac_randomness);
    s.inlierDistanceM = p.get(param::pose_keypoints_inlier_distance_m);
    return s;
}

RegistrationResult registerByKeypoints(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                       const KeypointSettings& settings) {
    try {
        return registerUnchecked(source, target, settings);
    } catch (const std::exception& e) {  // PCL throws on some degenerate inputs; never crash
        RegistrationResult r;
        r.status = std::string("keypoint registration failed: ") + e.what();
        return r;
    }
}

}  // namespace lasergrasp::core
