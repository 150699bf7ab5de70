#include "arm/ArmDriver.h"

#include <algorithm>
#include <sstream>

namespace lasergrasp::core {

namespace {

/// Why a speed is not in (0, max], or empty.
std::string speedProblem(double speed, double max, const char* what, const char* unit) {
    if (speed > 0.0 && speed <= max) return {};
    std::ostringstream out;
    out << what << ' ' << speed << unit << " is outside (0, " << max << "]";
    return out.str();
}

}  // namespace

std::string fingerClosureProblem(const FingerClosure& closure) {
    for (int f = 0; f < 3; ++f) {
        const double c = closure.value[std::size_t(f)];
        if (!(c >= 0.0 && c <= 1.0)) {
            std::ostringstream out;
            out << "finger " << f << " closure " << c << " is outside [0, 1]";
            return out.str();
        }
    }
    return {};
}

void ArmDriver::forgetMotion() {
    motionPath_.clear();
    fingerTarget_.reset();
}

const char* stopMessage(StopCause cause) {
    switch (cause) {
        case StopCause::CameraSilent:
            return "halted: the camera stopped sending frames";
        case StopCause::FrameStale:
            return "halted: the pipeline fell behind the camera";
        case StopCause::ScreenSilent:
            return "halted: the screen stopped answering";
        case StopCause::User:
            break;
    }
    return "stopped by the user";
}

void ArmDriver::setEnvelopeOptions(const SafetyEnvelopeOptions& options) {
    SafetyEnvelope envelope(options);
    envelope.setTable(envelope_.table());
    envelope.setObstacles(envelope_.obstacles());
    envelope_ = std::move(envelope);
}

std::optional<ArmCommandResult> ArmDriver::refusalWhenFaulted() {
    const ArmFault f = fault();
    if (!f.latched) return std::nullopt;
    return refuse("faulted: " + f.message + " (clear the fault first)");
}

EnvelopeCheck ArmDriver::checkPath(const std::vector<JacoJoints>& path,
                                   const FingerClosure& fingerTarget) const {
    const FingerClosure now = state().fingers;
    EnvelopeCheck check = envelope_.checkPath(path, now);
    if (!check.ok || fingerTarget.value == now.value) return check;
    const EnvelopeCheck closing = envelope_.checkPath(path, fingerTarget);
    if (!closing.ok) return closing;
    check.speedFactor = std::min(check.speedFactor, closing.speedFactor);
    return check;
}

void ArmDriver::noteAccepted(const ArmCommandResult& result, std::vector<JacoJoints> path,
                             const FingerClosure& fingerTarget) {
    if (!result.accepted) return;
    ++checkedMotions_;
    motionPath_ = std::move(path);
    fingerTarget_ = fingerTarget;
}

ArmCommandResult ArmDriver::moveToJoints(const JacoJoints& target, double speedFraction) {
    if (auto refused = refusalWhenFaulted()) return *refused;
    if (auto why = speedProblem(speedFraction, 1.0, "speed fraction", ""); !why.empty()) {
        return refuse(why);
    }
    const ArmState now = state();
    const FingerClosure fingers = fingerTarget_.value_or(now.fingers);
    std::vector<JacoJoints> path{now.joints, target};
    const EnvelopeCheck check = checkPath(path, fingers);
    if (!check.ok) return refuse("outside the safety envelope: " + check.reason);
    const ArmCommandResult r =
        executeJointMove(CheckedJointMove(target, speedFraction * check.speedFactor));
    noteAccepted(r, std::move(path), fingers);
    return r;
}

ArmCommandResult ArmDriver::setFingers(const FingerClosure& target) {
    if (auto refused = refusalWhenFaulted()) return *refused;
    if (const std::string why = fingerClosureProblem(target); !why.empty()) return refuse(why);
    const ArmState now = state();
    std::vector<JacoJoints> path = isMoving() ? motionPath_ : std::vector<JacoJoints>{};
    if (path.empty()) path = {now.joints};
    const EnvelopeCheck check = checkPath(path, target);
    if (!check.ok) return refuse("outside the safety envelope: " + check.reason);
    const ArmCommandResult r = executeFingers(CheckedFingers(target));
    noteAccepted(r, std::move(path), target);
    return r;
}

ArmCommandResult ArmDriver::moveToPose(const Eigen::Isometry3d& baseFromEndEffector,
                                       double speedFraction) {
    if (auto refused = refusalWhenFaulted()) return *refused;
    const IkResult ik = kinematics().inverseKinematics(baseFromEndEffector, state().joints);
    switch (ik.failure) {
        case IkFailure::None:
            return moveToJoints(ik.joints, speedFraction);
        case IkFailure::JointLimits:
            return refuse("outside joint limits: " + ik.status);
        case IkFailure::InvalidTarget:
            return refuse(ik.status);
        case IkFailure::OutOfReach:
            break;
    }
    return refuse("out of reach: " + ik.status);
}

ArmCommandResult ArmDriver::moveLinear(const Eigen::Isometry3d& baseFromEndEffector,
                                       double speedMPerS) {
    if (auto refused = refusalWhenFaulted()) return *refused;
    if (auto why = speedProblem(speedMPerS, kJacoMaxLinearSpeedMps, "linear speed", " m/s");
        !why.empty()) {
        return refuse(why);
    }
    const ArmState now = state();
    LinearPath path =
        planLinearPath(kinematics(), now.joints, baseFromEndEffector, linearPathOptions());
    if (!path.ok) return refuse("straight line not feasible: " + path.reason);
    const FingerClosure fingers = fingerTarget_.value_or(now.fingers);
    const EnvelopeCheck check = checkPath(path.joints, fingers);
    if (!check.ok) return refuse("outside the safety envelope: " + check.reason);
    std::vector<JacoJoints> joints = path.joints;
    const ArmCommandResult r =
        executeLinearPath(CheckedLinearPath(std::move(path), speedMPerS * check.speedFactor));
    noteAccepted(r, std::move(joints), fingers);
    return r;
}

}  // namespace lasergrasp::core
