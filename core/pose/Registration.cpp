// GCC 12 warns (-Warray-bounds, a false positive) inside Eigen's SSE loads in umeyama(), which
// PCL's ICP instantiates here. The warning is issued after inlining, at a location in the first
// include of xmmintrin.h, so only a pragma ahead of every include silences it.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "pose/Registration.h"

#include <cmath>
#include <cstdio>
#include <exception>

#include <pcl/common/transforms.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

namespace lasergrasp::core {

namespace {

using Point = pcl::PointXYZRGB;
using Cloud = pcl::PointCloud<Point>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

constexpr int kThreads = 2;  // the machine has two cores shared with the rest of the pipeline

/// The finite points only. Done by hand because pcl::removeNaNFromPointCloud trusts is_dense,
/// and a cloud from outside may claim to be dense while holding NaN or infinite coordinates.
Cloud::Ptr finitePoints(const CloudXYZRGB& in) {
    auto out = std::make_shared<Cloud>();
    out->reserve(in.size());
    for (const auto& p : in.points) {
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out->push_back(p);
    }
    out->is_dense = true;
    return out;
}

Cloud::Ptr downsample(const Cloud::ConstPtr& in, double leaf) {
    auto out = std::make_shared<Cloud>();
    pcl::VoxelGrid<Point> grid;
    grid.setInputCloud(in);
    const auto l = float(leaf);
    grid.setLeafSize(l, l, l);
    grid.filter(*out);
    return out;
}

Normals::Ptr estimateNormals(const Cloud::ConstPtr& cloud, double radius) {
    auto normals = std::make_shared<Normals>();
    pcl::NormalEstimationOMP<Point, pcl::Normal> ne(kThreads);
    ne.setInputCloud(cloud);
    ne.setSearchMethod(std::make_shared<pcl::search::KdTree<Point>>());
    ne.setRadiusSearch(radius);
    ne.compute(*normals);
    return normals;
}

Features::Ptr estimateFpfh(const Cloud::ConstPtr& cloud, const Normals::ConstPtr& normals,
                           double radius) {
    auto features = std::make_shared<Features>();
    pcl::FPFHEstimationOMP<Point, pcl::Normal, pcl::FPFHSignature33> fe(kThreads);
    fe.setInputCloud(cloud);
    fe.setInputNormals(normals);
    fe.setSearchMethod(std::make_shared<pcl::search::KdTree<Point>>());
    fe.setRadiusSearch(radius);
    fe.compute(*features);
    return features;
}

/// Why a settings value cannot work, or "" when they all can (hand-built settings skip the
/// parameter table's range checks).
std::string invalidSettings(const RegistrationSettings& s) {
    if (!(s.voxelLeafM > 0.0)) return "voxel leaf must be positive";
    if (!(s.normalRadiusM > 0.0) || !(s.fpfhRadiusM > 0.0)) return "radii must be positive";
    if (s.coarseIterations < 1 || s.coarseRandomness < 1) return "coarse iterations < 1";
    if (!(s.coarseMaxDistanceM > 0.0) || !(s.icpMaxDistanceM > 0.0) || !(s.inlierDistanceM > 0.0))
        return "distances must be positive";
    return "";
}

std::string pointsStatus(const char* which, int points, int minimum) {
    return std::string(which) + ": " + std::to_string(points) +
           " points after removing non-finite ones and downsampling, need at least " +
           std::to_string(minimum);
}

/// Inlier RMSE and ratio of `source` (already transformed) against the target's k-d tree.
void measureFitness(const Cloud& source, const pcl::search::KdTree<Point>& tree, double inlier,
                    RegistrationResult& r) {
    std::vector<int> index(1);
    std::vector<float> sqDist(1);
    double sum = 0.0;
    int inliers = 0;
    const double inlierSq = inlier * inlier;
    for (const auto& p : source.points) {
        if (tree.nearestKSearch(p, 1, index, sqDist) == 1 && sqDist[0] <= inlierSq) {
            sum += sqDist[0];
            ++inliers;
        }
    }
    r.inlierRatio = source.empty() ? 0.0 : double(inliers) / double(source.size());
    r.inlierRmseM = inliers > 0 ? std::sqrt(sum / inliers) : 0.0;
}

std::string fitnessText(const RegistrationResult& r) {
    char text[96];
    std::snprintf(text, sizeof text, "inlier RMSE %.2f mm, inlier ratio %.2f",
                  r.inlierRmseM * 1000.0, r.inlierRatio);
    return text;
}

RegistrationResult registerUnchecked(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                     const RegistrationSettings& s) {
    RegistrationResult r;
    if (const auto why = invalidSettings(s); !why.empty()) {
        r.status = "invalid registration settings: " + why;
        return r;
    }
    auto& t = r.timings;
    Cloud::Ptr targetFull = finitePoints(target);
    Cloud::Ptr src, tgt;
    timeStage(t, "downsample", [&] {
        src = downsample(finitePoints(source), s.voxelLeafM);
        tgt = downsample(targetFull, s.voxelLeafM);
    });
    r.sourcePoints = int(src->size());
    r.targetPoints = int(tgt->size());
    if (r.sourcePoints < s.minPoints) {
        r.status = pointsStatus("source", r.sourcePoints, s.minPoints);
        return r;
    }
    if (r.targetPoints < s.minPoints) {
        r.status = pointsStatus("target", r.targetPoints, s.minPoints);
        return r;
    }

    Normals::Ptr srcNormals, tgtNormals;
    timeStage(t, "normals", [&] {
        srcNormals = estimateNormals(src, s.normalRadiusM);
        tgtNormals = estimateNormals(tgt, s.normalRadiusM);
    });
    Features::Ptr srcFeatures, tgtFeatures;
    timeStage(t, "features", [&] {
        srcFeatures = estimateFpfh(src, srcNormals, s.fpfhRadiusM);
        tgtFeatures = estimateFpfh(tgt, tgtNormals, s.fpfhRadiusM);
    });

    Cloud aligned;
    const bool coarseOk = timeStage(t, "coarse", [&] {
        pcl::SampleConsensusPrerejective<Point, Point, pcl::FPFHSignature33> sac;
        sac.setInputSource(src);
        sac.setSourceFeatures(srcFeatures);
        sac.setInputTarget(tgt);
        sac.setTargetFeatures(tgtFeatures);
        sac.setMaximumIterations(s.coarseIterations);
        sac.setNumberOfSamples(3);  // the minimum for a rigid transform: fastest to hit inliers
        sac.setCorrespondenceRandomness(s.coarseRandomness);
        sac.setSimilarityThreshold(float(s.coarseSimilarity));
        sac.setMaxCorrespondenceDistance(s.coarseMaxDistanceM);
        sac.setInlierFraction(float(s.coarseInlierFraction));
        sac.align(aligned);
        r.coarseTransform = sac.getFinalTransformation();
        return sac.hasConverged();
    });
    r.transform = r.coarseTransform;
    if (!coarseOk) {
        r.status = "coarse alignment failed: no sample reached an inlier fraction of " +
                   std::to_string(s.coarseInlierFraction).substr(0, 4) + " in " +
                   std::to_string(s.coarseIterations) + " iterations";
        return r;
    }

    // ICP and the fitness share one k-d tree of the full-resolution target.
    auto targetTree = std::make_shared<pcl::search::KdTree<Point>>();
    targetTree->setInputCloud(targetFull);
    bool icpOk = true;
    if (s.icpEnabled) {
        icpOk = timeStage(t, "icp", [&] {
            pcl::IterativeClosestPoint<Point, Point> icp;
            icp.setInputSource(src);
            icp.setInputTarget(targetFull);
            icp.setSearchMethodTarget(targetTree, true);
            icp.setMaxCorrespondenceDistance(s.icpMaxDistanceM);
            icp.setMaximumIterations(s.icpIterations);
            // Only mutual nearest neighbours pair up: with a partial target, source points
            // without a counterpart would otherwise drag the model towards the cut edge.
            icp.setUseReciprocalCorrespondences(true);
            icp.setTransformationEpsilon(1e-9);  // stop once a step moves less than ~30 um
            icp.align(aligned, r.coarseTransform);
            if (icp.hasConverged()) r.transform = icp.getFinalTransformation();
            return icp.hasConverged();
        });
    }
    timeStage(t, "fitness", [&] {
        Cloud moved;
        pcl::transformPointCloud(*src, moved, r.transform);
        measureFitness(moved, *targetTree, s.inlierDistanceM, r);
    });
    r.converged = icpOk;
    r.status = (icpOk ? std::string("registered: ") : "ICP did not converge, coarse pose kept: ") +
               fitnessText(r);
    return r;
}

}  // namespace

RegistrationSettings RegistrationSettings::fromParameters(const ParameterSet& p) {
    RegistrationSettings s;
    s.voxelLeafM = p.getDouble("pose.registration.voxel_leaf_m");
    s.minPoints = p.getInt("pose.registration.min_points");
    s.normalRadiusM = p.getDouble("pose.registration.normal_radius_m");
    s.fpfhRadiusM = p.getDouble("pose.registration.fpfh_radius_m");
    s.coarseIterations = p.getInt("pose.registration.coarse_iterations");
    s.coarseRandomness = p.getInt("pose.registration.coarse_randomness");
    s.coarseSimilarity = p.getDouble("pose.registration.coarse_similarity");
    s.coarseInlierFraction = p.getDouble("pose.registration.coarse_inlier_fraction");
    s.coarseMaxDistanceM = p.getDouble("pose.registration.coarse_max_distance_m");
    s.icpEnabled = p.getBool("pose.registration.icp_enabled");
    s.icpIterations = p.getInt("pose.registration.icp_iterations");
    s.icpMaxDistanceM = p.getDouble("pose.registration.icp_max_distance_m");
    s.inlierDistanceM = p.getDouble("pose.registration.inlier_distance_m");
    return s;
}

RegistrationResult registerClouds(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                  const RegistrationSettings& settings) {
    try {
        return registerUnchecked(source, target, settings);
    } catch (const std::exception& e) {  // PCL throws on some degenerate inputs; never crash
        RegistrationResult r;
        r.status = std::string("registration failed: ") + e.what();
        return r;
    }
}

}  // namespace lasergrasp::core
