#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "arm/ArmGeometry.h"
#include "arm/JacoKinematics.h"
#include "common/ObjectKind.h"
#include "grasp/GraspOutcome.h"
#include "grasp/MeshProximity.h"
#include "params/ParameterTable.h"
#include "sim/ProceduralMeshes.h"

using namespace lasergrasp::core;

namespace {

// The arm stands on the table top (z = 0) half a metre behind the objects, which sit at the
// world origin: a place the Jaco reaches top-down.
const Eigen::Isometry3d kWorldFromArmBase(Eigen::Translation3d(0.0, 0.5, 0.0));
constexpr double kTableTopZ = 0.0;
// The palm face is 3.9 cm behind the end effector along the approach (the hand link's mesh ends
// at z = -0.121 m, the end effector is at -0.160 m).
constexpr double kPalmBehindEndEffectorM = 0.039;

/// A top-down end effector at `position`: approach straight down, the thumb toward +y, so the
/// fingers close along y.
Eigen::Isometry3d topDown(const Eigen::Vector3d& position) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = Eigen::Vector3d::UnitY();
    pose.linear().col(1) = Eigen::Vector3d::UnitX();
    pose.linear().col(2) = -Eigen::Vector3d::UnitZ();
    pose.translation() = position;
    return pose;
}

/// The arm state (IK, fingers open) that puts the end effector at worldFromEndEffector.
ArmState armAt(const Eigen::Isometry3d& worldFromEndEffector) {
    static const JacoKinematics kinematics;
    const IkResult ik = kinematics.inverseKinematics(
        kWorldFromArmBase.inverse() * worldFromEndEffector, homePose());
    EXPECT_TRUE(ik.ok) << ik.status;
    ArmState state;
    state.joints = ik.joints;
    return state;
}

struct Object {
    std::shared_ptr<const Mesh> mesh;
    std::shared_ptr<const MeshProximity> proximity;
};

Object objectOf(ObjectKind kind) {
    auto mesh = std::make_shared<const Mesh>(makeObjectMesh(kind));
    return {mesh, std::make_shared<const MeshProximity>(mesh)};
}

GraspJudgement judgeAt(const Object& object, const Eigen::Isometry3d& worldFromEndEffector,
                       const Eigen::Isometry3d& worldFromObject = Eigen::Isometry3d::Identity()) {
    return judgeGrasp(armAt(worldFromEndEffector), kWorldFromArmBase, *object.proximity,
                      worldFromObject, kTableTopZ, graspSuccessParamsFrom(ParameterSet()));
}

/// The end effector height that puts the palm `clearance` above an object's top.
double palmAbove(const Object& object, double clearance) {
    return object.proximity->bounds().max().z() + clearance - kPalmBehindEndEffectorM;
}

TEST(GraspOutcome, TopDownGraspOfACupSucceedsAndTheCupFollowsTheHand) {
    const Object cup = objectOf(ObjectKind::Cup);
    // The cup turned and moved a little on the table: the judgement works in its frame.
    const Eigen::Isometry3d worldFromCup =
        Eigen::Translation3d(0.01, -0.02, 0.0) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
    const Eigen::Isometry3d hand = topDown({0.01, -0.02, palmAbove(cup, 0.03)});
    const GraspJudgement j = judgeAt(cup, hand, worldFromCup);
    EXPECT_TRUE(j.success) << j.reason << ": " << j.detail;
    EXPECT_EQ(j.reason, "grasped");
    EXPECT_EQ(j.opposingFingers, 2);
    EXPECT_GT(j.opposingAngleRad, 2.0);
    for (const FingerContact& c : j.closed.fingers) {
        EXPECT_TRUE(c.inContact);
        EXPECT_LT(c.closure, 1.0);
        EXPECT_LE(c.gapM, 0.002);
        // The contact is on the cup's wall: 4 cm from its axis.
        const Eigen::Vector3d local = worldFromCup.inverse() * c.pointWorld;
        EXPECT_NEAR(local.head<2>().norm(), 0.04, 0.006) << local.transpose();
    }
    EXPECT_EQ(j.closedState.fingers.value[0], j.closed.fingers[0].closure);
    // Composed with the requested hand pose, which IK reaches to its 0.1 mm tolerance.
    EXPECT_LT(((hand * j.handFromObject).matrix() - worldFromCup.matrix()).cwiseAbs().maxCoeff(),
              1e-4);
}

TEST(GraspOutcome, HandBesideTheObjectClosesOnNothing) {
    const Object cup = objectOf(ObjectKind::Cup);
    const double beside = -cup.proximity->bounds().min().x() + 0.05;
    const GraspJudgement j = judgeAt(cup, topDown({-beside, 0.0, palmAbove(cup, 0.03)}));
    EXPECT_FALSE(j.success);
    EXPECT_EQ(j.reason, "fingers closed on nothing") << j.detail;
    for (const FingerContact& c : j.closed.fingers) EXPECT_EQ(c.closure, 1.0);
}

TEST(GraspOutcome, HandPushedIntoTheObjectCollides) {
    const Object cup = objectOf(ObjectKind::Cup);
    const GraspJudgement j = judgeAt(cup, topDown({0.0, 0.0, palmAbove(cup, -0.015)}));
    EXPECT_FALSE(j.success);
    EXPECT_EQ(j.reason, "palm collides with object") << j.detail;
    EXPECT_GT(j.palmPenetrationM, 0.01);
}

TEST(GraspOutcome, HandBelowTheTableCollides) {
    const Object cup = objectOf(ObjectKind::Cup);
    const GraspJudgement j = judgeAt(cup, topDown({-0.2, 0.0, -0.03}));
    EXPECT_FALSE(j.success);
    EXPECT_EQ(j.reason, "arm collides with table") << j.detail;
    EXPECT_LT(j.lowestLinkZ, kTableTopZ);
}

TEST(GraspOutcome, BallHeldAboveItsEquatorIsNotOpposed) {
    // Fingers that meet the upper half of a ball press it down, not from opposite sides.
    const Object ball = objectOf(ObjectKind::Ball);
    const GraspJudgement j = judgeAt(ball, topDown({0.0, 0.0, 0.095}));
    EXPECT_FALSE(j.success);
    EXPECT_EQ(j.reason, "contacts not opposing") << j.detail;
}

TEST(GraspOutcome, BananaHeldNearItsEndHasItsCentreOutsideThePads) {
    const Object banana = objectOf(ObjectKind::Banana);
    const GraspJudgement j = judgeAt(banana, topDown({-0.08, 0.01, 0.05}));
    EXPECT_FALSE(j.success);
    EXPECT_EQ(j.reason, "centre not between fingers") << j.detail;
    EXPECT_GT(j.opposingAngleRad, 2.0);  // the pads do oppose: only the centre is wrong
    EXPECT_GT(j.centreAlong, 1.0);
}

TEST(GraspOutcome, ForkAndSpoonAcrossTheirHandlesSucceed) {
    // The fingertips pinch the raised neck of the fork (8-11 mm up) and the spoon's rising
    // handle; the pinch works for end-effector heights of 42-48 mm (fork) and 44-50 mm (spoon).
    for (ObjectKind kind : {ObjectKind::Fork, ObjectKind::Spoon}) {
        const Object utensil = objectOf(kind);
        const Eigen::Vector3d centre = utensil.proximity->centroid();
        const GraspJudgement j = judgeAt(utensil, topDown({centre.x(), centre.y(), 0.046}));
        EXPECT_TRUE(j.success) << kindName(kind) << ": " << j.reason << ": " << j.detail;
        EXPECT_GE(j.lowestLinkZ, kTableTopZ);
    }
}

TEST(GraspOutcome, ReasonsAreStable) {
    const std::vector<std::string> expected = {
        "arm collides with table",   "palm collides with object", "fingers closed on nothing",
        "no thumb contact",          "no opposing contact",       "contacts not opposing",
        "centre not between fingers"};
    EXPECT_EQ(graspFailureReasons(), expected);
}

TEST(GraspOutcome, ParametersComeFromTheTable) {
    ParameterSet params;
    params.set(param::grasp_success_opposing_angle_deg, 90.0);
    params.set(param::grasp_success_table_margin_m, 0.01);
    const GraspSuccessParams p = graspSuccessParamsFrom(params);
    EXPECT_NEAR(p.minOpposingAngleRad, 3.14159265358979 / 2, 1e-12);
    EXPECT_DOUBLE_EQ(p.tableMarginM, 0.01);
    EXPECT_DOUBLE_EQ(p.contactToleranceM, 0.002);
    EXPECT_DOUBLE_EQ(p.maxCentreOffsetM, graspSuccessParamsFrom(ParameterSet()).maxCentreOffsetM);
}

TEST(MeshProximity, MatchesBruteForceAndTheSphere) {
    const auto ball = std::make_shared<const Mesh>(makeObjectMesh(ObjectKind::Ball));
    const MeshProximity proximity(ball);
    const Eigen::Vector3d centre(0.0, 0.0, 0.0325);
    EXPECT_LT((proximity.centroid() - centre).norm(), 1e-4);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.06, 0.06);
    for (int i = 0; i < 60; ++i) {
        const Eigen::Vector3d p = centre + Eigen::Vector3d(u(rng), u(rng), u(rng));
        const MeshProximity::Nearest n = proximity.nearest(p);
        // Against the sphere itself: the tessellation is within a millimetre of it.
        EXPECT_NEAR(n.signedDistance, (p - centre).norm() - 0.0325, 1e-3) << p.transpose();
        // Against every triangle: the tree finds the same distance.
        double brute = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3i& t : ball->triangles) {
            const Eigen::Vector3d a = ball->vertices[t[0]].cast<double>();
            const Eigen::Vector3d b = ball->vertices[t[1]].cast<double>();
            const Eigen::Vector3d c = ball->vertices[t[2]].cast<double>();
            // Dense barycentric sampling bounds the exact distance from above.
            for (int s = 0; s <= 10; ++s) {
                for (int r = 0; r + s <= 10; ++r) {
                    const Eigen::Vector3d q = a + (b - a) * s / 10.0 + (c - a) * r / 10.0;
                    brute = std::min(brute, (p - q).norm());
                }
            }
        }
        EXPECT_LE(std::abs(n.signedDistance), brute + 1e-12);
        EXPECT_GT(std::abs(n.signedDistance), brute - 0.001);
    }
    EXPECT_TRUE(
        std::isinf(MeshProximity(std::make_shared<const Mesh>()).nearest(centre).signedDistance));
}

}  // namespace
