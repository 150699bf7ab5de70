#include <algorithm>

#include <gtest/gtest.h>

#include "arm/ArmGeometry.h"
#include "arm/ObstacleMap.h"
#include "arm/SafetyEnvelope.h"
#include "params/ParameterTable.h"

using namespace lasergrasp::core;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const ArmState kHome{homePose(), {}};

/// Where the hand's tool point is at Kinova's home pose (about (0.15, -0.22, 0.51)).
Eigen::Vector3d homeHand() {
    return armLinkPoses(kHome).baseFromEndEffector.translation();
}

/// A solid cube of points 5 mm apart, of the half size around the centre: an observed object.
std::vector<Eigen::Vector3d> cubeOfPoints(const Eigen::Vector3d& centre, double halfSize) {
    std::vector<Eigen::Vector3d> points;
    const int n = int(halfSize / 0.005);
    for (int i = -n; i <= n; ++i) {
        for (int j = -n; j <= n; ++j) {
            for (int k = -n; k <= n; ++k)
                points.push_back(centre + 0.005 * Eigen::Vector3d(i, j, k));
        }
    }
    return points;
}

ObstacleMapOptions defaults() {
    return obstacleMapOptionsFrom(ParameterSet());
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST(ObstacleMap, AnObjectAtTheHandIsHitAndNamedWithWhereItIs) {
    const ObstacleMap map(cubeOfPoints(homeHand(), 0.04), defaults(), std::nullopt, std::nullopt);
    EXPECT_GT(map.occupiedVoxels(), 100u);
    const std::string hit = map.problem(kHome);
    EXPECT_TRUE(contains(hit, " would touch an observed object at (")) << hit;
}

TEST(ObstacleMap, AnObjectAwayFromEveryLinkIsClear) {
    // 40 cm in front of the hand and below it: where the table's objects stand.
    const Eigen::Vector3d away = homeHand() + Eigen::Vector3d(0.40, 0.0, -0.40);
    const ObstacleMap map(cubeOfPoints(away, 0.04), defaults(), std::nullopt, std::nullopt);
    EXPECT_GT(map.occupiedVoxels(), 100u);
    EXPECT_EQ(map.problem(kHome), "");
}

TEST(ObstacleMap, TheMarginGrowsTheLinksTowardANearObject) {
    // One observed point 6 cm out along the approach axis, beyond the open fingers: its voxel
    // (1 cm) lies between d - 1.8 cm and d of the nearest link's surface.
    const ArmLinkPoses poses = armLinkPoses(kHome);
    const Eigen::Vector3d ahead = poses.baseFromEndEffector * Eigen::Vector3d(0.0, 0.0, 0.06);
    double d = 1.0;
    for (ArmLink link : allArmLinks()) {
        for (const Capsule& c : linkProxies(link)) {
            const Eigen::Vector3d a = poses[link] * c.a, ab = poses[link] * c.b - a;
            const double t = std::clamp((ahead - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
            d = std::min(d, (a + t * ab - ahead).norm() - c.radius);
        }
    }
    ASSERT_GT(d, 0.02);
    ObstacleMapOptions o = defaults();
    o.marginM = d - 0.02;
    EXPECT_EQ(ObstacleMap({ahead}, o, std::nullopt, std::nullopt).problem(kHome), "");
    o.marginM = d + 0.002;
    EXPECT_NE(ObstacleMap({ahead}, o, std::nullopt, std::nullopt).problem(kHome), "");
}

TEST(ObstacleMap, TheArmsOwnPointsAndTheTablesAreLeftOut) {
    // The camera sees the hand itself: points on its body capsule.
    const ArmLinkPoses poses = armLinkPoses(kHome);
    std::vector<Eigen::Vector3d> onTheHand;
    for (const Capsule& c : linkProxies(ArmLink::Hand)) {
        onTheHand.push_back(poses[ArmLink::Hand] * c.a);
        onTheHand.push_back(poses[ArmLink::Hand] * c.b);
    }
    const ObstacleMap seenBlind(onTheHand, defaults(), std::nullopt, std::nullopt);
    EXPECT_NE(seenBlind.problem(kHome), "") << "without the arm's state they are obstacles";
    const ObstacleMap self(onTheHand, defaults(), kHome, std::nullopt);
    EXPECT_EQ(self.occupiedVoxels(), 0u);
    EXPECT_EQ(self.pointsLeftOut(), onTheHand.size());
    EXPECT_EQ(self.problem(kHome), "");

    // A table top at z = 0.10 m: points 5 mm above it are the table, 3 cm above it are not.
    const Eigen::Vector4d table(0, 0, 1, -0.10);
    const ObstacleMap low({{0.5, 0.0, 0.105}, {0.5, 0.0, 0.13}}, defaults(), std::nullopt, table);
    EXPECT_EQ(low.pointsLeftOut(), 1u);
    EXPECT_EQ(low.occupiedVoxels(), 1u);
}

TEST(ObstacleMap, NonFinitePointsAreSkipped) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const ObstacleMap map({{nan, 0, 0}, {0, std::numeric_limits<double>::infinity(), 0}},
                          defaults(), std::nullopt, std::nullopt);
    EXPECT_EQ(map.occupiedVoxels(), 0u);
    EXPECT_EQ(map.problem(kHome), "");
}

TEST(ObstacleMap, TheEnvelopeRefusesAPathThatSweepsThroughAnObject) {
    SafetyEnvelope envelope(safetyEnvelopeOptionsFrom(ParameterSet()));
    envelope.setObstacles(std::make_shared<const ObstacleMap>(
        cubeOfPoints(homeHand(), 0.04), defaults(), std::nullopt, std::nullopt));
    // Joint 1 from -40 to +40 deg about home sweeps the hand through the object at home, while
    // both ends are clear of it.
    JacoJoints left = homePose(), right = homePose();
    left.q[0] -= 40 * kDeg;
    right.q[0] += 40 * kDeg;
    EXPECT_EQ(envelope.problem(ArmState{left, {}}), "");
    EXPECT_EQ(envelope.problem(ArmState{right, {}}), "");
    const EnvelopeCheck check = envelope.checkPath({left, right}, {});
    EXPECT_FALSE(check.ok);
    EXPECT_TRUE(contains(check.reason, "on the way to the target: the ") &&
                contains(check.reason, " would touch an observed object at ("))
        << check.reason;
    envelope.setObstacles(nullptr);
    EXPECT_TRUE(envelope.checkPath({left, right}, {}).ok);
}

TEST(ObstacleMap, OptionsComeFromTheParameterTable) {
    ParameterSet params;
    params.set(param::arm_collision_margin_m, 0.02);
    params.set(param::arm_collision_enabled, false);
    const ObstacleMapOptions o = obstacleMapOptionsFrom(params);
    EXPECT_DOUBLE_EQ(o.marginM, 0.02);
    EXPECT_FALSE(o.enabled);
    EXPECT_DOUBLE_EQ(o.voxelM, 0.01);
}
