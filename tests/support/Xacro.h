#pragma once

#include <map>
#include <string>

#include <Eigen/Geometry>

namespace lasergrasp::test {

/// The text of a xacro (URDF macro) file with its comments removed (comments hold alternatives,
/// such as an inverted gripper's joint 6, that must not be read as the model). Empty when the
/// file cannot be read.
std::string xacroText(const std::string& path);

/// Every <xacro:property name="..." value="..."/> of a xacro text, by name.
std::map<std::string, std::string> xacroProperties(const std::string& text);

/// The value of a kinova-ros xacro number: "0.2073", "${J_PI}", "-${J_PI/2}", "${-J_PI/3}".
double xacroNumber(std::string token);

/// The fixed transform of a URDF joint origin: translation xyz, rotation Rz(y) Ry(p) Rx(r).
Eigen::Isometry3d urdfOrigin(const std::string& xyz, const std::string& rpy);

}  // namespace lasergrasp::test
