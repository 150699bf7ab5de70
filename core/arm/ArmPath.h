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

/// A joint path through via points, timed so that no joint accelerates beyond a limit: each leg
/// at its own constant velocity (from its nominal duration), and around each via point, and from
/// and to rest at the ends, a parabolic blend in which the velocity changes at the limit (the
/// classic linear-with-parabolic-blends timing, written here because no library in the build
/// times a joint path). A blend cuts its corner by at most dv^2 / (8 a) in joint space, dv the
/// velocity change (0.1 deg for 0.2 rad/s at 2 rad/s^2). Where blends would overlap (legs too
/// short for their change of velocity), the whole path is slowed until they fit.
class JointTrajectory {
public:
    /// The path through `via` (at least one point) whose leg k takes legS[k] s at its nominal
    /// speed (legS has one entry fewer than via); maxAccelRadPerS2 > 0.
    JointTrajectory(std::vector<JacoJoints> via, const std::vector<double>& legS,
                    double maxAccelRadPerS2);

    /// How long the motion takes, from rest to rest.
    double durationS() const { return durationS_; }
    /// The joints t s after the start (the start before 0, the end after durationS()).
    JacoJoints at(double t) const;
    /// The factor (<= 1) the nominal speeds were scaled by so that the blends fit.
    double speedScale() const { return speedScale_; }

private:
    std::vector<JacoJoints> via_;
    std::vector<std::array<double, 6>> velocity_;  ///< of each leg, rad/s
    std::vector<double> viaS_;                     ///< when the path would be at each via point
    std::vector<double> blendS_;                   ///< the blend's length at each via point
    double durationS_ = 0.0;
    double speedScale_ = 1.0;
};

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
