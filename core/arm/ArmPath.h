#pragma once

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "arm/JacoKinematics.h"

namespace lasergrasp::core {

class ParameterSet;

/// Kinova's published top speed of the Jaco 2's end effector along a line, in m/s.
constexpr double kJacoMaxLinearSpeedMps = 0.2;

/// How far each joint turns, in rad, on the joint-space path from `from` to `to`: continuous joints
/// the short way round, limited joints (2, 3) directly between their values in [0, 2 pi), which is
/// the way that stays within their limits.
std::array<double, 6> jointDelta(const JacoJoints& from, const JacoJoints& to);

/// The joints a fraction s in [0, 1] of the way from `from` along delta, in canonical ranges.
JacoJoints jointsAlong(const JacoJoints& from, const std::array<double, 6>& delta, double s);

/// Whether every limited joint stays within its limits on the way from `from` along delta;
/// else `why` (when given), e.g. "joint 2 would leave its limits 47-313 deg (from 50.0 deg by
/// -10.0 deg)".
bool jointPathWithinLimits(const JacoJoints& from, const std::array<double, 6>& delta,
                           std::string* why);

/// The shortest time, in s, of the joint motion with each joint at speedFraction of its speed
/// limit: the slowest joint sets it, the others are slowed to arrive together.
double jointMotionSeconds(const std::array<double, 6>& delta, double speedFraction);

/// How finely a straight-line move is cut into IK waypoints and what joint motion between two of
/// them counts as a jump (a singularity or a change of arm configuration, not a line).
struct LinearPathOptions {
    double stepM{};            ///< largest distance between waypoints
    double stepRad{};          ///< largest turn between waypoints
    double maxJointStepRad{};  ///< largest turn of any joint between waypoints
};

/// The options from the parameter table (arm.linear.*).
LinearPathOptions linearPathOptionsFrom(const ParameterSet& params);

/// A straight-line move of the end effector cut into waypoints, each solved by IK.
struct LinearPath {
    bool ok = false;
    /// Why not, when !ok: "waypoint 7 of 20 out of reach: <IK status>", "joint 4 would jump
    /// 35.2 deg between waypoints 3 and 4 (limit 11.5 deg)", "the target is not a finite pose".
    std::string reason;
    std::vector<Eigen::Isometry3d> poses;  ///< poses[0] is FK of the start, the last the target
    std::vector<JacoJoints> joints;        ///< the IK solution of each pose, joints[0] the start
    double lengthM = 0.0;
    double turnRad = 0.0;
};

/// The straight line from FK(start) to target (positions interpolated linearly, rotations by
/// slerp), with IK at each waypoint seeded from the previous one. Deterministic, so the planner's
/// check and the driver's execution of the same move follow the same joints.
LinearPath planLinearPath(const JacoKinematics& kinematics, const JacoJoints& start,
                          const Eigen::Isometry3d& target, const LinearPathOptions& options);

}  // namespace lasergrasp::core
