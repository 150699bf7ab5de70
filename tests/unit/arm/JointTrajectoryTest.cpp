#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "arm/ArmPath.h"

using namespace lasergrasp::core;

namespace {

/// Home with joints 1 and 4 (0-based 0 and 3) turned by the angles.
JacoJoints turned(double joint1, double joint4) {
    JacoJoints q = homePose();
    q.q[0] += joint1;
    q.q[3] += joint4;
    return canonicalJoints(q);
}

/// The largest joint acceleration of the trajectory sampled every dt, rad/s^2.
double largestAcceleration(const JointTrajectory& trajectory, double dt) {
    double largest = 0.0;
    for (double t = 0.0; t < trajectory.durationS() + 2 * dt; t += dt) {
        const std::array<double, 6> first = jointDelta(trajectory.at(t - dt), trajectory.at(t));
        const std::array<double, 6> second = jointDelta(trajectory.at(t), trajectory.at(t + dt));
        for (int i = 0; i < 6; ++i) {
            largest = std::max(largest, std::abs(second[i] - first[i]) / (dt * dt));
        }
    }
    return largest;
}

}  // namespace

TEST(JointTrajectory, OneLegTakesOneRampLongerThanAtFullSpeedAllTheWay) {
    // 0.6 rad in 1 s, accelerating at 2 rad/s^2: 0.3 s to full speed and 0.3 s to brake.
    const JointTrajectory trajectory({homePose(), turned(0.6, 0.0)}, {1.0}, 2.0);
    EXPECT_DOUBLE_EQ(trajectory.speedScale(), 1.0);
    EXPECT_NEAR(trajectory.durationS(), 1.3, 1e-12);
    EXPECT_NEAR(jointDelta(homePose(), trajectory.at(0.15))[0], 0.5 * 2.0 * 0.15 * 0.15, 1e-12);
    EXPECT_NEAR(jointDelta(homePose(), trajectory.at(0.65))[0], 0.3, 1e-12);  // half way
    EXPECT_NEAR(jointDelta(homePose(), trajectory.at(1.3))[0], 0.6, 1e-12);
    EXPECT_NEAR(largestAcceleration(trajectory, 1e-3), 2.0, 1e-6);
}

TEST(JointTrajectory, ACornerIsBlendedWithinTheLimitAndCutByLittle) {
    // Joint 1, then joint 4, then both back: velocity changes of 0.5-0.8 rad/s at the corners.
    const std::vector<JacoJoints> via = {homePose(), turned(0.5, 0.0), turned(0.5, 0.4),
                                         turned(0.2, 0.1)};
    const JointTrajectory trajectory(via, {1.0, 1.0, 1.0}, 2.0);
    EXPECT_DOUBLE_EQ(trajectory.speedScale(), 1.0);
    EXPECT_LE(largestAcceleration(trajectory, 1e-3), 2.0 * (1 + 1e-6));
    EXPECT_NEAR(jointDelta(via.back(), trajectory.at(trajectory.durationS()))[0], 0.0, 1e-12);
    // The path passes the second via point within dv^2 / (8 a) = 0.5^2 / 16 rad per joint.
    double closest = 1.0;
    for (double t = 0.0; t < trajectory.durationS(); t += 1e-3) {
        const std::array<double, 6> off = jointDelta(via[1], trajectory.at(t));
        closest = std::min(closest, std::max(std::abs(off[0]), std::abs(off[3])));
    }
    EXPECT_LE(closest, 0.5 * 0.5 / 16 + 1e-3);
}

TEST(JointTrajectory, LegsTooShortForTheirBlendsSlowTheWholePath) {
    // 2 cm-like legs of 0.01 rad in 10 ms each, zig-zagging: no blend fits at full speed.
    std::vector<JacoJoints> via = {homePose()};
    for (int k = 1; k <= 10; ++k) via.push_back(turned(0.01 * k, k % 2 ? 0.01 : 0.0));
    const JointTrajectory trajectory(via, std::vector<double>(10, 0.01), 2.0);
    EXPECT_LT(trajectory.speedScale(), 1.0);
    EXPECT_LE(largestAcceleration(trajectory, 1e-3), 2.0 * (1 + 1e-6));
    EXPECT_NEAR(jointDelta(via.back(), trajectory.at(trajectory.durationS() + 1))[0], 0.0, 1e-12);
}

TEST(JointTrajectory, AShortMoveNeverReachesFullSpeedAndAStillOneTakesNoTime) {
    // 0.06 rad in 0.1 s at 0.6 rad/s: shorter than the 0.3 s ramp to that speed.
    const JointTrajectory trajectory({homePose(), turned(0.06, 0.0)}, {0.1}, 2.0);
    EXPECT_NEAR(trajectory.durationS(), 2.0 * std::sqrt(0.1 * 0.3), 1e-12);
    EXPECT_NEAR(jointDelta(homePose(), trajectory.at(trajectory.durationS() / 2))[0], 0.03, 1e-12);
    EXPECT_DOUBLE_EQ(JointTrajectory({homePose(), homePose()}, {0.0}, 2.0).durationS(), 0.0);
    EXPECT_DOUBLE_EQ(JointTrajectory({homePose()}, {}, 2.0).durationS(), 0.0);
}
