#pragma once

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// Joint angles of the Jaco 2 (j2n6s300) in rad, in Kinova's convention: the angles the arm
/// reports and kinova-ros's URDF uses, in which the joint limits are published. Joints 2 and 3
/// are in [0, 2 pi); the continuous joints 1, 4, 5, 6 are kept in (-pi, pi].
struct JacoJoints {
    std::array<double, 6> q{};
};

/// One joint's published range and speed limit.
struct JacoJointLimit {
    bool continuous = true;
    double lowerRad = 0.0;  ///< only for a joint that is not continuous
    double upperRad = 0.0;
    double maxSpeedRadPerS = 0.0;
};

/// The six joints' limits (Kinova's data, see JacoKinematics.cpp).
const std::array<JacoJointLimit, 6>& jacoJointLimits();

/// The same joints in the canonical ranges of JacoJoints: joints 2 and 3 wrapped to [0, 2 pi),
/// the continuous ones to (-pi, pi].
JacoJoints canonicalJoints(const JacoJoints& joints);

/// Kinova's Home position of the j2n6s300 (continuous joints wrapped to (-pi, pi]).
JacoJoints homePose();

/// Whether every joint is a finite number within its limits; else `why` (when given) says which
/// joint and why, e.g. "joint 2 at 20.0 deg is out of its limits 47-313 deg".
bool withinLimits(const JacoJoints& joints, std::string* why);

/// Why inverse kinematics found no solution, for callers that act on the cause.
enum class IkFailure {
    None,           ///< solved
    InvalidTarget,  ///< the pose is not finite or its rotation is not proper
    OutOfReach,     ///< too far from the shoulder, or no configuration puts the hand there
    JointLimits,    ///< a configuration reaches the pose, but only outside the joint limits
};

/// Outcome of an inverse kinematics request; `status` says why when `ok` is false.
struct IkResult {
    bool ok = false;
    IkFailure failure = IkFailure::OutOfReach;  ///< None when ok
    JacoJoints joints;  ///< the solution when ok, else the closest one found (or the seed)
    double positionErrorM = 0.0;
    double rotationErrorRad = 0.0;
    std::string status;  ///< "reached: position error 0.02 mm, rotation error 0.01 deg", ...
};

/// How close IK must come to a target to count as reached.
struct IkTolerance {
    double positionM{};
    double rotationRad{};
};

/// The tolerance from the parameter table (arm.ik.*).
IkTolerance ikToleranceFrom(const ParameterSet& params);

/// Forward and inverse kinematics of the Kinova Jaco 2 6-DOF with the 60 deg curved wrist, from
/// Kinova's classic DH parameters, solved with orocos KDL. Poses are of the end effector (the
/// hand's tool frame, as kinova-ros's j2n6s300_end_effector) in the arm's base frame (z up along
/// joint 1, origin on the mounting plate). Not thread safe: one instance per thread, because the
/// KDL solvers keep scratch state.
class JacoKinematics {
public:
    /// Builds the KDL chain and solvers.
    explicit JacoKinematics(IkTolerance tolerance = ikToleranceFrom(ParameterSet()));
    ~JacoKinematics();
    JacoKinematics(JacoKinematics&&) noexcept;
    JacoKinematics& operator=(JacoKinematics&&) noexcept;

    /// Base-to-end-effector pose; a pose of NaNs when a joint is not finite (see withinLimits).
    Eigen::Isometry3d forwardKinematics(const JacoJoints& joints) const;

    /// Joints within the limits that put the end effector at `target`, searched from `seed` and,
    /// when that fails, from a few spread seeds (deterministic: same input, same answer). Never
    /// throws: a bad target, an unreachable one or no solution within limits is a status.
    IkResult inverseKinematics(const Eigen::Isometry3d& target, const JacoJoints& seed) const;

    /// The base frame (identity, z along joint 1) and the frame after each joint of the DH chain:
    /// frames[k] has its z axis along joint k + 1 (k = 0..5) and frames[6] is the end effector,
    /// all in the base frame. Their origins trace the arm's skeleton (shoulder, elbow, the wrist
    /// axes' crossings), which the planner keeps clear of the table. NaNs when a joint is not
    /// finite, as forwardKinematics.
    std::array<Eigen::Isometry3d, 7> jointFrames(const JacoJoints& joints) const;

    /// Upper bound of the distance from the shoulder (joint 2) the end effector can reach, in m.
    static double reachM();

    /// The shoulder point in the base frame, which reachM() is measured from.
    static Eigen::Vector3d shoulder();

private:
    struct Solvers;
    IkTolerance tolerance_;
    std::unique_ptr<Solvers> solvers_;
};

}  // namespace lasergrasp::core
