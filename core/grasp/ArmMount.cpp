#include "grasp/ArmMount.h"

#include "params/ParameterTable.h"

#include <cmath>

namespace lasergrasp::core {

Eigen::Isometry3d cameraFromArmBaseParams(const ParameterSet& params) {
    const double deg = M_PI / 180.0;
    const auto angle = [&](const char* key) { return params.getDouble(key) * deg; };
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(params.getDouble("arm.camera_to_base.x"),
                                         params.getDouble("arm.camera_to_base.y"),
                                         params.getDouble("arm.camera_to_base.z"));
    pose.linear() =
        (Eigen::AngleAxisd(angle("arm.camera_to_base.yaw_deg"), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(angle("arm.camera_to_base.pitch_deg"), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(angle("arm.camera_to_base.roll_deg"), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return pose;
}

}  // namespace lasergrasp::core
