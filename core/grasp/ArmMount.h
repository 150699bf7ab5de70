#pragma once

#include <Eigen/Geometry>

namespace lasergrasp::core {

class ParameterSet;
struct Scene;

/// The arm base's pose in the camera frame (camera_from_base: maps base coordinates to camera
/// coordinates) from the parameter table's arm.camera_to_base.* rows: the base origin at (x, y, z)
/// of the camera frame, turned by Rz(yaw) Ry(pitch) Rx(roll). For a real camera and arm.
Eigen::Isometry3d cameraFromArmBaseParams(const ParameterSet& params);

/// The arm base's pose in the camera frame of a simulated scene, which knows both mounts.
Eigen::Isometry3d cameraFromArmBase(const Scene& scene);

/// The scene's mount when there is a scene (the simulation), else the parameter table's.
Eigen::Isometry3d cameraFromArmBase(const Scene* scene, const ParameterSet& params);

}  // namespace lasergrasp::core
