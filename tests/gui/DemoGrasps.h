#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "DemoResults.h"
#include "grasp/ArmMount.h"
#include "grasp/GraspPlanner.h"
#include "grasp/GraspResult.h"
#include "sim/SimulatedArmSetup.h"

namespace lasergrasp::test {

/// The demo scene, built once per run.
inline const core::Scene& demoSceneOnce() {
    static const core::Scene scene = core::demoScene();
    return scene;
}

/// The demo scene's object of `kind`.
inline const core::SceneObject& demoObject(core::ObjectKind kind) {
    for (const core::SceneObject& o : demoSceneOnce().objects) {
        if (o.kind == kind) return o;
    }
    throw std::logic_error("no such object in the demo scene");
}

/// A taught grasp: the hand in the object frame at its mesh box's centre, approaching along
/// `approach` with its x along `across`.
inline Eigen::Isometry3d demoGraspAt(const core::SceneObject& object,
                                     const Eigen::Vector3d& approach,
                                     const Eigen::Vector3d& across) {
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
    grasp.linear().col(2) = approach.normalized();
    grasp.linear().col(0) = across.normalized();
    grasp.linear().col(1) = grasp.linear().col(2).cross(grasp.linear().col(0));
    grasp.translation() =
        (0.5 * (object.mesh->minCorner() + object.mesh->maxCorner())).cast<double>();
    return grasp;
}

/// The real planner's plan for the taught grasp of a demo object at its true pose, from the home
/// pose, with the demo scene's arm mount and table.
inline core::GraspPlan demoPlan(const core::SceneObject& object,
                                const Eigen::Isometry3d& objectFromGrasp) {
    const core::Scene& scene = demoSceneOnce();
    core::GraspRequest request;
    request.cameraFromObject = scene.worldFromCamera.inverse() * object.worldFromObject;
    request.objectFromGrasp = objectFromGrasp;
    request.cameraFromArmBase = core::cameraFromArmBase(scene);
    request.tableInCamera = core::tableTopInCamera(scene);
    request.current = core::ArmState{core::homePose(), {}};
    return core::GraspPlanner().plan(request);
}

/// Straight down onto the demo cup: feasible.
inline core::GraspPlan demoCupTopDownPlan() {
    const core::SceneObject& cup = demoObject(core::ObjectKind::Cup);
    return demoPlan(cup, demoGraspAt(cup, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()));
}

/// From the side onto the flat demo fork: the wrist would hit the table.
inline core::GraspPlan demoForkSidePlan() {
    const core::SceneObject& fork = demoObject(core::ObjectKind::Fork);
    return demoPlan(fork, demoGraspAt(fork, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()));
}

/// The grasp state the core publishes for `plan` with the arm at `arm`, idle: execution offered
/// when the plan is feasible, teaching always.
inline core::GraspResult demoGraspResult(const core::GraspPlan& plan, const core::ArmState& arm) {
    core::GraspResult grasp;
    grasp.arm = arm;
    grasp.cameraFromArmBase = plan.cameraFromArmBase;
    grasp.plan = plan;
    grasp.planStatus = plan.feasible ? "feasible: clear of the table by " +
                                           std::to_string(plan.tableClearanceM).substr(0, 5) + " m"
                                     : plan.reason + ": " + plan.detail;
    grasp.canTeach = true;
    grasp.canExecute = plan.feasible;
    if (!plan.feasible) grasp.executeUnavailable = "the plan is not feasible: " + plan.reason;
    return grasp;
}

/// A copy of `result` carrying `grasp`.
inline core::FrameResultPtr withGrasp(const core::FrameResultPtr& result,
                                      const core::GraspResult& grasp) {
    auto copy = result ? std::make_shared<core::FrameResult>(*result)
                       : std::make_shared<core::FrameResult>();
    copy->grasp = std::make_shared<const core::GraspResult>(grasp);
    return copy;
}

}  // namespace lasergrasp::test
