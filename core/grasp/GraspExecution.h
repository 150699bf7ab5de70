#pragma once

#include <atomic>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "arm/ArmDriver.h"
#include "grasp/GraspPlanner.h"
#include "grasp/GraspResult.h"
#include "grasp/GraspWorld.h"

namespace lasergrasp::core {

class ParameterSet;

/// Speeds of an executed grasp and when its approach gives up (grasp.exec.*).
struct GraspExecutionOptions {
    double jointSpeedFraction{};  ///< of each joint's speed limit, to the pre-grasp
    double linearSpeedMps{};      ///< of the hand along the approach and the lift
    double maxObjectMotionM{};    ///< the object's centroid moving farther aborts
};

/// The options from the parameter table.
GraspExecutionOptions graspExecutionOptionsFrom(const ParameterSet& params);

/// What the camera says about the object while the arm goes for it.
struct GraspObservation {
    bool locked = false;  ///< the laser's lock on the object still holds
    /// The object's centroid (camera frame) this frame, when it was found.
    std::optional<Eigen::Vector3d> objectCentroid;
};

/// Executes a GraspPlan on an ArmDriver: ToPregrasp (moveToJoints to the plan's pre-grasp
/// joints), Approach (moveLinear to the grasp), Close (the GraspWorld closes and judges; without
/// one the fingers close fully), Lift (moveLinear to the lift, a held object following the hand),
/// Done. Ends in Failed when the driver refuses a move or faults, Aborted when the lock is lost
/// or the object moves during ToPregrasp or Approach, Stopped on stop(). Owner thread only
/// (the driver's), but for requestStop(), the E-stop.
class GraspExecution {
public:
    /// Drives `driver`, closing in `world` (null: a real arm); both must outlive it.
    GraspExecution(ArmDriver& driver, GraspWorld* world, GraspExecutionOptions options);

    /// New speeds and threshold, for the next start().
    void setOptions(const GraspExecutionOptions& options) { options_ = options; }

    /// Starts executing a feasible plan, taking `observation` as the object's starting place;
    /// false, with the reason in status(), when the plan is not feasible, an execution is running
    /// or the driver refuses the first move.
    bool start(const GraspPlan& plan, const GraspObservation& observation);

    /// Brings the arm dtSeconds forward in its control steps (with no execution running too, so
    /// that jog moves go on), checking the observation first: the lock lost or the object moved
    /// during ToPregrasp or Approach aborts (the arm halts where it is). Moves from phase to
    /// phase at the control step a move ends.
    void advance(double dtSeconds, const GraspObservation& observation);

    /// Halts the arm at once (driver stop(cause): no motion after its next control step); a
    /// running execution ends Stopped, its status stopMessage(cause).
    void stop(StopCause cause = StopCause::User);

    /// The E-stop: thread safe, never blocks, also while the owner runs advance(). The driver
    /// halts at once (its stop(cause)); the execution ends Stopped at the owner's next advance(),
    /// one start()ed before that too: the stop wins every race with a command.
    void requestStop(StopCause cause = StopCause::User);

    /// Whether a move of the grasp is under way (ToPregrasp .. Lift).
    bool running() const;
    GraspPhase phase() const { return phase_; }
    /// One line for the user: "approach: 0.04 m to go", "lifted: grasped", "aborted: ...".
    const std::string& status() const { return status_; }
    /// After closing in a GraspWorld: whether the grasp holds, and why (not).
    const std::optional<bool>& succeeded() const { return succeeded_; }
    const std::string& outcomeReason() const { return outcomeReason_; }
    const std::string& outcomeDetail() const { return outcomeDetail_; }
    /// The plan being executed (or last executed).
    const std::optional<GraspPlan>& plan() const { return plan_; }

private:
    /// Checks the observation; true when it aborted the execution.
    bool abortOnObservation(const GraspObservation& observation);
    /// One control step of the state machine after the driver moved.
    void step();
    void enter(GraspPhase phase);
    void fail(const std::string& why);
    void halt(GraspPhase phase, const std::string& status, StopCause cause = StopCause::User);
    std::string progress() const;

    ArmDriver& driver_;
    GraspWorld* world_;
    GraspExecutionOptions options_;
    JacoKinematics kinematics_;
    std::optional<GraspPlan> plan_;
    GraspPhase phase_ = GraspPhase::Idle;
    std::string status_;
    std::optional<bool> succeeded_;
    std::string outcomeReason_;
    std::string outcomeDetail_;
    std::optional<Eigen::Vector3d> startCentroid_;
    std::atomic<bool> stopRequested_{false};  ///< requestStop() not yet taken by advance()
    std::atomic<StopCause> stopCause_{StopCause::User};  ///< of that request
};

}  // namespace lasergrasp::core
