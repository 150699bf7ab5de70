#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/ObjectKind.h"
#include "params/ParameterTable.h"
#include "pose/PoseEstimator.h"
#include "pose/TemplateCapture.h"
#include "sim/MeshSymmetry.h"
#include "sim/SimulatedTurntable.h"

namespace lasergrasp::core {

/// What `lasergrasp-cli bench-pose` runs.
struct PoseBenchOptions {
    int k = 6;         ///< templates per library
    int repeats = 10;  ///< targets per object, each with fresh sensor noise (and pose: random)
    bool randomPoses = false;  ///< false: the paper's protocol (z 45 deg, P = (10, 10, 0) mm)
    std::uint64_t seed = 1;
    std::vector<ObjectKind> objects{kAllObjectKinds.begin(), kAllObjectKinds.end()};
    std::vector<PoseMethod> methods = allPoseMethods();
    /// Libraries to use instead of capturing one on the turntable (a guided capture's), by the
    /// kind they hold. Their view 0 must show the object at its initial placement.
    std::vector<std::string> libraryDirs;
    /// The camera moved between the capture and the targets, as a wheelchair's camera moves
    /// against the table between sessions: each target's camera cameraJitter() away from the
    /// capture's. 0 and 0: the capture's camera.
    double cameraJitterDeg = 0.0;
    double cameraJitterM = 0.0;
};

/// The camera `worldFromCamera` moved for target `index`: turned by `degrees` about a random
/// axis through `pivot` (world frame; the turntable's centre, so the object stays in view while
/// the table's slant and the view direction change), then shifted by `metres` in a random
/// direction; the same (seed, index) gives the same move.
Eigen::Isometry3d cameraJitter(std::uint64_t seed, int index, double degrees, double metres,
                               const Eigen::Vector3d& pivot,
                               const Eigen::Isometry3d& worldFromCamera);

/// The paper's true transform: x = y = 0 deg, z = 45 deg, P = (10, 10, 0) mm (turntable frame).
Eigen::Isometry3d paperProtocolMotion();

/// Repetition `index` of the random protocol: any yaw, tilts up to 5 deg about x and y,
/// translations up to 3 cm on the table, lifted so that the tilted `mesh` rests on the table
/// (z = 0 in its initial frame) by its lowest point, as if propped there, instead of sinking
/// into it; the same (seed, index) gives the same motion.
Eigen::Isometry3d randomMotion(std::uint64_t seed, int index, const Mesh& mesh);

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

/// The truth turned about the object's own axis (z) onto `estimated` (turntable frame), when
/// the camera cannot tell the two apart: rendered without noise, at most 1% of the object's
/// pixels change depth by more than 3 mm (`truthView` is the truth's ideal render). A cup whose
/// handle is behind it looks the same turned by some tens of degrees, and no method can find
/// that turn; like a symmetry, the benchmark does not count it as an error (as BOP's visible
/// surface discrepancy treats view-dependent ambiguity). nullopt when the turn is seen or
/// under 5 deg (the success threshold: a small turn changes any object's view by little).
std::optional<Eigen::Isometry3d> unseenTurnOfTruth(const SimulatedTurntable& turntable,
                                                   const RenderOutput& truthView,
                                                   const Eigen::Isometry3d& truth,
                                                   const Eigen::Isometry3d& estimated);

/// The benchmark's results: JSON as the issue specifies, and markdown tables shaped like the
/// paper's Tables 1 and 2 (one per method).
struct PoseBenchReport {
    std::string json;
    std::string markdown;
};

/// For each object of the demo scene: captures a k-view library on the simulated turntable (or
/// loads the one options.libraryDirs has for it), then estimates `repeats` target poses with
/// every method, scored in the turntable's true frame; with camera jitter, each target is seen
/// from a moved camera and the estimator is given the table plane segmented with it. Throws
/// std::runtime_error when a library or a target cannot be segmented (the message names the object
/// and the view).
PoseBenchReport runPoseBenchmark(const PoseBenchOptions& options, const ParameterSet& params);

}  // namespace lasergrasp::core
