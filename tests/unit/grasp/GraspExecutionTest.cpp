#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "eval/GraspTrials.h"
#include "grasp/ArmMount.h"
#include "grasp/GraspExecution.h"
#include "grasp/GraspPlanner.h"
#include "grasp/MeshProximity.h"
#include "params/ParameterTable.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedArm.h"
#include "sim/SimulatedArmSetup.h"
#include "sim/SimulatedGraspWorld.h"
#include "sim/SimulatedSource.h"

using namespace lasergrasp::core;

namespace {

/// A top-down end effector at `position` (world), the thumb's side toward +y.
Eigen::Isometry3d topDown(const Eigen::Vector3d& position) {
    return topDownHand(position, 0.5 * 3.14159265358979323846);
}

/// The demo scene with only the object of `kind` on the table.
Scene sceneWithOnly(ObjectKind kind) {
    Scene scene = demoScene();
    std::vector<SceneObject> kept;
    for (const SceneObject& o : scene.objects) {
        if (o.kind == kind) kept.push_back(o);
    }
    scene.objects = kept;
    return scene;
}

/// The plan, from the home pose, for a top-down grasp of the scene's first object with the
/// end effector at `height` above the table over the object's centroid.
GraspPlan topDownPlan(const Scene& scene, double height) {
    const SceneObject& object = scene.objects.front();
    const Eigen::Vector3d centre = object.worldFromObject * MeshProximity(object.mesh).centroid();
    GraspRequest request;
    request.cameraFromObject = scene.worldFromCamera.inverse() * object.worldFromObject;
    request.objectFromGrasp =
        object.worldFromObject.inverse() * topDown({centre.x(), centre.y(), height});
    request.cameraFromArmBase = cameraFromArmBase(scene);
    request.tableInCamera = tableTopInCamera(scene);
    request.current = ArmState{homePose(), {}};
    const GraspPlan plan = GraspPlanner().plan(request);
    EXPECT_TRUE(plan.feasible) << plan.reason << ": " << plan.detail;
    return plan;
}

GraspObservation seen(const Eigen::Vector3d& centroid = Eigen::Vector3d(0.0, 0.0, 0.6)) {
    return {true, centroid};
}

/// Advances in frames of 1/30 s until the execution ends (at most 60 s of arm time); returns
/// every phase it went through, in order, without repeats.
std::vector<GraspPhase> runToEnd(GraspExecution& execution,
                                 std::vector<double>* liftHeights = nullptr,
                                 const SimulatedSource* source = nullptr) {
    std::vector<GraspPhase> phases{execution.phase()};
    for (int frame = 0; frame < 1800 && execution.running(); ++frame) {
        execution.advance(1.0 / 30.0, seen());
        if (execution.phase() != phases.back()) phases.push_back(execution.phase());
        if (liftHeights && source && execution.phase() == GraspPhase::Lift) {
            liftHeights->push_back(
                source->placedObjects().front().worldFromObject.translation().z());
        }
    }
    return phases;
}

const std::vector<GraspPhase> kAllPhases = {GraspPhase::ToPregrasp, GraspPhase::Approach,
                                            GraspPhase::Close, GraspPhase::Lift, GraspPhase::Done};

}  // namespace

TEST(GraspExecution, GoesThroughEveryPhaseInOrderAndEndsAtTheLift) {
    const Scene scene = sceneWithOnly(ObjectKind::Banana);
    const GraspPlan plan = topDownPlan(scene, 0.03);
    SimulatedArm arm;
    GraspExecution execution(arm, nullptr, graspExecutionOptionsFrom(ParameterSet()));
    ASSERT_TRUE(execution.start(plan, seen())) << execution.status();
    EXPECT_EQ(execution.phase(), GraspPhase::ToPregrasp);
    execution.advance(0.5, seen());
    EXPECT_EQ(execution.status().rfind("to pre-grasp: ", 0), 0) << execution.status();
    EXPECT_NE(execution.status().find(" m to go"), std::string::npos);
    EXPECT_EQ(runToEnd(execution), kAllPhases);
    const Eigen::Isometry3d hand = arm.kinematics().forwardKinematics(arm.state().joints);
    EXPECT_LT((hand.translation() - plan.lift.translation()).norm(), 1e-3);
    // No world to close in: the fingers close fully and nothing is judged.
    for (double c : arm.state().fingers.value) EXPECT_DOUBLE_EQ(c, 1.0);
    EXPECT_FALSE(execution.succeeded().has_value());
    EXPECT_EQ(execution.status(), "lifted (the grasp is not judged on a real arm)");
    EXPECT_FALSE(arm.isMoving());
}

/// A top-down grasp of the mouse, 0.4 s into its move to the pre-grasp.
class MovingGrasp : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_TRUE(execution.start(topDownPlan(sceneWithOnly(ObjectKind::Mouse), 0.03), seen()));
        execution.advance(0.4, seen());
        ASSERT_TRUE(arm.isMoving());
        before = arm.state().joints;
    }
    SimulatedArm arm;
    GraspExecution execution{arm, nullptr, graspExecutionOptionsFrom(ParameterSet())};
    JacoJoints before;
};

TEST_F(MovingGrasp, StopHaltsWithinOneControlStep) {
    execution.stop();
    EXPECT_EQ(execution.phase(), GraspPhase::Stopped);
    EXPECT_EQ(execution.status(), "stopped by the user");
    EXPECT_FALSE(arm.isMoving());
    // The next control step, and every one after, moves nothing.
    execution.advance(arm.controlStepS(), seen());
    const JacoJoints halted = arm.state().joints;
    execution.advance(2.0, seen());
    EXPECT_EQ(arm.state().joints.q, halted.q);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(halted.q[j], before.q[j], 1e-12) << "joint " << j;
    EXPECT_EQ(arm.fault().message, "stopped by the user");
    EXPECT_TRUE(arm.fault().latched);
}

TEST_F(MovingGrasp, TheEStopFromAnotherThreadHaltsAtOnceAndEndsStopped) {
    std::thread([this] { execution.requestStop(); }).join();
    // Halted before the owner runs again: the driver took the stop at once.
    EXPECT_FALSE(arm.isMoving());
    EXPECT_TRUE(arm.fault().latched);
    execution.advance(1.0, seen());
    EXPECT_EQ(execution.phase(), GraspPhase::Stopped);
    EXPECT_EQ(execution.status(), "stopped by the user");
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(arm.state().joints.q[j], before.q[j], 1e-12);
    // Taken once: a later execution is not stopped by it.
    arm.clearFault();
    const GraspPlan again = topDownPlan(sceneWithOnly(ObjectKind::Mouse), 0.03);
    ASSERT_TRUE(execution.start(again, seen())) << execution.status();
    execution.advance(0.1, seen());
    EXPECT_EQ(execution.phase(), GraspPhase::ToPregrasp);
}

TEST(GraspExecution, AbortsWhenTheLockIsLostDuringTheApproach) {
    const GraspPlan plan = topDownPlan(sceneWithOnly(ObjectKind::Toy), 0.03);
    SimulatedArm arm;
    GraspExecution execution(arm, nullptr, graspExecutionOptionsFrom(ParameterSet()));
    ASSERT_TRUE(execution.start(plan, seen()));
    for (int f = 0; f < 900 && execution.phase() != GraspPhase::Approach; ++f) {
        execution.advance(1.0 / 30.0, seen());
    }
    ASSERT_EQ(execution.phase(), GraspPhase::Approach);
    execution.advance(0.2, seen());
    const JacoJoints at = arm.state().joints;
    execution.advance(1.0 / 30.0, GraspObservation{false, std::nullopt});
    EXPECT_EQ(execution.phase(), GraspPhase::Aborted);
    EXPECT_EQ(execution.status(), "aborted: the lock was lost");
    execution.advance(1.0, seen());
    EXPECT_EQ(arm.state().joints.q, at.q);
    // The execution's own abort leaves no fault to clear.
    EXPECT_FALSE(arm.fault().active()) << arm.fault().message;
}

TEST(GraspExecution, AbortsWhenTheObjectMovesTooFarButNotForASmallShift) {
    const GraspPlan plan = topDownPlan(sceneWithOnly(ObjectKind::Orange), 0.03);
    SimulatedArm arm;
    GraspExecutionOptions options = graspExecutionOptionsFrom(ParameterSet());
    options.maxObjectMotionM = 0.02;
    GraspExecution execution(arm, nullptr, options);
    const Eigen::Vector3d start(0.05, 0.02, 0.6);
    ASSERT_TRUE(execution.start(plan, seen(start)));
    execution.advance(0.3, seen(start + Eigen::Vector3d(0.015, 0.0, 0.0)));  // within 2 cm
    EXPECT_EQ(execution.phase(), GraspPhase::ToPregrasp);
    execution.advance(0.3, seen(start + Eigen::Vector3d(0.0, 0.023, 0.0)));
    EXPECT_EQ(execution.phase(), GraspPhase::Aborted);
    EXPECT_EQ(execution.status(), "aborted: the object moved 2.3 cm");
    EXPECT_FALSE(arm.isMoving());
}

TEST(GraspExecution, RefusesAPlanThatIsNotFeasibleOrADriverThatRefuses) {
    SimulatedArm arm;
    GraspExecution execution(arm, nullptr, graspExecutionOptionsFrom(ParameterSet()));
    GraspPlan infeasible;
    infeasible.reason = "out of reach";
    EXPECT_FALSE(execution.start(infeasible, seen()));
    EXPECT_EQ(execution.status(), "not feasible: out of reach");
    EXPECT_EQ(execution.phase(), GraspPhase::Idle);
    GraspPlan outOfLimits = topDownPlan(sceneWithOnly(ObjectKind::Ball), 0.03);
    outOfLimits.pregraspJoints.q[1] = 0.1;  // joint 2's limits are 47-313 deg
    EXPECT_FALSE(execution.start(outOfLimits, seen()));
    EXPECT_EQ(execution.phase(), GraspPhase::Failed);
    EXPECT_EQ(execution.status().rfind(
                  "failed: to pre-grasp refused: outside the safety envelope: the target: "
                  "out of joint limits: joint 2",
                  0),
              0)
        << execution.status();
}

TEST(SimulatedGraspWorld, AGraspedCupRisesWithTheHandAndTheCameraSeesIt) {
    const Scene scene = sceneWithOnly(ObjectKind::Cup);
    const SceneObject& cup = scene.objects.front();
    // The palm 3 cm above the rim (the end effector is 3.9 cm in front of the palm).
    const double top = (cup.worldFromObject * MeshProximity(cup.mesh).bounds().max()).z();
    const GraspPlan plan = topDownPlan(scene, top + 0.03 - 0.039);
    SimulatedSource source(scene, ParameterSet(), false);
    SimulatedGraspWorld world(source, graspSuccessParamsFrom(ParameterSet()));
    SimulatedArm arm;
    GraspExecution execution(arm, &world, graspExecutionOptionsFrom(ParameterSet()));
    ASSERT_TRUE(execution.start(plan, seen()));
    std::vector<double> heights;
    const std::vector<GraspPhase> phases = runToEnd(execution, &heights, &source);
    EXPECT_EQ(phases, kAllPhases);
    ASSERT_TRUE(execution.succeeded().has_value());
    EXPECT_TRUE(*execution.succeeded())
        << execution.outcomeReason() << ": " << execution.outcomeDetail();
    EXPECT_EQ(execution.status(), "lifted: grasped");
    ASSERT_TRUE(world.heldObject().has_value());
    EXPECT_EQ(*world.heldObject(), cup.id);
    // The fingers stopped on the cup, not fully closed.
    for (double c : arm.state().fingers.value) EXPECT_LT(c, 0.95);
    // The cup rose steadily by the lift height, moving with the hand.
    ASSERT_GT(heights.size(), 10u);
    for (std::size_t i = 1; i < heights.size(); ++i) EXPECT_GE(heights[i], heights[i - 1] - 1e-9);
    const Eigen::Isometry3d worldFromCup = source.placedObjects().front().worldFromObject;
    EXPECT_NEAR(worldFromCup.translation().z() - cup.worldFromObject.translation().z(), 0.10,
                0.002);
    const Eigen::Isometry3d hand =
        scene.worldFromArmBase * arm.kinematics().forwardKinematics(arm.state().joints);
    EXPECT_LT(((hand * world.lastJudgement()->handFromObject).matrix() - worldFromCup.matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
    // The next frame renders the cup where the hand holds it.
    const std::optional<SimulatedFrame> frame = source.grabWithTruth();
    ASSERT_TRUE(frame);
    const Eigen::Isometry3d seenCup =
        scene.worldFromCamera * frame->truth.objects.front().cameraFromObject;
    EXPECT_LT((seenCup.translation() - worldFromCup.translation()).norm(), 1e-9);
}

TEST(SimulatedGraspWorld, AHandBesideTheObjectHoldsNothing) {
    const Scene scene = sceneWithOnly(ObjectKind::Ball);
    SimulatedSource source(scene, ParameterSet(), false);
    SimulatedGraspWorld world(source, graspSuccessParamsFrom(ParameterSet()));
    const SceneObject& ball = scene.objects.front();
    const Eigen::Vector3d beside = ball.worldFromObject.translation() + Eigen::Vector3d(0.12, 0, 0);
    const JacoKinematics kinematics;
    const IkResult ik = kinematics.inverseKinematics(
        scene.worldFromArmBase.inverse() * topDown({beside.x(), beside.y(), 0.04}), homePose());
    ASSERT_TRUE(ik.ok) << ik.status;
    const GraspClosure closure = world.close(ArmState{ik.joints, {}});
    ASSERT_TRUE(closure.succeeded.has_value());
    EXPECT_FALSE(*closure.succeeded);
    EXPECT_EQ(closure.reason, "fingers closed on nothing");
    EXPECT_FALSE(world.heldObject().has_value());
    world.follow(ArmState{ik.joints, {}});
    EXPECT_TRUE(source.placedObjects().front().worldFromObject.isApprox(ball.worldFromObject));
}

TEST(SimulatedSource, SetObjectPoseRefusesUnknownIdsAndNonFinitePoses) {
    const Scene scene = sceneWithOnly(ObjectKind::Ball);
    SimulatedSource source(scene, ParameterSet(), false);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    EXPECT_FALSE(source.setObjectPose(9999, pose));
    pose.translation().x() = std::nan("");
    EXPECT_FALSE(source.setObjectPose(scene.objects.front().id, pose));
    pose.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
    EXPECT_TRUE(source.setObjectPose(scene.objects.front().id, pose));
    EXPECT_TRUE(source.placedObjects().front().worldFromObject.isApprox(pose));
}
