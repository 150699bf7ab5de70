#pragma once

#include <Eigen/Geometry>

#include <string>

#include "arm/ArmState.h"

namespace lasergrasp::core {

/// The answer to a motion command: accepted (the arm starts moving on the next advance()) or
/// refused with the reason, in which case the arm does not move at all.
struct ArmCommandResult {
    bool accepted = false;
    std::string reason;              ///< empty when accepted
    double expectedDurationS = 0.0;  ///< how long the accepted motion takes at its speed
};

/// Why the arm is not doing what it was last asked to, or nothing when all is well.
struct ArmFault {
    /// "stopped by the user", "target out of joint limits: joint 2 at 20.0 deg is out of its
    /// limits 47-313 deg", "joint 2 would leave its limits ...", "out of reach: ..."
    std::string message;
    /// A latched fault (a stop, a hardware fault) refuses every motion until clearFault(); an
    /// unlatched one (a refused command: the arm did not move) is cleared by the next accepted
    /// command.
    bool latched = false;

    /// Whether there is a fault at all.
    bool active() const { return !message.empty(); }
};

/// What every arm implements: the simulated Jaco now, a real Kinova driver later.
///
/// Threading (see docs/architecture.md, section 3): one owner thread (the pipeline worker) calls
/// every function; only stop() may be called from any thread at any time, so that an E-stop never
/// waits for a queue. The owner calls advance() once per control step (controlStepS()): the
/// simulation integrates that much motion there, so tests and benches run as fast as they can
/// and deterministically; a real driver, whose own thread talks to the arm, copies its latest
/// feedback there instead. Poses are of the end effector (JacoKinematics' tool frame: +z points
/// out of the palm between the fingers, the approach axis) in the arm's base frame.
class ArmDriver {
public:
    virtual ~ArmDriver() = default;

    /// The joints and fingers as of the last advance().
    virtual ArmState state() const = 0;

    /// Moves every joint to target in joint space at speedFraction (0, 1] of each joint's speed
    /// limit, all joints arriving together; continuous joints take the short way round.
    /// Refused when faulted with a latched fault, when the target or the path leaves the joint
    /// limits, or when speedFraction is out of range.
    virtual ArmCommandResult moveToJoints(const JacoJoints& target, double speedFraction) = 0;

    /// Moves the end effector to a pose of the base frame: IK from the current joints, then
    /// moveToJoints. Refused ("out of reach: ...", "outside joint limits: ...") when IK cannot
    /// reach it.
    virtual ArmCommandResult moveToPose(const Eigen::Isometry3d& baseFromEndEffector,
                                        double speedFraction) = 0;

    /// Moves the end effector along the straight line (and the shortest turn) from where it is
    /// to the pose at speedMPerS along the line, as far as the joint speed limits allow: the
    /// approach and the lift of a grasp. The whole path is checked before the arm moves
    /// (planLinearPath in arm/ArmPath.h: IK at each waypoint seeded from the previous one, no
    /// joint jump beyond the threshold); refused with that check's reason.
    virtual ArmCommandResult moveLinear(const Eigen::Isometry3d& baseFromEndEffector,
                                        double speedMPerS) = 0;

    /// Opens or closes the fingers to the closure (each value in [0, 1]) at the finger speed,
    /// concurrently with any joint motion.
    virtual ArmCommandResult setFingers(const FingerClosure& target) = 0;

    /// Halts joints and fingers at once: no motion after the next control step, and a latched
    /// fault "stopped by the user". Thread safe, never blocks.
    virtual void stop() = 0;

    /// Clears a fault (a latched one too), so that the arm accepts motions again.
    virtual void clearFault() = 0;

    /// Whether the joints or the fingers are moving.
    virtual bool isMoving() const = 0;

    /// The current fault, inactive when there is none.
    virtual ArmFault fault() const = 0;

    /// Brings the state dtSeconds forward (see the class comment).
    virtual void advance(double dtSeconds) = 0;

    /// The period, in s, at which the owner should call advance().
    virtual double controlStepS() const = 0;
};

}  // namespace lasergrasp::core
