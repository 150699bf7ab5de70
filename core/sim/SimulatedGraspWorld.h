#pragma once

#include <map>
#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "arm/JacoKinematics.h"
#include "grasp/GraspOutcome.h"
#include "grasp/GraspWorld.h"
#include "grasp/MeshProximity.h"

namespace lasergrasp::core {

class SimulatedSource;

/// The simulation as a GraspWorld: the fingers close on the scene object nearest the hand
/// (closeFingersOnObject through judgeGrasp), and a successful grasp carries the object with the
/// hand (worldFromObject = worldFromEndEffector * handFromObject, through
/// SimulatedSource::setObjectPose, so the camera sees it rise). The table top is the scene's
/// world plane z = 0 (Scene's Table). Owner thread only; the source may be grabbing meanwhile.
class SimulatedGraspWorld final : public GraspWorld {
public:
    /// A world over the source's scene; the source must outlive it.
    SimulatedGraspWorld(SimulatedSource& source, GraspSuccessParams params);

    GraspClosure close(const ArmState& state) override;
    void follow(const ArmState& state) override;
    void release() override;

    /// The id of the held object, if any.
    std::optional<int> heldObject() const;
    /// The judgement of the last close(), if there was one with an object to close on.
    const std::optional<GraspJudgement>& lastJudgement() const { return lastJudgement_; }

private:
    /// The end effector in the world for an arm state.
    Eigen::Isometry3d worldFromEndEffector(const ArmState& state) const;
    const MeshProximity& proximityOf(int id, const std::shared_ptr<const Mesh>& mesh);

    struct Held {
        int id = 0;
        Eigen::Isometry3d handFromObject = Eigen::Isometry3d::Identity();
    };

    SimulatedSource& source_;
    GraspSuccessParams params_;
    JacoKinematics kinematics_;
    Eigen::Isometry3d worldFromArmBase_;
    std::map<int, std::unique_ptr<const MeshProximity>> proximity_;  ///< built on first use
    std::optional<Held> held_;
    std::optional<GraspJudgement> lastJudgement_;
};

}  // namespace lasergrasp::core
