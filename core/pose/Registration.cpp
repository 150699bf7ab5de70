// GCC 12 warns (-Warray-bounds, a false positive) inside Eigen's SSE loads in umeyama(), which
// PCL's ICP instantiates here. The warning is issued after inlining, at a location in the first
// include of xmmintrin.h, so only a pragma ahead of every include silences it.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include "pose/Registration.h"

#include "pose/CloudPreparation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

namespace lasergrasp::core {

namespace {

using Point = pcl::PointXYZRGB;
using Cloud = CloudXYZRGB;
using Normals = pcl::PointCloud<pcl::Normal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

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

/// ICP from r.coarseTransform (when `refine`), then the fitness; sets converged and the status.
void finishWithIcp(const Cloud::Ptr& src, const Cloud::Ptr& targetFull,
                   const pcl::search::KdTree<Point>::Ptr& targetTree, const RegistrationSettings& s,
                   bool refine, RegistrationResult& r) {
    bool icpOk = true;
    if (refine) {
        icpOk = timeStage(r.timings, "icp", [&] {
            // Coarse to fine: from icpStartDistanceM the rejection distance halves down to
            // icpMaxDistanceM, so a seed several millimetres off still finds its pairs, and the
            // last rounds pair only what truly corresponds.
            bool converged = true;
            for (double d = std::max(s.icpStartDistanceM, s.icpMaxDistanceM);; d /= 2.0) {
                const double distance = std::max(d, s.icpMaxDistanceM);
                pcl::IterativeClosestPoint<Point, Point> icp;
                icp.setInputSource(src);
                icp.setInputTarget(targetFull);
                icp.setSearchMethodTarget(targetTree, true);
                icp.setMaxCorrespondenceDistance(distance);
                icp.setMaximumIterations(s.icpIterations);
                // Only mutual nearest neighbours pair up: with a partial target, source points
                // without a counterpart would otherwise drag the model towards the cut edge.
                icp.setUseReciprocalCorrespondences(true);
                icp.setTransformationEpsilon(1e-12);  // stop once a step moves less than ~1 um
                icp.getConvergeCriteria()->setRelativeMSE(1e-10);
                Cloud aligned;
                icp.align(aligned, r.transform);
                converged = icp.hasConverged();
                if (converged) r.transform = icp.getFinalTransformation();
                if (!converged || distance <= s.icpMaxDistanceM) break;
            }
            return converged;
        });
    }
    timeStage(r.timings, "fitness", [&] {
        Cloud moved;
        pcl::transformPointCloud(*src, moved, r.transform);
        fitnessAgainstTree(moved, *targetTree, s.inlierDistanceM, r);
    });
    r.converged = icpOk;
    r.status = (icpOk ? std::string("registered: ") : "ICP did not converge, coarse pose kept: ") +
               fitnessText(r);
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
        src = voxelDownsample(finitePoints(source), s.voxelLeafM);
        tgt = voxelDownsample(targetFull, s.voxelLeafM);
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
        srcFeatures = estimateFpfh(src, src, srcNormals, s.fpfhRadiusM);
        tgtFeatures = estimateFpfh(tgt, tgt, tgtNormals, s.fpfhRadiusM);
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
    finishWithIcp(src, targetFull, targetTree, s, s.icpEnabled, r);
    return r;
}

RegistrationResult refineUnchecked(const Cloud::Ptr& targetFull,
                                   const pcl::search::KdTree<Point>::Ptr& targetTree,
                                   const CloudXYZRGB& source, const Eigen::Matrix4f& initial,
                                   const RegistrationSettings& s) {
    RegistrationResult r;
    r.transform = r.coarseTransform = initial;
    if (const auto why = invalidSettings(s); !why.empty()) {
        r.status = "invalid registration settings: " + why;
        return r;
    }
    Cloud::Ptr src = timeStage(r.timings, "downsample",
                               [&] { return voxelDownsample(finitePoints(source), s.voxelLeafM); });
    r.sourcePoints = int(src->size());
    r.targetPoints = int(targetFull->size());
    if (r.sourcePoints < s.minPoints) {
        r.status = pointsStatus("source", r.sourcePoints, s.minPoints);
    } else if (r.targetPoints < s.minPoints) {
        r.status = pointsStatus("target", r.targetPoints, s.minPoints);
    } else {
        finishWithIcp(src, targetFull, targetTree, s, true, r);
    }
    return r;
}

/// `f()`, or a failed result saying why when PCL throws (it does on some degenerate inputs).
template <typename F>
RegistrationResult neverThrowing(F&& f) {
    try {
        return f();
    } catch (const std::exception& e) {
        RegistrationResult r;
        r.status = std::string("registration failed: ") + e.what();
        return r;
    }
}

}  // namespace

RegistrationSettings RegistrationSettings::fromParameters(const ParameterSet& p) {
    RegistrationSettings s;
    s.voxelLeafM = p.get(param::pose_registration_voxel_leaf_m);
    s.minPoints = p.get(param::pose_registration_min_points);
    s.normalRadiusM = p.get(param::pose_registration_normal_radius_m);
    s.fpfhRadiusM = p.get(param::pose_registration_fpfh_radius_m);
    s.coarseIterations = p.get(param::pose_registration_coarse_iterations);
    s.coarseRandomness = p.get(param::pose_registration_coarse_randomness);
    s.coarseSimilarity = p.get(param::pose_registration_coarse_similarity);
    s.coarseInlierFraction = p.get(param::pose_registration_coarse_inlier_fraction);
    s.coarseMaxDistanceM = p.get(param::pose_registration_coarse_max_distance_m);
    s.icpEnabled = p.get(param::pose_registration_icp_enabled);
    s.icpIterations = p.get(param::pose_registration_icp_iterations);
    s.icpMaxDistanceM = p.get(param::pose_registration_icp_max_distance_m);
    s.icpStartDistanceM = p.get(param::pose_registration_icp_start_distance_m);
    s.inlierDistanceM = p.get(param::pose_registration_inlier_distance_m);
    return s;
}

void measureFitness(const CloudXYZRGB& source, const CloudXYZRGB& target, double inlierDistanceM,
                    RegistrationResult& r) {
    if (target.empty()) {  // a k-d tree of nothing is an error in PCL; nothing fits it
        r.inlierRatio = 0.0;
        r.inlierRmseM = 0.0;
        return;
    }
    Cloud moved;
    pcl::transformPointCloud(source, moved, r.transform);
    pcl::search::KdTree<Point> tree;
    tree.setInputCloud(std::make_shared<const Cloud>(target));
    fitnessAgainstTree(moved, tree, inlierDistanceM, r);
}

std::string fitnessText(const RegistrationResult& r) {
    char text[96];
    std::snprintf(text, sizeof text, "inlier RMSE %.2f mm, inlier ratio %.2f",
                  r.inlierRmseM * 1000.0, r.inlierRatio);
    return text;
}

RegistrationResult registerClouds(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                  const RegistrationSettings& settings) {
    return neverThrowing([&] { return registerUnchecked(source, target, settings); });
}

RegistrationResult refineByIcp(const CloudXYZRGB& source, const CloudXYZRGB& target,
                               const Eigen::Matrix4f& initial,
                               const RegistrationSettings& settings) {
    return neverThrowing([&] {
        const Cloud::Ptr targetFull = finitePoints(target);
        auto tree = std::make_shared<pcl::search::KdTree<Point>>();
        if (!targetFull->empty()) tree->setInputCloud(targetFull);  // PCL refuses an empty cloud
        return refineUnchecked(targetFull, tree, source, initial, settings);
    });
}

}  // namespace lasergrasp::core
