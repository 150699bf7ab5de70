#pragma once

#include <atomic>
#include <optional>
#include <vector>

#include "arm/ArmDriver.h"
#include "arm/ArmPath.h"
#include "arm/JacoKinematics.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// Settings of the simulated arm.
struct SimulatedArmOptions {
    double fingerSpeedPerS{};        ///< closure per second: 1 closes an open finger in 1 s
    double controlStepS{};           ///< the period the owner advances the arm at
    double maxJointAccelRadPerS2{};  ///< every motion starts and ends within this acceleration
    LinearPathOptions linear;
    IkTolerance ik;
    SafetyEnvelopeOptions envelope;
};

/// The options from the parameter table (arm.sim.*, arm.limits.*, arm.linear.*, arm.ik.*,
/// arm.envelope.*).
SimulatedArmOptions simulatedArmOptionsFrom(const ParameterSet& params);

/// The Jaco 2 simulated by time-stepped motion within its limits: joints move along joint-space
/// legs (one per command, one per waypoint of a linear move), each at most at its speed limit
/// times the speed fraction, all arriving together, from rest to rest with every change of
/// velocity within the joint acceleration limit (JointTrajectory in arm/ArmPath.h; the E-stop
/// halts at once); fingers move at the finger speed. The
/// motion advances only in advance(dt), so a test or a bench runs as fast as it computes and the
/// same commands always give the same trajectory.
class SimulatedArm final : public ArmDriver {
public:
    /// The arm at rest at `initial`; throws std::invalid_argument, saying why, when its joints are
    /// out of the limits or a finger closure is outside [0, 1].
    explicit SimulatedArm(SimulatedArmOptions options = simulatedArmOptionsFrom(ParameterSet()),
                          ArmState initial = ArmState{homePose(), {}});

    ArmState state() const override;
    using ArmDriver::stop;
    void stop(StopCause cause) override;
    void clearFault() override;
    bool isMoving() const override;
    ArmFault fault() const override;
    /// Integrates dtSeconds of motion; a dt that is not a positive finite number does nothing.
    void advance(double dtSeconds) override;
    double controlStepS() const override;

    /// Puts the arm at `state` at once, at rest and without a fault (between trials); refused
    /// with the reason, and nothing changed, when the state is not within the limits.
    ArmCommandResult resetTo(const ArmState& state);

    const JacoKinematics& kinematics() const override { return kinematics_; }

protected:
    ArmCommandResult executeJointMove(const CheckedJointMove& move) override;
    ArmCommandResult executeLinearPath(const CheckedLinearPath& path) override;
    ArmCommandResult executeFingers(const CheckedFingers& fingers) override;
    LinearPathOptions linearPathOptions() const override { return options_.linear; }
    ArmCommandResult refuse(const std::string& reason) override;

private:
    /// One command's timed path and how far it has come.
    struct Motion {
        JointTrajectory trajectory;
        double elapsedS = 0.0;
    };

    void applyPendingStop();
    /// The reason a motion command is refused before looking at it, or empty.
    std::string refusalBeforeMotion();
    /// Starts moving through the via points, leg k in legS[k] s at its nominal speed.
    ArmCommandResult start(std::vector<JacoJoints> via, const std::vector<double>& legS);

    SimulatedArmOptions options_;
    JacoKinematics kinematics_;
    ArmState state_;
    std::optional<Motion> motion_;
    FingerClosure fingerTarget_;
    ArmFault fault_;
    std::atomic<bool> stopRequested_{false};
    std::atomic<StopCause> stopCause_{StopCause::User};  ///< of the pending stop
};

}  // namespace lasergrasp::core
