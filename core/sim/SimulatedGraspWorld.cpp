#include "sim/SimulatedGraspWorld.h"

#include <limits>

#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

SimulatedGraspWorld::SimulatedGraspWorld(SimulatedSource& source, GraspSuccessParams params)
    : source_(source), params_(params), worldFromArmBase_(source.scene().worldFromArmBase) {}

Eigen::Isometry3d SimulatedGraspWorld::worldFromEndEffector(const ArmState& state) const {
    return worldFromArmBase_ * kinematics_.forwardKinematics(state.joints);
}

const MeshProximity& SimulatedGraspWorld::proximityOf(int id,
                                                      const std::shared_ptr<const Mesh>& mesh) {
    auto& slot = proximity_[id];
    if (!slot) slot = std::make_unique<const MeshProximity>(mesh);
    return *slot;
}

GraspClosure SimulatedGraspWorld::close(const ArmState& state) {
    held_.reset();
    lastJudgement_.reset();
    const Eigen::Vector3d tool = worldFromEndEffector(state).translation();
    // The object to close on: the one whose surface is nearest the tool point, between the
    // fingertips, whichever the caregiver meant.
    const SimulatedSource::PlacedObject* nearest = nullptr;
    double nearestDistance = std::numeric_limits<double>::infinity();
    const std::vector<SimulatedSource::PlacedObject> objects = source_.placedObjects();
    for (const auto& object : objects) {
        const MeshProximity& proximity = proximityOf(object.id, object.mesh);
        const double d = proximity.nearest(object.worldFromObject.inverse() * tool).signedDistance;
        if (d < nearestDistance) {
            nearestDistance = d;
            nearest = &object;
        }
    }
    GraspClosure closure;
    if (!nearest) {
        closure.fingers.value = {1.0, 1.0, 1.0};
        closure.succeeded = false;
        closure.reason = grasp_reason::kClosedOnNothing;
        closure.detail = "the scene has no object";
        return closure;
    }
    const GraspJudgement judgement =
        judgeGrasp(state, worldFromArmBase_, proximityOf(nearest->id, nearest->mesh),
                   nearest->worldFromObject, 0.0, params_);
    closure.fingers = judgement.closedState.fingers;
    closure.succeeded = judgement.success;
    closure.reason = judgement.reason;
    closure.detail = "'" + nearest->name + "': " + judgement.detail;
    if (judgement.success) held_ = Held{nearest->id, judgement.handFromObject};
    lastJudgement_ = judgement;
    return closure;
}

void SimulatedGraspWorld::follow(const ArmState& state) {
    if (!held_) return;
    source_.setObjectPose(held_->id, worldFromEndEffector(state) * held_->handFromObject);
}

void SimulatedGraspWorld::release() {
    held_.reset();
}

std::optional<int> SimulatedGraspWorld::heldObject() const {
    if (!held_) return std::nullopt;
    return held_->id;
}

}  // namespace lasergrasp::core
