#pragma once

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"
#include "pose/Registration.h"

namespace lasergrasp::core {

/// Tunables of keypoint registration (pose.keypoints.* in the parameter table).
struct KeypointSettings {
    double voxelLeafM{};             ///< both clouds are downsampled to this leaf first
    int minPoints{};                 ///< fewer points than this after downsampling: refused
    double normalRadiusM{};          ///< normal estimation search radius
    double siftMinScaleM{};          ///< SIFT3D: standard deviation of the smallest scale
    int siftOctaves{};               ///< SIFT3D: octaves (each doubles the scale)
    int siftScalesPerOctave{};       ///< SIFT3D: scales per octave
    double siftMinContrast{};        ///< SIFT3D: least difference-of-Gaussian of curvature
    int minKeypoints{};              ///< fewer SIFT keypoints in either cloud: refused
    double fpfhRadiusM{};            ///< FPFH radius around each keypoint
    double maxDescriptorDistance{};  ///< L2 distance in FPFH space (bins in percent) to match
    double lrfRadiusM{};             ///< BOARD local reference frame radius
    double houghBinSizeM{};          ///< Hough voting: bin size of the 3D vote space
    double houghThreshold{};         ///< Hough voting: least (interpolated) votes of a group
    int sacIterations{};             ///< SAC-IA iterations
    double sacMinSampleDistanceM{};  ///< SAC-IA: least distance between sampled points
    double sacMaxCorrespondenceM{};  ///< SAC-IA: error truncation distance
    int sacRandomness{};             ///< SAC-IA: nearest features each sample picks from
    double inlierDistanceM{};        ///< fitness: a source point this close to the target fits

    /// Reads pose.keypoints.* from a parameter set.
    static KeypointSettings fromParameters(const ParameterSet& params);
};

/// Keypoint registration, the paper's precise match (section 3.4) after the overlap filter:
/// voxel grid on both clouds; normals; SIFT3D keypoints (pcl::SIFTKeypoint on the curvature, as
/// PCL's SIFT-on-normals example); FPFH at the keypoints with the downsampled cloud as search
/// surface; correspondences by nearest neighbour in FPFH space within maxDescriptorDistance;
/// correspondence grouping by Hough voting (pcl::Hough3DGrouping, BOARD local reference frames),
/// keeping the largest group; SAC-IA (pcl::SampleConsensusInitialAlignment) on the grouped
/// keypoints for the transform, refit by least squares (SVD) to the grouped correspondences it
/// explains, since SAC-IA keeps the transform of its best three-point sample. No ICP:
/// r.coarseTransform = r.transform. Fitness as registerClouds measures it (measureFitness,
/// downsampled source against the full target). The counts (keypoints, correspondences, grouped)
/// and a time per stage fill the result. Never throws: empty, tiny or all-NaN clouds, too few
/// keypoints or matches, and no consistent group come back with converged = false and a status
/// saying why. Uses at most two threads. Hough grouping and SAC-IA draw with std::rand: seed it for
/// reproducible results.
RegistrationResult registerByKeypoints(const CloudXYZRGB& source, const CloudXYZRGB& target,
                                       const KeypointSettings& settings);

}  // namespace lasergrasp::core
