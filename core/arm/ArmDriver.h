#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>

#include "arm/ArmPath.h"
#include "arm/ArmState.h"
#include "arm/SafetyEnvelope.h"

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

/// Why the arm was halted: the user's Stop, or a watchdog of the runtime that saw the arm moving
/// on stale information (runtime/SafetyWatchdog).
enum class StopCause { User, CameraSilent, FrameStale, ScreenSilent };

/// The latched fault a stop leaves: "stopped by the user", "halted: the camera stopped sending
/// frames", "halted: the pipeline fell behind the camera", "halted: the screen stopped answering".
const char* stopMessage(StopCause cause);

/// Why a finger closure is not one the fingers can take ("finger 1 closure 1.5 is outside
/// [0, 1]"), or empty.
std::string fingerClosureProblem(const FingerClosure& closure);

/// What every arm implements: the simulated Jaco now, a real Kinova driver later.
///
/// Threading (see docs/architecture.md, section 3): one owner thread (the pipeline worker) calls
/// every function; only stop() may be called from any thread at any time, so that an E-stop never
/// waits for a queue. The owner calls advance() once per control step (controlStepS()): the
/// simulation integrates that much motion there, so tests and benches run as fast as they can
/// and deterministically; a real driver, whose own thread talks to the arm, copies its latest
/// feedback there instead. Poses are of the end effector (JacoKinematics' tool frame: +z points
/// out of the palm between the fingers, the approach axis) in the arm's base frame. Motions go
/// through the non-virtual move functions, which check them against the safety envelope: an
/// implementation is only ever handed a checked motion (CheckedJointMove, CheckedLinearPath).
class ArmDriver {
public:
    /// Every motion is checked against `envelope` before it is sent (see moveToJoints).
    explicit ArmDriver(SafetyEnvelope envelope) : envelope_(std::move(envelope)) {}
    virtual ~ArmDriver() = default;

    /// The joints and fingers as of the last advance().
    virtual ArmState state() const = 0;

    /// Moves every joint to target in joint space at speedFraction (0, 1] of each joint's speed
    /// limit, all joints arriving together; continuous joints take the short way round.
    /// Refused when faulted with a latched fault, when the path leaves the safety envelope
    /// (joint limits, workspace, the user's keep-out box, the table: checked at samples along
    /// it), or when speedFraction is out of range; slowed by the envelope near the user.
    ArmCommandResult moveToJoints(const JacoJoints& target, double speedFraction);

    /// Moves the end effector to a pose of the base frame: IK from the current joints, then
    /// moveToJoints. Refused ("out of reach: ...", "outside joint limits: ...") when IK cannot
    /// reach it.
    ArmCommandResult moveToPose(const Eigen::Isometry3d& baseFromEndEffector, double speedFraction);

    /// Moves the end effector along the straight line (and the shortest turn) from where it is
    /// to the pose at speedMPerS along the line, as far as the joint speed limits allow: the
    /// approach and the lift of a grasp. The whole path (planLinearPath in arm/ArmPath.h) is
    /// planned and checked against the envelope before the arm moves, and the arm follows
    /// those waypoints (a real driver's blends, like JointTrajectory's, cut each corner by a
    /// fraction of a degree); refused with that check's reason.
    ArmCommandResult moveLinear(const Eigen::Isometry3d& baseFromEndEffector, double speedMPerS);

    /// Opens or closes the fingers to the closure (each value in [0, 1]) at the finger speed,
    /// concurrently with any joint motion. Checked against the envelope too: closing fingers
    /// reach lower, so the joints where they are (and, while the arm moves, along its path)
    /// are checked with the new closure.
    ArmCommandResult setFingers(const FingerClosure& target);

    /// Halts joints and fingers at once: no motion after the next control step, and a latched
    /// fault stopMessage(cause). Thread safe, never blocks.
    virtual void stop(StopCause cause) = 0;
    /// The user's Stop.
    void stop() { stop(StopCause::User); }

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

    /// The kinematics the arm moves by (FK of state().joints is where the hand is).
    virtual const JacoKinematics& kinematics() const = 0;

    /// The envelope every motion is checked against.
    const SafetyEnvelope& envelope() const { return envelope_; }
    /// New envelope limits, keeping the measured table and the observed obstacles.
    void setEnvelopeOptions(const SafetyEnvelopeOptions& options);
    /// The measured table (base frame, see SafetyEnvelope::setTable); owner thread.
    void setTable(std::optional<Eigen::Vector4d> planeInBase) { envelope_.setTable(planeInBase); }
    /// The observed obstacles (see SafetyEnvelope::setObstacles); owner thread.
    void setObstacles(std::shared_ptr<const ObstacleMap> obstacles) {
        envelope_.setObstacles(std::move(obstacles));
    }
    /// Motions sent to the arm, each after its envelope check passed.
    std::uint64_t checkedMotions() const { return checkedMotions_; }

protected:
    /// A joint move that passed the envelope check: only ArmDriver makes one, so an
    /// implementation cannot be handed a motion that was not checked.
    class CheckedJointMove {
    public:
        const JacoJoints& target() const { return target_; }
        double speedFraction() const { return speedFraction_; }

    private:
        friend class ArmDriver;
        CheckedJointMove(JacoJoints target, double speedFraction)
            : target_(target), speedFraction_(speedFraction) {}
        JacoJoints target_;
        double speedFraction_;
    };
    /// A finger closure that passed the envelope check (as CheckedJointMove).
    class CheckedFingers {
    public:
        const FingerClosure& target() const { return target_; }

    private:
        friend class ArmDriver;
        explicit CheckedFingers(FingerClosure target) : target_(target) {}
        FingerClosure target_;
    };
    /// A straight-line path whose every waypoint passed the envelope check (as CheckedJointMove).
    class CheckedLinearPath {
    public:
        const LinearPath& path() const { return path_; }
        double speedMPerS() const { return speedMPerS_; }

    private:
        friend class ArmDriver;
        CheckedLinearPath(LinearPath path, double speedMPerS)
            : path_(std::move(path)), speedMPerS_(speedMPerS) {}
        LinearPath path_;
        double speedMPerS_;
    };

    /// Starts a checked joint move from the current joints; may still refuse (a fault, a speed
    /// out of range), then through refuse().
    virtual ArmCommandResult executeJointMove(const CheckedJointMove& move) = 0;
    /// Starts moving along a checked path's waypoints, path().joints[0] being the current joints.
    virtual ArmCommandResult executeLinearPath(const CheckedLinearPath& path) = 0;
    /// Starts moving the fingers to a checked closure.
    virtual ArmCommandResult executeFingers(const CheckedFingers& fingers) = 0;
    /// How a straight-line move is cut into waypoints.
    virtual LinearPathOptions linearPathOptions() const = 0;
    /// Forgets the last motion's path and finger target (the arm was put somewhere at rest).
    void forgetMotion();
    /// Records a refused command (an unlatched fault, unless a latched one is there) and returns
    /// the refusal.
    virtual ArmCommandResult refuse(const std::string& reason) = 0;

private:
    /// The latched fault's refusal, or nullopt when the arm may move.
    std::optional<ArmCommandResult> refusalWhenFaulted();
    /// The envelope check of a joint path with the fingers as they are and as they are heading:
    /// they may close while the joints move.
    EnvelopeCheck checkPath(const std::vector<JacoJoints>& path,
                            const FingerClosure& fingerTarget) const;
    /// Counts an accepted motion and remembers what it will sweep.
    void noteAccepted(const ArmCommandResult& result, std::vector<JacoJoints> path,
                      const FingerClosure& fingerTarget);

    SafetyEnvelope envelope_;
    std::uint64_t checkedMotions_ = 0;
    /// The joint path of the last accepted motion, and where the fingers were last sent: what
    /// a finger command made while they move is checked along.
    std::vector<JacoJoints> motionPath_;
    std::optional<FingerClosure> fingerTarget_;
};

}  // namespace lasergrasp::core
