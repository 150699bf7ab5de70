#include <algorithm>

#include <gtest/gtest.h>

#include "eval/GraspTrials.h"
#include "sim/SceneLoader.h"

using namespace lasergrasp::core;

namespace {

const SceneObject& demoObject(const Scene& scene, ObjectKind kind) {
    return *std::find_if(scene.objects.begin(), scene.objects.end(),
                         [&](const SceneObject& o) { return o.kind == kind; });
}

}  // namespace

// The cup's turn is often unobservable (its handle hidden), so its pose estimate may be turned
// by any angle: the caregiver grasps it across the body, where no turn brings the handle
// between the fingers.
TEST(GraspTrials, TaughtCupGraspHoldsForMostTurnsOfTheCup) {
    const Scene scene = demoScene();
    const ParameterSet params;
    const SceneObject& cup = demoObject(scene, ObjectKind::Cup);
    const Eigen::Isometry3d objectFromGrasp = teachTopDownGrasp(scene, cup, params);
    const int held = graspTurnsHeld(scene, cup, objectFromGrasp, params);
    EXPECT_GE(held, 11);
}

// A grasp far above the object closes on nothing for every turn.
TEST(GraspTrials, GraspAboveTheObjectHoldsForNoTurn) {
    const Scene scene = demoScene();
    const ParameterSet params;
    const SceneObject& cup = demoObject(scene, ObjectKind::Cup);
    const Eigen::Isometry3d above =
        cup.worldFromObject.inverse() *
        topDownHand((cup.worldFromObject * Eigen::Vector3d::Zero()) + Eigen::Vector3d(0, 0, 0.4),
                    0.0);
    EXPECT_EQ(graspTurnsHeld(scene, cup, above, params), 0);
}
