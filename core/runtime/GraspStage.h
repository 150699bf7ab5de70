#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "arm/ArmDriver.h"
#include "grasp/ArmSetup.h"
#include "grasp/GraspExecution.h"
#include "grasp/GraspPlanner.h"
#include "grasp/GraspResult.h"
#include "params/ParameterTable.h"
#include "pose/TemplateLibrary.h"
#include "runtime/FrameResult.h"
#include "runtime/ObservedObstacles.h"

namespace lasergrasp::core {

/// The grasp stage of the pipeline: per frame it brings the arm to the frame's time (frame
/// timestamps, at most grasp.exec.max_frame_step_s at once), runs the grasp execution with the
/// lock and the object's centroid as its observation, plans for the locked object when it has a
/// good pose and its library a taught grasp (again only when the pose or the arm's joints moved
/// past grasp.replan.*, or the other objects seen changed: a plan costs milliseconds), and says
/// what the grasp panel may offer. The other objects are the arm's obstacles, in the plan and
/// in every motion the driver is sent (runtime/ObservedObstacles).
/// Worker thread only, but for requestStop().
class GraspStage {
public:
    /// Throws std::invalid_argument when the setup has no driver.
    GraspStage(ArmSetup setup, const ParameterSet& params);

    /// New speeds, planner options and thresholds (the next plan uses them).
    void setParameters(const ParameterSet& params);

    /// The stage's work on one frame whose earlier stages are in `frame`; `libraries` are the
    /// pose stage's, where the locked object's taught grasp is looked up.
    std::shared_ptr<const GraspResult> update(
        const FrameResult& frame,
        const std::vector<std::shared_ptr<const TemplateLibrary>>& libraries);

    /// Starts one jog step from where the hand is (or is heading, while a jog still moves it):
    /// a straight move at grasp.jog.linear_speed_mps and/or a finger change. A latched fault
    /// (a stop) is cleared first: the jog is the user's new command. Throws std::runtime_error
    /// while a grasp executes, for a non-finite command, or with the driver's refusal.
    void jog(const JogCommand& command);

    /// The locked object's library (from the last update()) with the hand's current pose as its
    /// taught grasp in the turntable frame at the initial template:
    /// (cameraFromObject)^-1 * cameraFromArmBase * baseFromEndEffector. Throws std::runtime_error
    /// with teachUnavailable's reason when teaching is not possible now.
    TemplateLibrary taughtLibrary(
        const std::vector<std::shared_ptr<const TemplateLibrary>>& libraries) const;

    /// Starts executing the current plan; throws std::runtime_error with executeUnavailable's
    /// reason, or the driver's refusal. A latched fault (a stop) is cleared first.
    void execute();

    /// Halts the arm at once; a running execution ends Stopped. Never throws.
    void stop() { execution_.stop(); }
    /// The E-stop, from any thread: see GraspExecution::requestStop().
    void requestStop(StopCause cause) { execution_.requestStop(cause); }

    /// The arm driven.
    const ArmDriver& driver() const { return *setup_.driver; }
    /// The execution state machine (its phase, status, outcome).
    const GraspExecution& execution() const { return execution_; }

private:
    /// The locked object as of the last update(): its pose and whether the fit is good.
    struct LockedObject {
        std::string library;
        Eigen::Isometry3d cameraFromObject = Eigen::Isometry3d::Identity();
        bool good = false;
        std::string poseStatus;
    };
    /// Why teaching, or executing, is not possible now; empty when it is.
    std::string teachRefusal() const;
    std::string executeRefusal() const;
    /// The reasons both share: execution running, lock, pose.
    std::string objectRefusal() const;
    /// Plans for the locked object when its pose, its taught grasp or the arm moved since the
    /// last plan; says why not in planStatus_ when there is nothing to plan for.
    void replanIfNeeded(const TemplateLibrary* library);
    void clearLatchedFault();

    ArmSetup setup_;
    ParameterSet params_;
    Eigen::Isometry3d cameraFromArmBase_ = Eigen::Isometry3d::Identity();
    GraspPlanner planner_;
    JacoKinematics kinematics_;
    GraspExecution execution_;

    std::optional<double> lastTimestampS_;
    bool locked_ = false;
    std::optional<LockedObject> object_;
    GraspObservation observation_;
    std::optional<TableTop> table_;  ///< the last fitted table plane (camera frame)
    ObservedObstacles observed_;
    std::shared_ptr<const ObstacleMap> obstacles_;  ///< this frame's, as the driver has them
    std::optional<Eigen::Isometry3d> taughtGrasp_;  ///< of the locked object's library

    std::optional<GraspPlan> plan_;
    std::string planStatus_;
    /// What the current plan was made from, to tell when to re-plan.
    Eigen::Isometry3d plannedObject_ = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d plannedGrasp_ = Eigen::Isometry3d::Identity();
    JacoJoints plannedJoints_;
    std::shared_ptr<const ObstacleMap> plannedObstacles_;

    std::optional<Eigen::Isometry3d> jogTarget_;  ///< where the last jog step sends the hand
};

}  // namespace lasergrasp::core
