#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// How `eval-lock` paints the dot and how long it holds it on each object.
struct RealLockOptions {
    std::uint64_t seed = 1;  ///< the aimed pixels, the tremor, the camera's noise
    int framesPerAim = 15;   ///< frames at 30 Hz the dot rests on each object (half a second)
    /// Each aim's camera and pointer drawn as the detection benchmark's random camera
    /// (randomiseCamera()); otherwise the parameters' sim.camera.* and sim.laser.*.
    bool randomCamera = false;
};

/// The lock on real RGB-D frames: in every mOSD scene of `pcdPaths` (loadMosdScene()), the dot
/// is aimed at each labelled object in turn, at a random pixel of its interior (3 px inside its
/// outline, with depth), and painted onto the real colour image by the simulated pointer and
/// camera (LaserPointer::drawDot, CameraPipeline; the core's radius from the spot size and the
/// depth there, a hand's tremor of sim.laser.tremor_deg seen from the camera). The whole
/// Pipeline runs on each frame, as live. Scored as the detection benchmark scores the lock
/// (issue 7's strict figures, against the ideal lock fed the true boxes and the true dot), where
/// the object our lock holds is the ground-truth object holding most of the cluster Eq. (1)
/// chose for it (the points the arm would grasp), or none. Returns the JSON report
/// {"scenes", "aims", "frames_per_aim", "camera", "lock": {lock_precision, lock_recall,
/// false_lock_rate, ...}, "aims_locked_right", "aims_locked_wrong", "time_to_lock_ms_p50",
/// "time_to_lock_ms_p95", "laser_recall", "per_scene": [...], "failed_scenes": [...]}. A scene
/// that cannot be read is listed under failed_scenes; the rest go on.
std::string runRealLockEvaluation(const std::vector<std::string>& pcdPaths,
                                  const ParameterSet& params, const RealLockOptions& options);

}  // namespace lasergrasp::core
