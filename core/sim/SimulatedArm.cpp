#include "sim/SimulatedArm.h"

#include "params/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lasergrasp::core {

namespace {

/// Why the state is not one the arm can be in, or empty.
std::string stateProblem(const ArmState& state) {
    std::string why;
    if (!withinLimits(state.joints, &why)) return "out of joint limits: " + why;
    return fingerClosureProblem(state.fingers);
}

}  // namespace

SimulatedArmOptions simulatedArmOptionsFrom(const ParameterSet& params) {
    SimulatedArmOptions options;
    options.fingerSpeedPerS = params.get(param::arm_sim_finger_speed);
    options.controlStepS = params.get(param::arm_sim_control_step_s);
    options.maxJointAccelRadPerS2 = params.get(param::arm_limits_joint_accel_deg_s2) * M_PI / 180.0;
    options.linear = linearPathOptionsFrom(params);
    options.ik = ikToleranceFrom(params);
    options.envelope = safetyEnvelopeOptionsFrom(params);
    return options;
}

SimulatedArm::SimulatedArm(SimulatedArmOptions options, ArmState initial)
    : ArmDriver(SafetyEnvelope(options.envelope)), options_(options), kinematics_(options.ik) {
    if (const std::string why = stateProblem(initial); !why.empty()) {
        throw std::invalid_argument("simulated arm: the initial state is " + why);
    }
    if (!(options_.fingerSpeedPerS > 0.0) || !(options_.controlStepS > 0.0) ||
        !(options_.maxJointAccelRadPerS2 > 0.0)) {
        throw std::invalid_argument(
            "simulated arm: finger speed, control step and acceleration limit must be > 0");
    }
    state_ = {canonicalJoints(initial.joints), initial.fingers};
    fingerTarget_ = initial.fingers;
}

ArmState SimulatedArm::state() const {
    return state_;
}

void SimulatedArm::applyPendingStop() {
    if (!stopRequested_.exchange(false)) return;
    motion_.reset();
    fingerTarget_ = state_.fingers;
    fault_ = {stopMessage(stopCause_.load()), true};
}

ArmCommandResult SimulatedArm::refuse(const std::string& reason) {
    // A refused command leaves a latched fault as it is: that one says why the arm stopped.
    if (!fault_.latched) fault_ = {reason, false};
    return {false, reason, 0.0};
}

std::string SimulatedArm::refusalBeforeMotion() {
    applyPendingStop();
    if (fault_.latched) return "faulted: " + fault_.message + " (clear the fault first)";
    return {};
}

ArmCommandResult SimulatedArm::start(std::vector<JacoJoints> via, const std::vector<double>& legS) {
    motion_ = Motion{JointTrajectory(std::move(via), legS, options_.maxJointAccelRadPerS2), 0.0};
    fault_ = {};
    return {true, {}, motion_->trajectory.durationS()};
}

ArmCommandResult SimulatedArm::executeJointMove(const CheckedJointMove& move) {
    if (const std::string why = refusalBeforeMotion(); !why.empty()) return refuse(why);
    std::string why;
    if (!withinLimits(move.target(), &why)) return refuse("target out of joint limits: " + why);
    const std::array<double, 6> delta = jointDelta(state_.joints, move.target());
    if (!jointPathWithinLimits(state_.joints, delta, &why)) return refuse(why);
    return start({state_.joints, move.target()}, {jointMotionSeconds(delta, move.speedFraction())});
}

ArmCommandResult SimulatedArm::executeLinearPath(const CheckedLinearPath& checked) {
    if (const std::string why = refusalBeforeMotion(); !why.empty()) return refuse(why);
    const LinearPath& path = checked.path();
    std::vector<double> legS;
    for (std::size_t k = 1; k < path.joints.size(); ++k) {
        const std::array<double, 6> delta = jointDelta(path.joints[k - 1], path.joints[k]);
        const double alongLine =
            (path.poses[k].translation() - path.poses[k - 1].translation()).norm() /
            checked.speedMPerS();
        // The hand slows down where a joint would exceed its speed limit at the asked speed.
        legS.push_back(std::max(alongLine, jointMotionSeconds(delta, 1.0)));
    }
    return start(path.joints, legS);
}

ArmCommandResult SimulatedArm::executeFingers(const CheckedFingers& checked) {
    const FingerClosure& target = checked.target();
    if (const std::string why = refusalBeforeMotion(); !why.empty()) return refuse(why);
    double farthest = 0.0;
    for (int f = 0; f < 3; ++f) {
        farthest = std::max(farthest, std::abs(target.value[f] - state_.fingers.value[f]));
    }
    fingerTarget_ = target;
    if (!fault_.latched) fault_ = {};
    return {true, {}, farthest / options_.fingerSpeedPerS};
}

void SimulatedArm::stop(StopCause cause) {
    // The cause first: a reader that sees the request sees its cause (both sequentially
    // consistent); of two stops at once either cause may be kept.
    stopCause_.store(cause);
    stopRequested_.store(true);
}

void SimulatedArm::clearFault() {
    applyPendingStop();
    fault_ = {};
}

bool SimulatedArm::isMoving() const {
    if (stopRequested_.load()) return false;  // the next step does not move any more
    return motion_.has_value() || state_.fingers.value != fingerTarget_.value;
}

ArmFault SimulatedArm::fault() const {
    if (stopRequested_.load()) return {stopMessage(stopCause_.load()), true};
    return fault_;
}

void SimulatedArm::advance(double dtSeconds) {
    applyPendingStop();
    if (!(dtSeconds > 0.0 && std::isfinite(dtSeconds))) return;
    if (motion_) {
        motion_->elapsedS += dtSeconds;
        state_.joints = motion_->trajectory.at(motion_->elapsedS);
        if (motion_->elapsedS >= motion_->trajectory.durationS()) motion_.reset();
    }
    const double fingerStep = options_.fingerSpeedPerS * dtSeconds;
    for (int f = 0; f < 3; ++f) {
        double& c = state_.fingers.value[f];
        c += std::clamp(fingerTarget_.value[f] - c, -fingerStep, fingerStep);
    }
}

double SimulatedArm::controlStepS() const {
    return options_.controlStepS;
}

ArmCommandResult SimulatedArm::resetTo(const ArmState& state) {
    if (const std::string why = stateProblem(state); !why.empty()) {
        return {false, "cannot reset to a state " + why, 0.0};
    }
    stopRequested_.store(false);
    forgetMotion();
    state_ = {canonicalJoints(state.joints), state.fingers};
    fingerTarget_ = state.fingers;
    motion_.reset();
    fault_ = {};
    return {true, {}, 0.0};
}

}  // namespace lasergrasp::core
