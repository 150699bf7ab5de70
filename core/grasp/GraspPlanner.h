#pragma once

#include <Eigen/Geometry>

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arm/ArmPath.h"
#include "arm/ArmState.h"
#include "arm/JacoKinematics.h"
#include "arm/ObstacleMap.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// The table top the arm must keep clear of: a rectangle, or an unbounded plane when only a
/// fitted plane is known, in some frame (the camera's or the arm base's).
struct TableTop {
    /// Origin at the centre of the top surface, z its upward normal, x along its width.
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    double width = std::numeric_limits<double>::infinity();
    double depth = std::numeric_limits<double>::infinity();

    /// An unbounded top from plane coefficients ax + by + cz + d = 0 (TabletopSegmentation::plane,
    /// camera frame), its up side the one the frame's origin (the camera) is on.
    static TableTop fromPlane(const Eigen::Vector4d& plane);

    /// Signed height of p above the top surface (negative below).
    double heightAbove(const Eigen::Vector3d& p) const;

    /// Whether p is above or below the top's rectangle grown by `grow` on every side.
    bool isOverFootprint(const Eigen::Vector3d& p, double grow) const;

    /// The same table in another frame: newFromOld maps this one's frame to the new one.
    TableTop transformed(const Eigen::Isometry3d& newFromOld) const;
};

/// How the planner places the poses around the grasp and how far it keeps the arm from the table.
struct GraspPlannerOptions {
    double pregraspDistanceM{};  ///< pre-grasp: back along the hand's approach axis
    double liftHeightM{};        ///< lift: up along the table normal
    double tableMarginM{};       ///< the arm's axis from the shoulder to the wrist, above the top
    double handClearanceM{};     ///< the hand's axis from the wrist to the tool point
    int pathSamples{};  ///< samples of the joint move to the pre-grasp checked for the table
    LinearPathOptions linear;
    IkTolerance ik;
};

/// The options from the parameter table (grasp.plan.*, arm.linear.*, arm.ik.*).
GraspPlannerOptions graspPlannerOptionsFrom(const ParameterSet& params);

/// What the planner is asked: where the object is, how it was taught to be grasped, where the
/// arm and the table are, and where the arm is now.
struct GraspRequest {
    /// The estimated pose of the object's initial-template frame in the camera frame (the pose
    /// stage's targetFromInitial composed with the library's cameraFromTurntable); none while
    /// there is no estimate.
    std::optional<Eigen::Isometry3d> cameraFromObject;
    /// The taught grasp: the end effector's pose in the object's initial-template frame; none
    /// while the caregiver has not taught one.
    std::optional<Eigen::Isometry3d> objectFromGrasp;
    Eigen::Isometry3d cameraFromArmBase = Eigen::Isometry3d::Identity();
    TableTop tableInCamera;
    ArmState current;
    /// The objects the camera sees besides this one (base frame); null: none checked.
    std::shared_ptr<const ObstacleMap> obstacles;
};

/// A grasp worked out for the arm, or why it cannot be done.
///
/// The end effector's +z is its approach axis: JacoKinematics' tool frame is kinova-ros's
/// j2n6s300_end_effector, whose z points out of the palm between the fingers (the URDF turns
/// link 6 by pi about x and moves 0.16 m down its axis; GraspPlannerTest checks the direction
/// on FK). So the pre-grasp is the grasp moved back by the pre-grasp distance along its own -z.
struct GraspPlan {
    bool feasible = false;
    /// Empty when feasible, else one of: "no pose estimate", "no taught grasp", "out of reach",
    /// "outside joint limits", "collides with the table", "collides with an observed object",
    /// "approach path not feasible", "lift path not feasible". Stable: the GUI and the grasp-trials
    /// counts key on it.
    std::string reason;
    std::string detail;  ///< what exactly failed, e.g. "pre-grasp: unreachable: the target is ..."
    /// Every check done, in order, with its outcome ("grasp IK: reached ...", "table: clear by
    /// 0.21 m", ...): for the stage inspector.
    std::vector<std::string> checks;

    Eigen::Isometry3d cameraFromArmBase = Eigen::Isometry3d::Identity();
    /// The end effector's poses in the arm base frame (camera frame: cameraFromArmBase * pose).
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d pregrasp = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
    /// The joints of each pose; grasp and lift are the ends of the straight approach and lift,
    /// so executing moveToJoints(pregraspJoints), moveLinear(grasp), moveLinear(lift) from them
    /// follows exactly the joints checked here.
    JacoJoints pregraspJoints, graspJoints, liftJoints;
    /// The approach (pre-grasp to grasp) and the lift (grasp to lift) as IK waypoints.
    LinearPath approach, liftPath;
    /// The smallest height of the arm's axis above the table less its allowance (table margin,
    /// hand clearance) anywhere on the checked motion, in m; over the table's footprint only.
    double tableClearanceM = std::numeric_limits<double>::infinity();
};

/// Composes the estimated pose with the taught grasp and checks that the arm can do it: IK of
/// the grasp and the pre-grasp from the current joints within the joint limits, the joint move
/// to the pre-grasp, the straight approach and the lift clear of the table (the arm's axis
/// through its joint frames, shoulder to wrist, above the top by the table margin, the hand's by
/// the hand clearance, wherever they are over the top's footprint), and every link clear of the
/// request's observed obstacles at the same poses. Deterministic; never throws.
/// Not thread safe (its JacoKinematics keeps scratch state): one planner per thread.
class GraspPlanner {
public:
    /// A planner with the options.
    explicit GraspPlanner(GraspPlannerOptions options = graspPlannerOptionsFrom(ParameterSet()));

    /// The plan for the request (see the class comment).
    GraspPlan plan(const GraspRequest& request) const;

    /// How far the arm's axis at `joints` is above the table (arm base frame), over its
    /// footprint; +inf when no part is over it. The hand's part counts less the hand clearance
    /// and the rest less the table margin, so a negative value is a collision.
    double tableClearance(const JacoJoints& joints, const TableTop& tableInBase) const;

private:
    GraspPlannerOptions options_;
    JacoKinematics kinematics_;
};

}  // namespace lasergrasp::core
