#pragma once

#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "arm/ArmDriver.h"
#include "grasp/GraspWorld.h"

namespace lasergrasp::core {

/// The arm a pipeline drives and where it is mounted.
struct ArmSetup {
    std::shared_ptr<ArmDriver> driver;  ///< required for a pipeline with an arm
    std::shared_ptr<GraspWorld> world;  ///< the simulation's; null for a real arm
    /// The arm base in the camera frame; none: from the arm.camera_to_base.* parameters.
    std::optional<Eigen::Isometry3d> cameraFromArmBase;
};

}  // namespace lasergrasp::core
