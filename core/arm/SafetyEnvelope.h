#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arm/ArmState.h"
#include "arm/ObstacleMap.h"

namespace lasergrasp::core {

class ParameterSet;

/// Where the arm may go, in its base frame (x toward the table, y to the left, z up): a workspace
/// box every link stays in, a keep-out box for the user's body (in front of the wheelchair seat)
/// that no link enters, the measured table plane the hand stays above, and a slower speed near
/// the user (arm.envelope.*).
struct SafetyEnvelopeOptions {
    Eigen::AlignedBox3d workspace;
    bool userKeepOut = true;
    Eigen::AlignedBox3d user;
    double tableMarginM{};   ///< the hand's lowest proxy at least this far above the table
    double nearUserM{};      ///< a hand closer than this to the user's box moves slower
    double nearUserSpeed{};  ///< the speed factor (0, 1] there
    double sampleStepRad{};  ///< joint moves are checked at least this finely between ends
};

/// The options from the parameter table (arm.envelope.*).
SafetyEnvelopeOptions safetyEnvelopeOptionsFrom(const ParameterSet& params);

/// The outcome of an envelope check of a motion.
struct EnvelopeCheck {
    bool ok = false;
    /// Why not: "waypoint 3 of 40: the hand would enter the user's keep-out box (by 2.1 cm)".
    std::string reason;
    double speedFactor = 1.0;  ///< the motion's speed is scaled by this (near the user)
};

/// Checks arm configurations against SafetyEnvelopeOptions. The link proxies of
/// arm/ArmGeometry stand for the arm's volume, so the check is the same whether the meshes are
/// loaded or not. Pure Eigen: thread safe, copyable.
class SafetyEnvelope {
public:
    explicit SafetyEnvelope(SafetyEnvelopeOptions options);

    /// The table top as the plane n.p + d = 0 (n the unit upward normal, base frame); nullopt
    /// until a plane is measured, and then the table is not checked.
    void setTable(std::optional<Eigen::Vector4d> planeInBase) { table_ = planeInBase; }
    const std::optional<Eigen::Vector4d>& table() const { return table_; }
    /// What the camera sees besides the object to grasp (base frame); no link may touch it.
    /// Null: nothing observed, nothing checked.
    void setObstacles(std::shared_ptr<const ObstacleMap> obstacles) {
        obstacles_ = std::move(obstacles);
    }
    const std::shared_ptr<const ObstacleMap>& obstacles() const { return obstacles_; }
    const SafetyEnvelopeOptions& options() const { return options_; }

    /// Why the arm in this state is outside the envelope (empty: inside); `nearUser`, when
    /// given, is set when the hand is within nearUserM of the user's box.
    std::string problem(const ArmState& state, bool* nearUser = nullptr) const;

    /// Checks every waypoint of a path, with the fingers as given, and between two waypoints
    /// joint-space samples at most sampleStepRad apart (the arm moves linearly in joint space
    /// between waypoints: arm/ArmPath's jointDelta).
    EnvelopeCheck checkPath(const std::vector<JacoJoints>& waypoints,
                            const FingerClosure& fingers) const;

private:
    SafetyEnvelopeOptions options_;
    std::optional<Eigen::Vector4d> table_;
    std::shared_ptr<const ObstacleMap> obstacles_;
};

}  // namespace lasergrasp::core
