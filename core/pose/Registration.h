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
    double voxelLeafM{};            ///< both clouds are downsampled to this leaf first
    int minPoints{};                ///< fewer points than this after downsampling: refused
    double normalRadiusM{};         ///< normal estimation search radius
    double fpfhRadiusM{};           ///< FPFH search radius (must exceed the normal radius)
    int coarseIterations{};         ///< SampleConsensusPrerejective RANSAC iterations
    int coarseRandomness{};         ///< nearest features each sample picks from at random
    double coarseSimilarity{};      ///< polygonal edge-length similarity to keep a sample
    double coarseInlierFraction{};  ///< share of source points that must be inliers
    double coarseMaxDistanceM{};    ///< inlier distance during the coarse alignment
    bool icpEnabled{};              ///< refine the coarse alignment with ICP
    int icpIterations{};            ///< ICP iteration cap
    double icpMaxDistanceM{};       ///< ICP correspondence rejection distance, finally
    double icpStartDistanceM{};     ///< ... and at first: it halves down to the final one
    double inlierDistanceM{};       ///< fitness: a source point this close to the target fits
    /// ModelTarget's ICP solves only for a turn about z and a shift in x and y (clouds given in
    /// a frame whose z is the table normal): an object standing on the table moves so. Not a
    /// table parameter: the model method sets it.
    bool icpPlanar = false;
    /// ModelTarget's ICP solves only for a tilt (turns about x and y through the observed
    /// centroid) and a shift along z. Not a table parameter either: the model method sets it.
    bool icpTiltOnly = false;
    /// With icpPlanar or icpTiltOnly: the directions of the motion that the point-to-plane
    /// distances hold less than this per point are degenerate (ConstrainedPointToPlane). The
    /// model method sets it (pose.model.planar_min_eigenvalue, pose.model.tilt_min_eigenvalue).
    double icpMinEigenvalue = 0.0;
    /// With icpPlanar: along the degenerate directions, only points whose nearest model point
    /// lies further than this along the surface fit point to point (the model's point spacing).
    double icpOutlineM = 0.002;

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
    int sourceKeypoints = 0;  ///< keypoint registration only: SIFT keypoints found
    int targetKeypoints = 0;
    int correspondences = 0;         ///< keypoint registration only: FPFH nearest-neighbour matches
    int groupedCorrespondences = 0;  ///< of those, in the largest Hough-consistent group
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

/// Point-to-point ICP from `initial` (the same mutual-nearest-neighbour ICP registerClouds runs
/// after its coarse stage): for methods whose coarse alignment comes from elsewhere. The source
/// is downsampled to settings.voxelLeafM, the target used at full resolution. Never throws;
/// converged = false and a status when a cloud is too small or ICP does not converge (the
/// transform then stays `initial`).
RegistrationResult refineByIcp(const CloudXYZRGB& source, const CloudXYZRGB& target,
                               const Eigen::Matrix4f& initial,
                               const RegistrationSettings& settings);

/// Sets r.inlierRmseM and r.inlierRatio: `source` moved by r.transform against `target`, a source
/// point being an inlier when its nearest target point is within `inlierDistanceM`. Both clouds
/// must hold finite points only. Every registration stage measures its fitness this way, so the
/// figures of different methods compare.
void measureFitness(const CloudXYZRGB& source, const CloudXYZRGB& target, double inlierDistanceM,
                    RegistrationResult& r);

/// "inlier RMSE 1.02 mm, inlier ratio 0.95": the fitness part of a registration status.
std::string fitnessText(const RegistrationResult& r);

}  // namespace lasergrasp::core
