#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "arm/JacoKinematics.h"
#include "eval/ArmBenchmark.h"
#include "params/ParameterTable.h"
#include "support/TestData.h"
#include "support/Xacro.h"

using namespace lasergrasp::core;
using lasergrasp::test::urdfOrigin;
using lasergrasp::test::xacroProperties;
using lasergrasp::test::xacroText;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

JacoJoints degrees(double q1, double q2, double q3, double q4, double q5, double q6) {
    return {{q1 * kDeg, q2 * kDeg, q3 * kDeg, q4 * kDeg, q5 * kDeg, q6 * kDeg}};
}

Eigen::Matrix3d rotX(double angle) {
    return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).matrix();
}

double rotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return std::abs(Eigen::AngleAxisd(a.transpose() * b).angle());
}

/// Expects FK at `joints` to be a hand-computed pose, to the 7 decimals the computation keeps.
void expectForward(const JacoJoints& joints, const Eigen::Vector3d& position,
                   const Eigen::Matrix3d& rotation) {
    const Eigen::Isometry3d pose = JacoKinematics().forwardKinematics(joints);
    EXPECT_LT((pose.translation() - position).cwiseAbs().maxCoeff(), 1e-6)
        << pose.translation().transpose();
    EXPECT_LT(rotationDistance(pose.linear(), rotation), 1e-9);
}

// Sizes the hand computations below use: sa / sin(2 aa) = 0.5 / 0.8660254 = 0.5773503, so
// d4b = 0.2073 + 0.5773503 * 0.0741 = 0.2500817, d5b = 2 * 0.0427817 = 0.0855633 and
// d6b = 0.0427817 + 0.160 = 0.2027817 m.

TEST(JacoKinematics, ForwardAtTheAllZeroDhConfiguration) {
    // DH angles all zero are Kinova angles (0, 90, 270, 0, 180, -90) deg (theta1 = -q1,
    // theta2 = q2 - 90, theta3 = q3 + 90, theta5 = q5 - 180, theta6 = q6 + 90). Chaining
    // Tz(d) Tx(a) Rx(alpha) by hand:
    //   frame 1: (0, 0, D1 = 0.2755), R = Rx(90)
    //   frame 2: + R1 (D2, 0, 0) = (0.41, 0, 0.2755), R = Rx(90) Rx(180) = Rx(-90)
    //   frame 3: + R2 (0, 0, -e2) = (0.41, -0.0098, 0.2755), R = Rx(-90) Rx(90) = I
    //   frame 4: + (0, 0, -d4b) = (0.41, -0.0098, 0.0254183), R = Rx(60)
    //   frame 5: + Rx(60) (0, 0, -d5b) = + (0, 0.0741, -0.0427817) = (0.41, 0.0643, -0.0173634),
    //            R = Rx(120)
    //   frame 6: + Rx(120) (0, 0, -d6b) = + (0, 0.1756141, 0.1013908)
    //            = (0.41, 0.2399141, 0.0840275), R = Rx(120) Rx(180) = Rx(-60)
    expectForward(degrees(0, 90, 270, 0, 180, -90), {0.41, 0.2399141, 0.0840275}, rotX(-60 * kDeg));
}

TEST(JacoKinematics, ForwardWithTheUpperArmStraightUp) {
    // DH theta2 = 90 deg, the rest zero: Kinova (0, 180, 270, 0, 180, -90) deg. The upper arm
    // points up, so the elbow is at (0, 0, D1 + D2 = 0.6855) with frame 2 rotated to
    // R2 = Rx(90) Rz(90) Rx(180) = [0 1 0; 0 0 1; 1 0 0]. From frame 2 on the chain is the one of
    // the all-zero case, where the end effector sits at Rx(-90)^T ((0.41, 0.2399141, 0.0840275)
    // - (0.41, 0, 0.2755)) = (0, 0.1914725, 0.2399141) in frame 2; R2 maps that to
    // (0.1914725, 0.2399141, 0), so the end effector is at (0.1914725, 0.2399141, 0.6855), and
    // its rotation is R2 Rx(-90)^T Rx(-60) = R2 Rx(30).
    Eigen::Matrix3d r2;
    r2 << 0, 1, 0, 0, 0, 1, 1, 0, 0;
    expectForward(degrees(0, 180, 270, 0, 180, -90), {0.1914725, 0.2399141, 0.6855},
                  r2 * rotX(30 * kDeg));
}

TEST(JacoKinematics, ForwardMatchesKinovaRosUrdf) {
    // kinova-ros's xacro has the real joint frames (the drake URDF's are from an older release,
    // per ../shared/data/README.md), and its joint angles are Kinova's, as JacoJoints.
    const std::string xacro = "jaco/kinova-ros/urdf/j2n6s300.xacro";
    LASERGRASP_REQUIRE_SHARED_DATA(xacro);
    std::map<std::string, std::string> property =
        xacroProperties(xacroText(lasergrasp::test::sharedDataPath(xacro)));
    std::array<Eigen::Isometry3d, 7> origins;
    const std::array<std::string, 7> names = {"joint_1", "joint_2", "joint_3",           "joint_4",
                                              "joint_5", "joint_6", "joint_end_effector"};
    for (int i = 0; i < 7; ++i) {
        ASSERT_TRUE(property.count(names[i] + "_origin_xyz")) << names[i] << " not in " << xacro;
        if (i < 6) {
            ASSERT_EQ(property[names[i] + "_axis_xyz"], "0 0 1");
        }
        origins[i] =
            urdfOrigin(property[names[i] + "_origin_xyz"], property[names[i] + "_origin_rpy"]);
    }

    JacoKinematics kinematics;
    double worstPositionM = 0.0;
    double worstRotationRad = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        const JacoJoints joints = randomJointsWithinLimits(7, trial);
        Eigen::Isometry3d urdf = Eigen::Isometry3d::Identity();
        for (int i = 0; i < 6; ++i) {
            urdf = urdf * origins[i] * Eigen::AngleAxisd(joints.q[i], Eigen::Vector3d::UnitZ());
        }
        urdf = urdf * origins[6];
        const Eigen::Isometry3d dh = kinematics.forwardKinematics(joints);
        worstPositionM = std::max(worstPositionM, (urdf.translation() - dh.translation()).norm());
        worstRotationRad = std::max(worstRotationRad, rotationDistance(urdf.linear(), dh.linear()));
    }
    // The xacro rounds the wrist segments (0.03703, 0.06414: 0.07406 m instead of 0.0741), so the
    // two models agree to a fraction of a millimetre, not exactly.
    RecordProperty("worst_position_mm", std::to_string(worstPositionM * 1000.0));
    RecordProperty("worst_rotation_rad", std::to_string(worstRotationRad));
    EXPECT_LT(worstPositionM, 3e-4);
    EXPECT_LT(worstRotationRad, 1e-6);
}

TEST(JacoKinematics, InverseRoundTripOverRandomReachablePoses) {
    JacoKinematics kinematics;
    std::mt19937 rng(42);
    std::normal_distribution<double> perturbation(0.0, 0.15);
    int failures = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const JacoJoints truth = randomJointsWithinLimits(42, trial);
        const Eigen::Isometry3d target = kinematics.forwardKinematics(truth);
        JacoJoints seed = truth;
        for (double& q : seed.q) q += perturbation(rng);
        const IkResult result = kinematics.inverseKinematics(target, seed);
        if (!result.ok) {
            ADD_FAILURE() << "trial " << trial << ": " << result.status;
            ++failures;
            continue;
        }
        std::string why;
        EXPECT_TRUE(withinLimits(result.joints, &why)) << why;
        for (int i : {0, 3, 4, 5}) {
            EXPECT_GT(result.joints.q[i], -kPi);
            EXPECT_LE(result.joints.q[i], kPi);
        }
        const Eigen::Isometry3d reached = kinematics.forwardKinematics(result.joints);
        EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-4) << trial;
        EXPECT_LT(rotationDistance(reached.linear(), target.linear()), 0.01) << trial;
        EXPECT_EQ(result.status.rfind("reached: position error ", 0), 0u) << result.status;
    }
    EXPECT_EQ(failures, 0);
}

TEST(JacoKinematics, RandomJointsAreWithinTheLimitsAndRepeatable) {
    for (int i = 0; i < 100; ++i) {
        std::string why;
        EXPECT_TRUE(withinLimits(randomJointsWithinLimits(3, i), &why)) << why;
    }
    EXPECT_EQ(randomJointsWithinLimits(3, 5).q, randomJointsWithinLimits(3, 5).q);
    EXPECT_NE(randomJointsWithinLimits(3, 5).q, randomJointsWithinLimits(3, 6).q);
}

TEST(JacoKinematics, InverseFromAnUnusableSeedStartsAtHome) {
    JacoKinematics kinematics;
    const Eigen::Isometry3d target = kinematics.forwardKinematics(degrees(30, 160, 60, 0, 90, 0));
    JacoJoints seed;
    seed.q.fill(std::numeric_limits<double>::quiet_NaN());
    const IkResult result = kinematics.inverseKinematics(target, seed);
    EXPECT_TRUE(result.ok) << result.status;
}

TEST(JacoKinematics, TargetBeyondTheReachIsReported) {
    JacoKinematics kinematics;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() << 2.0, 0.0, 0.2755;
    const IkResult result = kinematics.inverseKinematics(target, homePose());
    EXPECT_FALSE(result.ok);
    EXPECT_EQ(result.status,
              "unreachable: the target is 2.00 m from the shoulder, the arm reaches 0.93 m");
}

TEST(JacoKinematics, NotANumberTargetIsReported) {
    JacoKinematics kinematics;
    Eigen::Isometry3d target = kinematics.forwardKinematics(homePose());
    target.translation().y() = std::numeric_limits<double>::quiet_NaN();
    const IkResult result = kinematics.inverseKinematics(target, homePose());
    EXPECT_FALSE(result.ok);
    EXPECT_EQ(result.status, "invalid target: the pose has a value that is not a finite number");

    Eigen::Isometry3d skewed = kinematics.forwardKinematics(homePose());
    skewed.linear() *= 2.0;
    EXPECT_EQ(kinematics.inverseKinematics(skewed, homePose()).status,
              "invalid target: its rotation is not a proper orthonormal matrix");
}

TEST(JacoKinematics, JointLimits) {
    std::string why;
    EXPECT_TRUE(withinLimits(homePose(), &why)) << why;
    EXPECT_TRUE(withinLimits(degrees(720, 47, 341, -500, 1000, 3), &why)) << why;

    EXPECT_FALSE(withinLimits(degrees(0, 20, 180, 0, 0, 0), &why));
    EXPECT_EQ(why, "joint 2 at 20.0 deg is out of its limits 47-313 deg");
    EXPECT_FALSE(withinLimits(degrees(0, 180, -10, 0, 0, 0), &why));
    EXPECT_EQ(why, "joint 3 at 350.0 deg is out of its limits 19-341 deg");
    EXPECT_FALSE(withinLimits(degrees(0, 180, 180, std::nan(""), 0, 0), &why));
    EXPECT_EQ(why, "joint 4 is not a finite number");
    EXPECT_FALSE(withinLimits(degrees(0, 320, 180, 0, 0, 0), nullptr));

    const auto& limits = jacoJointLimits();
    for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(limits[i].maxSpeedRadPerS, (i < 3 ? 36 : 48) * kDeg, 1e-12) << i;
        EXPECT_EQ(limits[i].continuous, i != 1 && i != 2) << i;
    }
}

TEST(JacoKinematics, HomeIsKinovasHomeWrapped) {
    const JacoJoints home = homePose();
    EXPECT_NEAR(home.q[0], 4.8046852 - 2 * kPi, 1e-9);
    EXPECT_NEAR(home.q[1], 2.92482, 1e-9);
    EXPECT_NEAR(home.q[3], 4.2031852 - 2 * kPi, 1e-9);
}

TEST(JacoKinematics, ToleranceComesFromTheParameterTable) {
    const IkTolerance tolerance = ikToleranceFrom(ParameterSet());
    EXPECT_DOUBLE_EQ(tolerance.positionM, 1e-4);
    EXPECT_DOUBLE_EQ(tolerance.rotationRad, 0.01);
}

}  // namespace
