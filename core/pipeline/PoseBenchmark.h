#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/ObjectKind.h"
#include "params/ParameterTable.h"
#include "pose/PoseEstimator.h"
#include "sim/MeshSymmetry.h"

namespace lasergrasp::core {

/// What `lasergrasp-cli bench-pose` runs.
struct PoseBenchOptions {
    int k = 6;         ///< templates per library
    int repeats = 10;  ///< targets per object, each with fresh sensor noise (and pose: random)
    bool randomPoses = false;  ///< false: the paper's protocol (z 45 deg, P = (10, 10, 0) mm)
    std::uint64_t seed = 1;
    std::vector<ObjectKind> objects{kAllObjectKinds.begin(), kAllObjectKinds.end()};
    std::vector<PoseMethod> methods = allPoseMethods();
};

/// The paper's true transform: x = y = 0 deg, z = 45 deg, P = (10, 10, 0) mm (turntable frame).
Eigen::Isometry3d paperProtocolMotion();

/// Repetition `index` of the random protocol: any yaw, tilts up to 5 deg, translations up to
/// 3 cm on the table; the same (seed, index) gives the same motion.
Eigen::Isometry3d randomMotion(std::uint64_t seed, int index);

/// An estimated motion's errors against the true one (turntable frame): the rotation as the
/// paper's E_r = ||R_est - R||_F / ||R||_F and in degrees, and the translation. Rotations the
/// object's `symmetry` hides are not errors: the true rotation R * S nearest the estimate over
/// the symmetries S (turns about the object's z axis, which keep its origin) is compared, and a
/// sphere's error is its centre's shift alone.
struct PoseError {
    double frobeniusRatio = 0.0;
    double degrees = 0.0;
    double translationM = 0.0;
};
PoseError poseError(const Eigen::Isometry3d& estimated, const Eigen::Isometry3d& truth,
                    const MeshSymmetry& symmetry = {});

/// The benchmark's results: JSON as the issue specifies, and markdown tables shaped like the
/// paper's Tables 1 and 2 (one per method).
struct PoseBenchReport {
    std::string json;
    std::string markdown;
};

/// For each object of the demo scene: captures a k-view library on the simulated turntable, then
/// estimates `repeats` target poses with every method. Throws std::runtime_error when a library
/// or a target cannot be segmented (the message names the object and the view).
PoseBenchReport runPoseBenchmark(const PoseBenchOptions& options, const ParameterSet& params);

}  // namespace lasergrasp::core
