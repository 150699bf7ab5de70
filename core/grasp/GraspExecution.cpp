#include "grasp/GraspExecution.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

namespace {

std::string metres(double m, const char* unit, double scale) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f %s", scale > 1.0 ? 1 : 2, m * scale, unit);
    return text;
}

}  // namespace

GraspExecutionOptions graspExecutionOptionsFrom(const ParameterSet& params) {
    GraspExecutionOptions options;
    options.jointSpeedFraction = params.get(param::grasp_exec_joint_speed_fraction);
    options.linearSpeedMps = params.get(param::grasp_exec_linear_speed_mps);
    options.maxObjectMotionM = params.get(param::grasp_exec_max_object_motion_m);
    return options;
}

GraspExecution::GraspExecution(ArmDriver& driver, GraspWorld* world, GraspExecutionOptions options)
    : driver_(driver), world_(world), options_(options) {}

bool GraspExecution::running() const {
    return phase_ == GraspPhase::ToPregrasp || phase_ == GraspPhase::Approach ||
           phase_ == GraspPhase::Close || phase_ == GraspPhase::Lift;
}

bool GraspExecution::start(const GraspPlan& plan, const GraspObservation& observation) {
    if (running()) {
        status_ = "a grasp is being executed: stop it first";
        return false;
    }
    if (!plan.feasible) {
        status_ = "not feasible: " + plan.reason;
        return false;
    }
    plan_ = plan;
    succeeded_.reset();
    outcomeReason_.clear();
    outcomeDetail_.clear();
    startCentroid_ = observation.objectCentroid;
    // An object still held from an earlier grasp stays where the hand let it go.
    if (world_) world_->release();
    // The fingers open on the way, so that they pass around the object on the approach.
    ArmCommandResult r = driver_.setFingers(FingerClosure{});
    if (r.accepted) r = driver_.moveToJoints(plan.pregraspJoints, options_.jointSpeedFraction);
    if (!r.accepted) {
        fail("to pre-grasp refused: " + r.reason);
        return false;
    }
    enter(GraspPhase::ToPregrasp);
    return true;
}

void GraspExecution::enter(GraspPhase phase) {
    phase_ = phase;
    status_ = progress();
}

void GraspExecution::fail(const std::string& why) {
    phase_ = GraspPhase::Failed;
    status_ = "failed: " + why;
}

void GraspExecution::halt(GraspPhase phase, const std::string& status, StopCause cause) {
    driver_.stop(cause);
    if (phase == GraspPhase::Aborted) {
        // An abort is the execution's own decision, not a fault the user must clear: the stop
        // is taken at once and the latched "stopped by the user" cleared.
        driver_.clearFault();
    }
    phase_ = phase;
    status_ = status;
}

void GraspExecution::stop(StopCause cause) {
    if (running()) {
        halt(GraspPhase::Stopped, stopMessage(cause), cause);
    } else {
        driver_.stop(cause);
    }
}

void GraspExecution::requestStop(StopCause cause) {
    stopCause_.store(cause);  // before the flag: whoever takes the flag sees its cause
    stopRequested_.store(true);
    driver_.stop(cause);
}

bool GraspExecution::abortOnObservation(const GraspObservation& observation) {
    if (phase_ != GraspPhase::ToPregrasp && phase_ != GraspPhase::Approach) return false;
    if (!observation.locked) {
        halt(GraspPhase::Aborted, "aborted: the lock was lost");
        return true;
    }
    if (!observation.objectCentroid) return false;  // not seen this frame: nothing to compare
    if (!startCentroid_) {
        startCentroid_ = observation.objectCentroid;
        return false;
    }
    const double moved = (*observation.objectCentroid - *startCentroid_).norm();
    if (moved > options_.maxObjectMotionM) {
        halt(GraspPhase::Aborted, "aborted: the object moved " + metres(moved, "cm", 100.0));
        return true;
    }
    return false;
}

void GraspExecution::advance(double dtSeconds, const GraspObservation& observation) {
    if (stopRequested_.exchange(false)) stop(stopCause_.load());
    if (abortOnObservation(observation)) {
        driver_.advance(0.0);  // takes the stop now, whatever dt is
        return;
    }
    if (!(dtSeconds > 0.0 && std::isfinite(dtSeconds))) return;
    const double controlStep = driver_.controlStepS();
    for (double left = dtSeconds; left > 1e-12;) {
        const double h = std::min(controlStep, left);
        driver_.advance(h);
        left -= h;
        if (running()) step();
    }
    if (running()) status_ = progress();
}

void GraspExecution::step() {
    const ArmFault fault = driver_.fault();
    if (fault.active() && fault.latched) {
        fail(fault.message);
        return;
    }
    if (phase_ == GraspPhase::Lift && world_) world_->follow(driver_.state());
    if (driver_.isMoving()) return;
    const GraspPlan& plan = *plan_;
    switch (phase_) {
        case GraspPhase::ToPregrasp: {
            const ArmCommandResult r = driver_.moveLinear(plan.grasp, options_.linearSpeedMps);
            if (!r.accepted) return fail("approach refused: " + r.reason);
            return enter(GraspPhase::Approach);
        }
        case GraspPhase::Approach: {
            FingerClosure target;
            target.value = {1.0, 1.0, 1.0};
            if (world_) {
                const GraspClosure closure = world_->close(driver_.state());
                target = closure.fingers;
                succeeded_ = closure.succeeded;
                outcomeReason_ = closure.reason;
                outcomeDetail_ = closure.detail;
            }
            const ArmCommandResult r = driver_.setFingers(target);
            if (!r.accepted) return fail("closing refused: " + r.reason);
            return enter(GraspPhase::Close);
        }
        case GraspPhase::Close: {
            const ArmCommandResult r = driver_.moveLinear(plan.lift, options_.linearSpeedMps);
            if (!r.accepted) return fail("lift refused: " + r.reason);
            return enter(GraspPhase::Lift);
        }
        case GraspPhase::Lift:
            phase_ = GraspPhase::Done;
            if (!succeeded_) {
                status_ = "lifted (the grasp is not judged on a real arm)";
            } else {
                status_ = std::string("lifted: ") + outcomeReason_;
            }
            return;
        default:
            return;
    }
}

std::string GraspExecution::progress() const {
    const auto toGo = [&](const Eigen::Isometry3d& target) {
        const Eigen::Isometry3d hand = kinematics_.forwardKinematics(driver_.state().joints);
        return metres((hand.translation() - target.translation()).norm(), "m", 1.0) + " to go";
    };
    switch (phase_) {
        case GraspPhase::ToPregrasp:
            return "to pre-grasp: " + toGo(plan_->pregrasp);
        case GraspPhase::Approach:
            return "approach: " + toGo(plan_->grasp);
        case GraspPhase::Close:
            return outcomeReason_.empty() ? std::string("closing") : "closing: " + outcomeReason_;
        case GraspPhase::Lift:
            return "lift: " + toGo(plan_->lift);
        default:
            return status_;
    }
}

}  // namespace lasergrasp::core
