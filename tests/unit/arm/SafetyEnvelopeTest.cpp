#include <gtest/gtest.h>

#include "arm/ArmGeometry.h"
#include "arm/SafetyEnvelope.h"
#include "params/ParameterTable.h"

using namespace lasergrasp::core;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

SafetyEnvelopeOptions defaults() {
    return safetyEnvelopeOptionsFrom(ParameterSet());
}

/// Where the hand's tool point is at Kinova's home pose (about (0.15, -0.22, 0.51)).
Eigen::Vector3d homeHand() {
    return armLinkPoses(ArmState{homePose(), {}}).baseFromEndEffector.translation();
}

/// A box of the half size around p (the tool point is in the free space between open fingers:
/// a box must be 8 cm wide to meet a finger).
Eigen::AlignedBox3d boxAround(const Eigen::Vector3d& p, double halfSize = 0.04) {
    return Eigen::AlignedBox3d(p - Eigen::Vector3d::Constant(halfSize),
                               p + Eigen::Vector3d::Constant(halfSize));
}

bool startsWith(const std::string& text, const std::string& start) {
    return text.rfind(start, 0) == 0;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST(SafetyEnvelope, TheHomePoseIsInsideTheDefaultEnvelopeAndFarFromTheUser) {
    const SafetyEnvelope envelope(defaults());
    bool nearUser = true;
    EXPECT_EQ(envelope.problem(ArmState{homePose(), {}}, &nearUser), "");
    EXPECT_FALSE(nearUser);
}

TEST(SafetyEnvelope, NamesTheLinkThatEntersTheUsersBoxOrLeavesTheWorkspace) {
    SafetyEnvelopeOptions o = defaults();
    o.user = boxAround(homeHand());
    const std::string intrusion = SafetyEnvelope(o).problem(ArmState{homePose(), {}});
    EXPECT_TRUE(startsWith(intrusion, "the ") &&
                contains(intrusion, " would enter the user's keep-out box (by "))
        << intrusion;
    o.userKeepOut = false;
    EXPECT_EQ(SafetyEnvelope(o).problem(ArmState{homePose(), {}}), "") << "the box is off";
    o.workspace.max().x() = homeHand().x() - 0.1;
    const std::string outside = SafetyEnvelope(o).problem(ArmState{homePose(), {}});
    EXPECT_TRUE(contains(outside, " would leave the workspace box (by ")) << outside;
}

TEST(SafetyEnvelope, KeepsTheHandAboveTheMeasuredTableOnly) {
    SafetyEnvelope envelope(defaults());
    const ArmState home{homePose(), {}};
    // A table top 10 cm above the hand: the hand would be under it.
    envelope.setTable(Eigen::Vector4d(0, 0, 1, -(homeHand().z() + 0.10)));
    EXPECT_TRUE(startsWith(envelope.problem(home), "the wrist 2 would be "))
        << envelope.problem(home);
    envelope.setTable(Eigen::Vector4d(0, 0, 1, 0.0));  // the table at the base plate's height
    EXPECT_EQ(envelope.problem(home), "");
    envelope.setTable(std::nullopt);
    EXPECT_EQ(envelope.problem(home), "") << "no table measured: nothing to check";
}

TEST(SafetyEnvelope, ChecksBetweenWaypointsAndSlowsAMotionNearTheUser) {
    SafetyEnvelopeOptions o = defaults();
    o.user = boxAround(homeHand());
    const SafetyEnvelope envelope(o);
    // Joint 1 from -40 to +40 deg about home sweeps the hand through home, into the box, while
    // both ends are clear of it.
    JacoJoints left = homePose(), right = homePose();
    left.q[0] -= 40 * kDeg;
    right.q[0] += 40 * kDeg;
    const EnvelopeCheck sweep = envelope.checkPath({left, right}, {});
    EXPECT_FALSE(sweep.ok);
    EXPECT_TRUE(startsWith(sweep.reason, "on the way to the target: the ")) << sweep.reason;

    o.userKeepOut = true;
    o.user = boxAround(homeHand() + Eigen::Vector3d(0, 0, 0.15), 0.02);  // 13 cm above it
    const EnvelopeCheck near = SafetyEnvelope(o).checkPath({homePose()}, {});
    EXPECT_TRUE(near.ok) << near.reason;
    EXPECT_DOUBLE_EQ(near.speedFactor, o.nearUserSpeed);
    const EnvelopeCheck far = SafetyEnvelope(defaults()).checkPath({homePose()}, {});
    EXPECT_DOUBLE_EQ(far.speedFactor, 1.0);
}

TEST(SafetyEnvelope, RefusesAnInvertedBox) {
    SafetyEnvelopeOptions o = defaults();
    std::swap(o.workspace.min(), o.workspace.max());
    EXPECT_THROW(SafetyEnvelope{o}, std::invalid_argument);
}
