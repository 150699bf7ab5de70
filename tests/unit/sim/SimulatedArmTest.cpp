#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "arm/ArmGeometry.h"
#include "arm/SafetyEnvelope.h"
#include "params/ParameterTable.h"
#include "sim/SimulatedArm.h"

using namespace lasergrasp::core;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kStep = 0.01;
/// How long joints 1-3 (36 deg/s) take to reach full speed at the default 120 deg/s^2.
constexpr double kRampJoint1S = 36.0 / 120.0;

/// Home with joint i (0-based) set to the angle.
JacoJoints homeWith(int i, double angleRad) {
    JacoJoints joints = homePose();
    joints.q[i] = angleRad;
    return joints;
}

/// Advances until the arm stops (at most maxSteps) and returns the number of steps.
int stepsUntilStill(SimulatedArm& arm, int maxSteps = 100000) {
    int steps = 0;
    while (arm.isMoving() && steps < maxSteps) {
        arm.advance(kStep);
        ++steps;
    }
    return steps;
}

/// Largest joint difference, continuous joints compared the short way.
double jointDistance(const JacoJoints& a, const JacoJoints& b) {
    double largest = 0.0;
    for (const double d : jointDelta(a, b)) largest = std::max(largest, std::abs(d));
    return largest;
}

/// A top-down pose above the table in front of the demo mount (base frame), and its joints.
ArmState topDownStart(const JacoKinematics& kinematics) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(0.45, 0.12, 0.20);
    const IkResult ik = kinematics.inverseKinematics(pose, homePose());
    EXPECT_TRUE(ik.ok) << ik.status;
    return {ik.joints, {}};
}

}  // namespace

TEST(SimulatedArm, Joint1Turns90DegreesIn2Point8SecondsAtItsSpeedAndAccelerationLimits) {
    SimulatedArm arm;
    const JacoJoints start = arm.state().joints;
    const JacoJoints target = homeWith(0, start.q[0] + 90 * kDeg);
    const ArmCommandResult result = arm.moveToJoints(target, 1.0);
    ASSERT_TRUE(result.accepted) << result.reason;
    // 2.5 s at 36 deg/s, plus the 0.3 s it takes to reach that speed at 120 deg/s^2 and to
    // brake from it (half of each ramp is covered at full speed's worth).
    EXPECT_NEAR(result.expectedDurationS, 2.5 + kRampJoint1S, 1e-9);
    JacoJoints previous = start;
    double previousSpeed = 0.0;
    int steps = 0;
    while (arm.isMoving() && steps < 1000) {
        arm.advance(kStep);
        ++steps;
        const double speed = std::abs(jointDelta(previous, arm.state().joints)[0]) / kStep;
        EXPECT_LE(speed, 36 * kDeg + 1e-9) << "step " << steps;
        EXPECT_LE(std::abs(speed - previousSpeed) / kStep, 120 * kDeg * 1.001) << "step " << steps;
        previous = arm.state().joints;
        previousSpeed = speed;
    }
    EXPECT_NEAR(steps, 280, 1);
    EXPECT_LE(previousSpeed, 120 * kDeg * kStep * 1.001) << "it came to rest";
    EXPECT_LT(jointDistance(arm.state().joints, target), 1e-9);
}

TEST(SimulatedArm, JointsArriveTogetherAndTheSpeedFractionSlowsThem) {
    SimulatedArm arm;
    JacoJoints target = homePose();
    target.q[0] += 18 * kDeg;  // 1 s alone at 36 deg/s
    target.q[3] -= 96 * kDeg;  // 2 s alone at 48 deg/s: sets the pace
    const ArmCommandResult result = arm.moveToJoints(target, 0.5);
    ASSERT_TRUE(result.accepted) << result.reason;
    // Joint 4 at 24 deg/s reaches it in 0.2 s at 120 deg/s^2.
    EXPECT_NEAR(result.expectedDurationS, 4.0 + 0.2, 1e-9);
    for (int s = 0; s < 210; ++s) arm.advance(kStep);  // half way
    const std::array<double, 6> done = jointDelta(homePose(), arm.state().joints);
    EXPECT_NEAR(done[0], 9 * kDeg, 1e-9);
    EXPECT_NEAR(done[3], -48 * kDeg, 1e-9);
    EXPECT_NEAR(stepsUntilStill(arm), 210, 1);
}

TEST(SimulatedArm, ContinuousJointsTakeTheShortWayRound) {
    SimulatedArm arm(simulatedArmOptionsFrom(ParameterSet()),
                     ArmState{homeWith(0, 170 * kDeg), {}});
    const ArmCommandResult result = arm.moveToJoints(homeWith(0, -170 * kDeg), 1.0);
    ASSERT_TRUE(result.accepted) << result.reason;
    // 20 deg through 180, not 340.
    EXPECT_NEAR(result.expectedDurationS, 20.0 / 36.0 + kRampJoint1S, 1e-9);
    while (arm.isMoving()) {
        arm.advance(kStep);
        EXPECT_GT(std::abs(arm.state().joints.q[0]), 169.9 * kDeg) << "went through 0";
    }
}

TEST(SimulatedArm, LimitedJointsGoTheLongWayRatherThanThroughTheirGap) {
    SimulatedArm arm(simulatedArmOptionsFrom(ParameterSet()), ArmState{homeWith(1, 50 * kDeg), {}});
    const ArmCommandResult result = arm.moveToJoints(homeWith(1, 310 * kDeg), 1.0);
    ASSERT_TRUE(result.accepted) << result.reason;
    EXPECT_NEAR(result.expectedDurationS, 260.0 / 36.0 + kRampJoint1S, 1e-9);
    while (arm.isMoving()) {
        arm.advance(kStep);
        EXPECT_TRUE(withinLimits(arm.state().joints, nullptr));
    }
}

TEST(SimulatedArm, RefusesATargetOutOfTheJointLimitsAndDoesNotMove) {
    SimulatedArm arm;
    const ArmCommandResult result = arm.moveToJoints(homeWith(2, 10 * kDeg), 1.0);
    EXPECT_FALSE(result.accepted);
    EXPECT_EQ(result.reason,
              "outside the safety envelope: the target: out of joint limits: joint 3 at 10.0 deg "
              "is out of its limits 19-341 deg");
    EXPECT_EQ(arm.fault().message, result.reason);
    EXPECT_FALSE(arm.fault().latched);
    EXPECT_FALSE(arm.isMoving());
    for (int s = 0; s < 100; ++s) arm.advance(kStep);
    EXPECT_LT(jointDistance(arm.state().joints, homePose()), 1e-12);
    // The next good command clears a refusal.
    EXPECT_TRUE(arm.moveToJoints(homeWith(2, 30 * kDeg), 1.0).accepted);
    EXPECT_FALSE(arm.fault().active());
}

TEST(SimulatedArm, RefusesAPathThatWouldLeaveTheLimits) {
    const JacoJoints start = homeWith(1, 50 * kDeg);
    std::string why;
    EXPECT_FALSE(jointPathWithinLimits(start, {0, -10 * kDeg, 0, 0, 0, 0}, &why));
    EXPECT_EQ(why, "joint 2 would leave its limits 47-313 deg (from 50.0 deg by -10.0 deg)");
    EXPECT_TRUE(jointPathWithinLimits(start, {0, 10 * kDeg, 0, 0, 0, 0}, nullptr));
    EXPECT_TRUE(jointPathWithinLimits(start, {kPi, 0, 0, 0, 0, 0}, nullptr)) << "continuous";
}

TEST(SimulatedArm, RefusesBadSpeedsAndClosures) {
    SimulatedArm arm;
    EXPECT_EQ(arm.moveToJoints(homePose(), 1.5).reason, "speed fraction 1.5 is outside (0, 1]");
    EXPECT_EQ(arm.moveToJoints(homePose(), 0.0).reason, "speed fraction 0 is outside (0, 1]");
    EXPECT_EQ(arm.moveToJoints(homePose(), std::nan("")).reason,
              "speed fraction nan is outside (0, 1]");
    EXPECT_EQ(arm.setFingers({{0.5, 1.5, 0.0}}).reason, "finger 1 closure 1.5 is outside [0, 1]");
    EXPECT_EQ(arm.moveLinear(arm.kinematics().forwardKinematics(homePose()), 0.5).reason,
              "linear speed 0.5 m/s is outside (0, 0.2]");
    EXPECT_THROW(
        SimulatedArm(simulatedArmOptionsFrom(ParameterSet()), ArmState{homeWith(1, 0.0), {}}),
        std::invalid_argument);
    EXPECT_FALSE(arm.resetTo(ArmState{homePose(), {{2.0, 0, 0}}}).accepted);
}

TEST(SimulatedArm, StopFromAnotherThreadHaltsWithinOneStepUntilTheFaultIsCleared) {
    SimulatedArm arm;
    ASSERT_TRUE(arm.moveToJoints(homeWith(0, homePose().q[0] + 90 * kDeg), 1.0).accepted);
    ASSERT_TRUE(arm.setFingers({{1, 1, 1}}).accepted);
    for (int s = 0; s < 50; ++s) arm.advance(kStep);
    ASSERT_TRUE(arm.isMoving());
    std::thread user([&arm] { arm.stop(); });
    user.join();
    const ArmState atStop = arm.state();
    arm.advance(kStep);
    EXPECT_EQ(arm.state().joints.q, atStop.joints.q) << "moved after stop";
    EXPECT_EQ(arm.state().fingers.value, atStop.fingers.value);
    EXPECT_FALSE(arm.isMoving());
    EXPECT_EQ(arm.fault().message, "stopped by the user");
    EXPECT_TRUE(arm.fault().latched);
    const ArmCommandResult refused = arm.moveToJoints(homePose(), 1.0);
    EXPECT_FALSE(refused.accepted);
    EXPECT_EQ(refused.reason, "faulted: stopped by the user (clear the fault first)");
    EXPECT_EQ(arm.fault().message, "stopped by the user") << "a refusal must not hide the stop";
    arm.clearFault();
    EXPECT_TRUE(arm.moveToJoints(homePose(), 1.0).accepted);
}

TEST(SimulatedArm, FingersCloseAndOpenAtTheFingerSpeed) {
    SimulatedArmOptions options = simulatedArmOptionsFrom(ParameterSet());
    options.fingerSpeedPerS = 2.0;
    SimulatedArm arm(options);
    const ArmCommandResult close = arm.setFingers({{1, 1, 0.5}});
    ASSERT_TRUE(close.accepted);
    EXPECT_NEAR(close.expectedDurationS, 0.5, 1e-12);
    arm.advance(0.1);
    EXPECT_NEAR(arm.state().fingers.value[0], 0.2, 1e-12);
    EXPECT_NEAR(arm.state().fingers.value[2], 0.2, 1e-12);
    EXPECT_NEAR(stepsUntilStill(arm), 40, 1);
    EXPECT_EQ(arm.state().fingers.value, (std::array<double, 3>{1, 1, 0.5}));
    ASSERT_TRUE(arm.setFingers({{0, 0, 0}}).accepted);
    EXPECT_NEAR(stepsUntilStill(arm), 50, 1);
    EXPECT_EQ(arm.state().fingers.value, (std::array<double, 3>{0, 0, 0}));
}

TEST(SimulatedArm, MoveLinearKeepsTheHandOnTheLineWithin1Mm) {
    const JacoKinematics kinematics;
    SimulatedArm arm(simulatedArmOptionsFrom(ParameterSet()), topDownStart(kinematics));
    const Eigen::Isometry3d start = kinematics.forwardKinematics(arm.state().joints);
    // 12 cm down and 8 cm sideways, turning the hand 30 deg about its axis on the way.
    const Eigen::Isometry3d target = Eigen::Translation3d(0.0, 0.08, -0.12) * start *
                                     Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d a = start.translation(), b = target.translation();
    const ArmCommandResult result = arm.moveLinear(target, 0.05);
    ASSERT_TRUE(result.accepted) << result.reason;
    EXPECT_GE(result.expectedDurationS, (b - a).norm() / 0.05 - 1e-9);
    double farthest = 0.0;
    int steps = 0;
    while (arm.isMoving() && steps < 10000) {
        arm.advance(kStep);
        ++steps;
        const Eigen::Vector3d p = kinematics.forwardKinematics(arm.state().joints).translation();
        const double along = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        farthest = std::max(farthest, (p - (a + along * (b - a))).norm());
    }
    EXPECT_LT(farthest, 0.001);
    RecordProperty("farthest_from_line_um", int(farthest * 1e6));
    EXPECT_NEAR(steps * kStep, result.expectedDurationS, kStep);
    const Eigen::Isometry3d end = kinematics.forwardKinematics(arm.state().joints);
    EXPECT_LT((end.translation() - b).norm(), 1e-4);
    EXPECT_LT(Eigen::AngleAxisd(end.linear().transpose() * target.linear()).angle(), 0.01);
}

TEST(SimulatedArm, RefusesPosesAndLinesOutOfReach) {
    SimulatedArm arm;
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() = Eigen::Vector3d(1.5, 0.0, 0.3);
    const ArmCommandResult pose = arm.moveToPose(far, 1.0);
    EXPECT_FALSE(pose.accepted);
    EXPECT_EQ(pose.reason.rfind("out of reach: unreachable: the target is 1.50 m", 0), 0)
        << pose.reason;
    const ArmCommandResult line = arm.moveLinear(far, 0.1);
    EXPECT_FALSE(line.accepted);
    // Near full stretch the line fails on a joint jump or on an unreachable waypoint.
    EXPECT_EQ(line.reason.rfind("straight line not feasible: ", 0), 0) << line.reason;
    EXPECT_FALSE(arm.isMoving());
}

TEST(SimulatedArm, MoveToPosePutsTheHandThere) {
    const JacoKinematics kinematics;
    SimulatedArm arm;
    const Eigen::Isometry3d target = kinematics.forwardKinematics(topDownStart(kinematics).joints);
    ASSERT_TRUE(arm.moveToPose(target, 1.0).accepted);
    stepsUntilStill(arm);
    const Eigen::Isometry3d end = kinematics.forwardKinematics(arm.state().joints);
    EXPECT_LT((end.translation() - target.translation()).norm(), 1e-4);
}

TEST(SimulatedArm, OptionsComeFromTheParameterTable) {
    ParameterSet params;
    params.set(param::arm_sim_finger_speed, 0.5);
    params.set(param::arm_sim_control_step_s, 0.02);
    params.set(param::arm_linear_max_joint_step_deg, 5.0);
    const SimulatedArmOptions options = simulatedArmOptionsFrom(params);
    EXPECT_DOUBLE_EQ(options.fingerSpeedPerS, 0.5);
    EXPECT_DOUBLE_EQ(SimulatedArm(options).controlStepS(), 0.02);
    EXPECT_NEAR(options.linear.maxJointStepRad, 5.0 * kDeg, 1e-12);
    EXPECT_NEAR(options.maxJointAccelRadPerS2, 120.0 * kDeg, 1e-12);
}

TEST(SimulatedArm, RefusesAMotionOutOfItsEnvelopeBeforeItMovesAndSlowsOneNearTheUser) {
    SimulatedArmOptions options = simulatedArmOptionsFrom(ParameterSet());
    // So high that the ramps to speed take no time: the durations below are the speeds'.
    options.maxJointAccelRadPerS2 = 1e9;
    const Eigen::Isometry3d home = JacoKinematics().forwardKinematics(homePose());
    // The user's box from 8 to 16 cm below the hand's tool point: a move there enters it.
    const Eigen::Vector3d below = home.translation() - Eigen::Vector3d(0, 0, 0.12);
    options.envelope.user = Eigen::AlignedBox3d(below - Eigen::Vector3d::Constant(0.04),
                                                below + Eigen::Vector3d::Constant(0.04));
    SimulatedArm arm(options);
    Eigen::Isometry3d down = home;
    down.translation() = below;
    const ArmCommandResult refused = arm.moveLinear(down, 0.05);
    EXPECT_FALSE(refused.accepted);
    EXPECT_EQ(refused.reason.rfind("outside the safety envelope: waypoint ", 0), 0)
        << refused.reason;
    EXPECT_EQ(arm.fault().message, refused.reason);
    EXPECT_FALSE(arm.isMoving());
    EXPECT_EQ(arm.checkedMotions(), 0u);

    // 2 cm down stays clear of the box but comes within arm.envelope.near_user_m of it, so it
    // goes at half speed.
    Eigen::Isometry3d littleDown = home;
    littleDown.translation().z() -= 0.02;
    const ArmCommandResult slowed = arm.moveLinear(littleDown, 0.05);
    ASSERT_TRUE(slowed.accepted) << slowed.reason;
    EXPECT_EQ(arm.checkedMotions(), 1u);
    SimulatedArmOptions free = options;
    free.envelope = simulatedArmOptionsFrom(ParameterSet()).envelope;
    SimulatedArm unhindered(free);
    const ArmCommandResult normal = unhindered.moveLinear(littleDown, 0.05);
    ASSERT_TRUE(normal.accepted);
    EXPECT_NEAR(slowed.expectedDurationS, normal.expectedDurationS / options.envelope.nearUserSpeed,
                1e-9);
}

TEST(SimulatedArm, AWatchdogsStopSaysWhyItHalted) {
    SimulatedArm arm;
    ASSERT_TRUE(arm.moveToJoints(homeWith(0, 0.5), 1.0).accepted);
    arm.stop(StopCause::CameraSilent);
    EXPECT_FALSE(arm.isMoving());
    EXPECT_EQ(arm.fault().message, "halted: the camera stopped sending frames");
    arm.advance(kStep);
    EXPECT_TRUE(arm.fault().latched);
    EXPECT_EQ(arm.fault().message, "halted: the camera stopped sending frames");
}

TEST(SimulatedArm, ClosingTheFingersIsCheckedAgainstTheEnvelopeToo) {
    // A small keep-out box where finger 1's tip goes when the hand closes, clear of the open hand
    // (the space between open fingers is free).
    FingerClosure closed;
    closed.value = {1.0, 1.0, 1.0};
    const ArmLinkPoses poses = armLinkPoses(ArmState{homePose(), closed});
    const Eigen::Vector3d tip = poses[distalLink(1)] * linkProxies(distalLink(1)).front().b;
    SimulatedArmOptions options = simulatedArmOptionsFrom(ParameterSet());
    options.envelope.user = Eigen::AlignedBox3d(tip - Eigen::Vector3d::Constant(0.002),
                                                tip + Eigen::Vector3d::Constant(0.002));
    SimulatedArm arm(options);
    const ArmCommandResult refused = arm.setFingers(closed);
    EXPECT_FALSE(refused.accepted);
    EXPECT_EQ(refused.reason.rfind("outside the safety envelope: the target: the finger ", 0), 0u)
        << refused.reason;
    EXPECT_FALSE(arm.isMoving());
    FingerClosure half;
    half.value = {0.2, 0.2, 0.2};
    EXPECT_TRUE(arm.setFingers(half).accepted) << "a little closing stays clear of it";
}

TEST(SimulatedArm, AShortMoveAcceleratesAndBrakesWithoutReachingFullSpeed) {
    SimulatedArm arm;
    // 2 deg of joint 1: 0.056 s at full speed, shorter than the 0.3 s ramp to it.
    const ArmCommandResult result = arm.moveToJoints(homeWith(0, homePose().q[0] + 2 * kDeg), 1.0);
    ASSERT_TRUE(result.accepted) << result.reason;
    const double nominal = 2.0 / 36.0;
    EXPECT_NEAR(result.expectedDurationS, 2.0 * std::sqrt(nominal * kRampJoint1S), 1e-9);
    JacoJoints previous = arm.state().joints;
    double fastest = 0.0;
    while (arm.isMoving()) {
        arm.advance(kStep);
        fastest = std::max(fastest, std::abs(jointDelta(previous, arm.state().joints)[0]) / kStep);
        previous = arm.state().joints;
    }
    EXPECT_LT(fastest, 0.5 * 36 * kDeg);
    EXPECT_NEAR(jointDelta(homePose(), arm.state().joints)[0], 2 * kDeg, 1e-9);
}
