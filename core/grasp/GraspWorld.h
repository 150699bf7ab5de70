#pragma once

#include <optional>
#include <string>

#include "arm/ArmState.h"

namespace lasergrasp::core {

/// What closing the hand did to the object, as far as the world can tell.
struct GraspClosure {
    FingerClosure fingers;          ///< where the fingers stop
    std::optional<bool> succeeded;  ///< whether the grasp holds; none when it cannot be judged
    std::string reason;             ///< one of grasp_reason (GraspOutcome.h) when judged
    std::string detail;             ///< the figures behind the reason
};

/// The world the hand closes in: the simulation, which knows the objects' meshes, judges the
/// grasp and carries a held object with the hand. A real arm has none (its fingers close fully
/// and nothing is judged). Called on the thread that owns the arm.
class GraspWorld {
public:
    virtual ~GraspWorld() = default;
    /// Closes the fingers of the arm in `state` (from its current closure) on the object nearest
    /// the hand and judges the grasp; a successful grasp holds the object from now on.
    virtual GraspClosure close(const ArmState& state) = 0;
    /// Moves a held object with the hand of the arm in `state`; nothing when none is held.
    virtual void follow(const ArmState& state) = 0;
    /// Lets go of a held object (it stays where it is).
    virtual void release() = 0;
};

}  // namespace lasergrasp::core
