#pragma once

#include <Eigen/Geometry>

namespace lasergrasp::core {

class ParameterSet;

/// The arm base's pose in the camera frame (camera_from_base: maps base coordinates to camera
/// coordinates) from the parameter table's arm.camera_to_base.* rows: the base origin at (x, y, z)
/// of the camera frame, turned by Rz(yaw) Ry(pitch) Rx(roll). For a real camera and arm.
Eigen::Isometry3d cameraFromArmBaseParams(const ParameterSet& params);

}  // namespace lasergrasp::core
