#pragma once

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "arm/ArmState.h"
#include "grasp/GraspPlanner.h"

namespace lasergrasp::core {

/// Where the execution of a grasp is: idle, one of its moves, or how it ended.
enum class GraspPhase { Idle, ToPregrasp, Approach, Close, Lift, Done, Failed, Aborted, Stopped };

/// "idle", "to pre-grasp", "approach", "close", "lift", "done", "failed", "aborted", "stopped".
std::string graspPhaseName(GraspPhase phase);

/// One jog step of the hand asked for by the caregiver: a shift in the arm base frame, a turn
/// about the hand's own axes (roll x, pitch y, yaw z of the end-effector frame) and a change of
/// the fingers' closure (all three alike, clamped to [0, 1]).
struct JogCommand {
    Eigen::Vector3d translationM = Eigen::Vector3d::Zero();
    Eigen::Vector3d rotationRad = Eigen::Vector3d::Zero();
    double fingerDelta = 0.0;
};

/// The arm and the grasp in one frame: what the cloud view draws (the arm, the planned gripper)
/// and the grasp panel shows and enables. Immutable once published.
struct GraspResult {
    ArmState arm;  ///< the arm's joints and fingers now
    Eigen::Isometry3d cameraFromArmBase = Eigen::Isometry3d::Identity();
    bool armMoving = false;
    std::string armFault;  ///< the driver's fault message; empty when none

    /// The plan for the locked object, when it has a pose and its library a taught grasp
    /// (feasible or not: GraspPlan::reason says why not).
    std::optional<GraspPlan> plan;
    /// One line about planning for the user: "feasible: clear of the table by 0.05 m",
    /// "no taught grasp for 'cup': teach one", "no object locked".
    std::string planStatus;

    GraspPhase phase = GraspPhase::Idle;
    /// One line about the execution: "approach: 0.04 m to go", "lifted: grasped",
    /// "aborted: the lock was lost", "stopped by the user".
    std::string executionStatus;
    /// In the simulation only, after closing: whether the grasp holds and why not (one of
    /// grasp_reason in GraspOutcome.h). Empty when not judged (a real arm, or not closed yet).
    std::optional<bool> succeeded;
    std::string outcomeReason;

    /// What the grasp panel may offer now, and why not (shown as the tooltip).
    bool canTeach = false;
    std::string teachUnavailable;
    bool canExecute = false;
    std::string executeUnavailable;
};

}  // namespace lasergrasp::core
