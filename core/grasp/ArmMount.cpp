#include "grasp/ArmMount.h"

#include "params/ParameterTable.h"

#include <cmath>

namespace lasergrasp::core {

Eigen::Isometry3d cameraFromArmBaseParams(const ParameterSet& params) {
    const double deg = M_PI / 180.0;
    const auto angle = [&](ParameterKey<double> key) { return params.get(key) * deg; };
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(params.get(param::arm_camera_to_base_x),
                                         params.get(param::arm_camera_to_base_y),
                                         params.get(param::arm_camera_to_base_z));
    pose.linear() =
        (Eigen::AngleAxisd(angle(param::arm_camera_to_base_yaw_deg), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(angle(param::arm_camera_to_base_pitch_deg), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(angle(param::arm_camera_to_base_roll_deg), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return pose;
}

}  // namespace lasergrasp::core
