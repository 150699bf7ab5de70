#include "arm/ArmDriver.h"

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
    envelope_ = std::move(envelope);
}

std::optional<ArmCommandResult> ArmDriver::refusalWhenFaulted() {
    const ArmFault f = fault();
    if (!f.latched) return std::nullopt;
    return refuse("faulted: " + f.message + " (clear the fault first)");
}

ArmCommandResult ArmDriver::moveToJoints(const JacoJoints& target, double speedFraction) {
    if (auto refused = refusalWhenFaulted()) return *refused;
    if (auto why = speedProblem(speedFraction, 1.0, "speed fraction", ""); !why.empty()) {
        return refuse(why);
    }
    const ArmState now = state();
    const EnvelopeCheck check = envelope_.checkPath({now.joints, target}, now.fingers);
    if (!check.ok) return refuse("outside the safety envelope: " + check.reason);
    ++checkedMotions_;
    return executeJointMove(CheckedJointMove(target, speedFraction * check.speedFactor));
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
    const EnvelopeCheck check = envelope_.checkPath(path.joints, now.fingers);
    if (!check.ok) return refuse("outside the safety envelope: " + check.reason);
    ++checkedMotions_;
    return executeLinearPath(CheckedLinearPath(std::move(path), speedMPerS * check.speedFactor));
}

}  // namespace lasergrasp::core
