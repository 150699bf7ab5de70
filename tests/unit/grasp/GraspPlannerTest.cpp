#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "eval/ArmBenchmark.h"
#include "grasp/ArmMount.h"
#include "grasp/GraspPlanner.h"
#include "params/ParameterTable.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedArmSetup.h"

using namespace lasergrasp::core;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// The centre of the object's mesh box, in its own frame.
Eigen::Vector3d boxCentre(const SceneObject& object) {
    return (0.5 * (object.mesh->minCorner() + object.mesh->maxCorner())).cast<double>();
}

/// A hand pose in the object frame at the box centre whose approach axis (+z) is `approach`
/// (object frame) and whose x is `across` (perpendicular to it).
Eigen::Isometry3d graspAt(const Eigen::Vector3d& point, const Eigen::Vector3d& approach,
                          const Eigen::Vector3d& across) {
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
    grasp.linear().col(2) = approach.normalized();
    grasp.linear().col(0) = across.normalized();
    grasp.linear().col(1) = grasp.linear().col(2).cross(grasp.linear().col(0));
    grasp.translation() = point;
    return grasp;
}

/// Straight down onto the box centre: objects stand upright, so object -z is world -z.
Eigen::Isometry3d topDown(const SceneObject& object) {
    return graspAt(boxCentre(object), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
}

/// A request for the object of the demo scene with the taught grasp, from the home pose.
GraspRequest requestFor(const Scene& scene, const SceneObject& object,
                        const Eigen::Isometry3d& objectFromGrasp) {
    GraspRequest request;
    request.cameraFromObject = scene.worldFromCamera.inverse() * object.worldFromObject;
    request.objectFromGrasp = objectFromGrasp;
    request.cameraFromArmBase = cameraFromArmBase(scene);
    request.tableInCamera = tableTopInCamera(scene);
    request.current = ArmState{homePose(), {}};
    return request;
}

/// The end effector's pose in the world for a plan's base-frame pose.
Eigen::Isometry3d inWorld(const Scene& scene, const Eigen::Isometry3d& baseFromPose) {
    return scene.worldFromArmBase * baseFromPose;
}

double distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).norm();
}

class GraspPlannerTest : public ::testing::Test {
protected:
    const Scene scene_ = demoScene();
    const GraspPlanner planner_;
    const JacoKinematics kinematics_;

    const SceneObject& object(ObjectKind kind) const {
        for (const SceneObject& o : scene_.objects) {
            if (o.kind == kind) return o;
        }
        throw std::logic_error("no such object in the demo scene");
    }
};

}  // namespace

TEST(JacoEndEffector, ItsZAxisIsTheApproachAxisOutOfThePalm) {
    // The planner backs off along -z for the pre-grasp: z must point from the wrist to the tool
    // point, which is where the fingers close.
    const JacoKinematics kinematics;
    for (int i = 0; i < 50; ++i) {
        const JacoJoints joints = randomJointsWithinLimits(7, i);
        const std::array<Eigen::Isometry3d, 7> frames = kinematics.jointFrames(joints);
        const Eigen::Isometry3d tool = kinematics.forwardKinematics(joints);
        EXPECT_TRUE(frames[6].isApprox(tool, 1e-12));
        const Eigen::Vector3d wristToTool = tool.translation() - frames[5].translation();
        EXPECT_GT(wristToTool.norm(), 0.16);
        EXPECT_GT(wristToTool.normalized().dot(tool.linear().col(2)), 0.999);
        EXPECT_TRUE(frames[0].isApprox(Eigen::Isometry3d::Identity()));
        EXPECT_NEAR(frames[1].translation().z(), JacoKinematics::shoulder().z(), 1e-12);
    }
}

TEST_F(GraspPlannerTest, ATopDownGraspIsFeasibleWithThePregraspTenCentimetresAbove) {
    const SceneObject& banana = object(ObjectKind::Banana);
    const GraspPlan plan = planner_.plan(requestFor(scene_, banana, topDown(banana)));
    ASSERT_TRUE(plan.feasible) << plan.reason << ": " << plan.detail;
    EXPECT_TRUE(plan.reason.empty());
    const Eigen::Isometry3d grasp = inWorld(scene_, plan.grasp);
    EXPECT_LT((grasp.translation() - banana.worldFromObject * boxCentre(banana)).norm(), 1e-9);
    EXPECT_TRUE((inWorld(scene_, plan.pregrasp).translation() - grasp.translation())
                    .isApprox(Eigen::Vector3d(0, 0, 0.10), 1e-9));
    EXPECT_TRUE((inWorld(scene_, plan.lift).translation() - grasp.translation())
                    .isApprox(Eigen::Vector3d(0, 0, 0.10), 1e-9));
    EXPECT_LT(distance(kinematics_.forwardKinematics(plan.pregraspJoints), plan.pregrasp), 1e-4);
    EXPECT_LT(distance(kinematics_.forwardKinematics(plan.graspJoints), plan.grasp), 1e-4);
    EXPECT_LT(distance(kinematics_.forwardKinematics(plan.liftJoints), plan.lift), 1e-4);
    EXPECT_EQ(plan.approach.joints.size(), 21u);  // 10 cm in 5 mm steps
    EXPECT_GT(plan.tableClearanceM, 0.0);
    EXPECT_GE(plan.checks.size(), 5u);
}

TEST_F(GraspPlannerTest, TheDemoMountReachesEveryObjectTopDownAndFromTheSide) {
    for (const SceneObject& o : scene_.objects) {
        const GraspPlan top = planner_.plan(requestFor(scene_, o, topDown(o)));
        EXPECT_TRUE(top.feasible) << o.name << " top-down: " << top.detail;
        // From the side: the hand horizontal at the box centre, fingers closing horizontally,
        // from one of 8 directions (a caregiver teaches whichever suits the object).
        const Eigen::Isometry3d worldFromObject = o.worldFromObject;
        bool reached = false;
        for (int a = 0; a < 8 && !reached; ++a) {
            const Eigen::Vector3d approach(std::cos(a * kPi / 4), std::sin(a * kPi / 4), 0.0);
            const Eigen::Isometry3d side =
                graspAt(boxCentre(o), approach, Eigen::Vector3d::UnitZ());
            const Eigen::Isometry3d baseFromGrasp =
                scene_.worldFromArmBase.inverse() * worldFromObject * side;
            const Eigen::Isometry3d baseFromPregrasp =
                baseFromGrasp * Eigen::Translation3d(0, 0, -0.10);
            const IkResult ik = kinematics_.inverseKinematics(baseFromGrasp, homePose());
            reached = ik.ok && kinematics_.inverseKinematics(baseFromPregrasp, ik.joints).ok;
        }
        EXPECT_TRUE(reached) << o.name << " from the side";
    }
}

TEST_F(GraspPlannerTest, AGraspOneAndAHalfMetresAwayIsOutOfReach) {
    const SceneObject& ball = object(ObjectKind::Ball);
    GraspRequest request = requestFor(scene_, ball, topDown(ball));
    const Eigen::Vector3d away = scene_.worldFromArmBase.translation() + Eigen::Vector3d(0, 1.5, 0);
    Eigen::Isometry3d worldFromObject = ball.worldFromObject;
    worldFromObject.translation() = Eigen::Vector3d(away.x(), away.y(), 0.0);
    request.cameraFromObject = scene_.worldFromCamera.inverse() * worldFromObject;
    const GraspPlan plan = planner_.plan(request);
    EXPECT_FALSE(plan.feasible);
    EXPECT_EQ(plan.reason, "out of reach");
    EXPECT_EQ(plan.detail.rfind("grasp: unreachable: the target is", 0), 0) << plan.detail;
}

TEST_F(GraspPlannerTest, AGraspUnderTheTableCollidesWithTheTable) {
    const SceneObject& mouse = object(ObjectKind::Mouse);
    const Eigen::Isometry3d underneath =
        Eigen::Translation3d(0, 0, -0.06) * topDown(mouse);  // the tool point 4 cm under the top
    const GraspPlan plan = planner_.plan(requestFor(scene_, mouse, underneath));
    EXPECT_FALSE(plan.feasible);
    EXPECT_EQ(plan.reason, "collides with the table");
    EXPECT_EQ(plan.detail.rfind("grasp: the arm is ", 0), 0) << plan.detail;
    EXPECT_LT(plan.tableClearanceM, -0.03);
}

TEST_F(GraspPlannerTest, ASideGraspOfAFlatObjectBringsTheWristTooCloseToTheTable) {
    const SceneObject& fork = object(ObjectKind::Fork);
    // Toward +x of the world, the direction the arm reaches from: wrist level with the fork.
    const Eigen::Isometry3d side =
        graspAt(boxCentre(fork), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
    const GraspPlan plan = planner_.plan(requestFor(scene_, fork, side));
    EXPECT_FALSE(plan.feasible);
    EXPECT_EQ(plan.reason, "collides with the table") << plan.detail;
}

TEST_F(GraspPlannerTest, MissingInputsAreNamed) {
    const SceneObject& cup = object(ObjectKind::Cup);
    GraspRequest request = requestFor(scene_, cup, topDown(cup));
    request.objectFromGrasp.reset();
    EXPECT_EQ(planner_.plan(request).reason, "no taught grasp");
    request.cameraFromObject.reset();
    EXPECT_EQ(planner_.plan(request).reason, "no pose estimate");
    request = requestFor(scene_, cup, topDown(cup));
    request.cameraFromObject->translation().x() = std::nan("");
    const GraspPlan plan = planner_.plan(request);
    EXPECT_EQ(plan.reason, "no pose estimate");
    EXPECT_EQ(plan.detail, "the pose estimate is not finite");
}

TEST_F(GraspPlannerTest, AnApproachWithAJointJumpIsNotFeasible) {
    GraspPlannerOptions options = graspPlannerOptionsFrom(ParameterSet());
    options.linear.maxJointStepRad = 0.01 * kDeg;  // every waypoint turns some joint more
    const SceneObject& orange = object(ObjectKind::Orange);
    const GraspPlan plan = GraspPlanner(options).plan(requestFor(scene_, orange, topDown(orange)));
    EXPECT_EQ(plan.reason, "approach path not feasible");
    EXPECT_EQ(plan.detail.rfind("approach: joint ", 0), 0) << plan.detail;
}

TEST_F(GraspPlannerTest, OptionsComeFromTheParameterTable) {
    ParameterSet params;
    params.set(param::grasp_plan_pregrasp_distance_m, 0.15);
    params.set(param::grasp_plan_lift_height_m, 0.05);
    // Wider than the 5 cm between the mount and the table's edge: the mount itself is not checked.
    params.set(param::grasp_plan_table_margin_m, 0.06);
    const SceneObject& toy = object(ObjectKind::Toy);
    const GraspPlan plan =
        GraspPlanner(graspPlannerOptionsFrom(params)).plan(requestFor(scene_, toy, topDown(toy)));
    ASSERT_TRUE(plan.feasible) << plan.detail;
    EXPECT_NEAR(distance(plan.pregrasp, plan.grasp), 0.15, 1e-9);
    EXPECT_NEAR(distance(plan.lift, plan.grasp), 0.05, 1e-9);
}

TEST(ArmMount, TheParameterDefaultsAreTheDemoMount) {
    const Eigen::Isometry3d fromParams = cameraFromArmBaseParams(ParameterSet());
    const Eigen::Isometry3d fromScene = cameraFromArmBase(demoScene());
    EXPECT_LT(distance(fromParams, fromScene), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(fromParams.linear().transpose() * fromScene.linear()).angle(),
              0.1 * kDeg);
    ParameterSet moved;
    moved.set(param::arm_camera_to_base_x, 0.5);
    EXPECT_NEAR(cameraFromArmBaseParams(moved).translation().x(), 0.5, 1e-12);
}

TEST(TableTop, FromAFittedPlaneItIsTheTableSeenFromTheCamera) {
    const Scene scene = demoScene();
    const TableTop known = tableTopInCamera(scene);
    const Eigen::Vector3d normal = known.frame.linear().col(2);
    const Eigen::Vector3d point = known.frame.translation();
    for (const double sign : {1.0, -1.0}) {  // either orientation of the coefficients
        const Eigen::Vector4d plane(sign * normal.x(), sign * normal.y(), sign * normal.z(),
                                    -sign * normal.dot(point));
        const TableTop fitted = TableTop::fromPlane(plane);
        EXPECT_NEAR(fitted.heightAbove(Eigen::Vector3d::Zero()), 0.50, 1e-9);  // the camera
        EXPECT_NEAR(fitted.heightAbove(point), 0.0, 1e-9);
        EXPECT_TRUE(fitted.isOverFootprint(Eigen::Vector3d(30, 0, 0), 0.0)) << "unbounded";
    }
    EXPECT_TRUE(known.isOverFootprint(point, 0.0));
    const Eigen::Vector3d beyondTheEdge =
        scene.worldFromCamera.inverse() * Eigen::Vector3d(0.65, 0, 0);
    EXPECT_FALSE(known.isOverFootprint(beyondTheEdge, 0.04));
    EXPECT_TRUE(known.isOverFootprint(beyondTheEdge, 0.06));
    EXPECT_FALSE(TableTop::fromPlane(Eigen::Vector4d::Zero()).frame.matrix().allFinite());
}

TEST_F(GraspPlannerTest, AnObjectOnTheApproachIsAnObservedCollisionAndOneAsideIsNot) {
    const SceneObject& banana = object(ObjectKind::Banana);
    GraspRequest request = requestFor(scene_, banana, topDown(banana));
    const GraspPlan clear = planner_.plan(request);
    ASSERT_TRUE(clear.feasible) << clear.reason << ": " << clear.detail;
    // A 4 cm block halfway down the approach (base frame; the table is level in the demo), and
    // the same block 35 cm to the side of the grasp, on the table.
    const Eigen::Vector3d onTheWay =
        0.5 * (clear.grasp.translation() + clear.pregrasp.translation());
    const auto blockAt = [](const Eigen::Vector3d& centre) {
        std::vector<Eigen::Vector3d> points;
        for (int i = -4; i <= 4; ++i) {
            for (int j = -4; j <= 4; ++j) {
                for (int k = -4; k <= 4; ++k)
                    points.push_back(centre + 0.005 * Eigen::Vector3d(i, j, k));
            }
        }
        return std::make_shared<const ObstacleMap>(points, obstacleMapOptionsFrom(ParameterSet()),
                                                   std::nullopt, std::nullopt);
    };
    request.obstacles = blockAt(onTheWay);
    const GraspPlan blocked = planner_.plan(request);
    EXPECT_FALSE(blocked.feasible);
    EXPECT_EQ(blocked.reason, "collides with an observed object");
    EXPECT_NE(blocked.detail.find(" would touch an observed object at ("), std::string::npos)
        << blocked.detail;
    request.obstacles = blockAt(clear.grasp.translation() + Eigen::Vector3d(0.0, 0.35, 0.0));
    const GraspPlan aside = planner_.plan(request);
    EXPECT_TRUE(aside.feasible) << aside.reason << ": " << aside.detail;
}
