#pragma once

#include <Eigen/Geometry>

#include "grasp/ArmSetup.h"
#include "grasp/GraspPlanner.h"
#include "params/ParameterTable.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

class SimulatedSource;

/// The simulated Jaco for a simulated source: a SimulatedArm at its home pose (arm.sim.*), a
/// SimulatedGraspWorld over the source (grasp.success.*) and the scene's mount. The source must
/// outlive the setup's world.
ArmSetup simulatedArmSetup(SimulatedSource& source, const ParameterSet& params);

/// The arm base's pose in the camera frame of a simulated scene, which knows both mounts.
Eigen::Isometry3d cameraFromArmBase(const Scene& scene);

/// The scene's table in its camera frame.
TableTop tableTopInCamera(const Scene& scene);

}  // namespace lasergrasp::core
