#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cloud/CloudTypes.h"
#include "common/StageTiming.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// Tunables of rigid cloud-to-cloud registration (pose.registration.* in the parameter table).
struct RegistrationSettings {
    double voxelLeafM = 0.005;           ///< both clouds are downsampled to this leaf first
    int minPoints = 30;                  ///< fewer points than this after downsampling: refused
    double normalRadiusM = 0.015;        ///< normal estimation search radius
    double fpfhRadiusM = 0.035;          ///< FPFH search radius (must exceed the normal radius)
    int coarseIterations = 3000;         ///< SampleConsensusPrerejective RANSAC iterations
    int coarseRandomness = 5;            ///< nearest features each sample picks from at random
    double coarseSimilarity = 0.9;       ///< polygonal edge-length similarity to keep a sample
    double coarseInlierFraction = 0.4;   ///< share of source points that must be inliers
    double coarseMaxDistanceM = 0.0125;  ///< inlier distance during the coarse alignment
    bool icpEnabled = true;              ///< refine the coarse alignment with ICP
    int icpIterations = 50;              ///< ICP iteration cap
    double icpMaxDistanceM = 0.005;      ///< ICP correspondence rejection distance
    double inlierDistanceM = 0.003;      ///< fitness: a source point this close to the target fits

    /// Reads pose.registration.* from a parameter set.
    static RegistrationSettings fromParameters(const ParameterSet& params);
};

/// The rigid transform taking a source cloud onto a target cloud, its fitness, and why it failed.
struct RegistrationResult {
    Eigen::Matrix4f transform = Eigen::Matrix4f::Identity();        ///< source -> target, metres
    Eigen::Matrix4f coarseTransform = Eigen::Matrix4f::Identity();  ///< before ICP
    bool converged = false;    ///< coarse alignment (and ICP, when enabled) converged
    double inlierRmseM = 0.0;  ///< RMSE of the inlier distances after `transform` (0: none)
    double inlierRatio = 0.0;  ///< share of downsampled source points within the inlier distance
    int sourcePoints = 0;      ///< after removing non-finite points and downsampling
    int targetPoints = 0;
    std::vector<StageTiming> timings;  ///< downsample, normals, features, coarse, icp, fitness
    std::string status;  ///< "registered: ...", "source: 5 points after downsampling ..."
};

/// Rigid registration with PCL: voxel grid on both clouds, normals, FPFH features,
/// SampleConsensusPrerejective for the coarse alignment, then point-to-point ICP (mutual nearest
/// neighbours only, for partial overlap) against the full-resolution target. Fitness is measured
/// from the downsampled source (voxel centroids average the sensor noise) to the full-resolution
/// target (no voxel sampling gaps).
/// Never throws: empty, too small or all-NaN clouds and a failed alignment come back with
/// converged = false and a status saying why. Uses at most two threads. The coarse stage draws
/// its samples with std::rand (PCL has no seed of its own), so results vary from run to run
/// unless the caller seeds it.
RegistrationResult registerClouds(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                  const RegistrationSettings& settings);

}  // namespace lasergrasp::core
