#include "grasp/GraspPlanner.h"

#include "params/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace lasergrasp::core {

namespace {

/// Points per metre sampled along each link's axis for the table check: the links are 4-8 cm
/// thick, so 1 cm spacing misses no dip toward the table.
constexpr double kAxisSamplesPerM = 100.0;

std::string millimetres(const char* format, double m) {
    char text[160];
    std::snprintf(text, sizeof text, format, m * 1000.0);
    return text;
}

bool finitePose(const Eigen::Isometry3d& pose) {
    return pose.matrix().allFinite();
}

/// A stable reason and what exactly failed.
struct Failure {
    std::string reason;
    std::string detail;
};

/// Fails the plan with a stable reason and what exactly failed.
GraspPlan failed(GraspPlan plan, const std::string& reason, const std::string& detail) {
    plan.feasible = false;
    plan.reason = reason;
    plan.detail = detail;
    plan.checks.push_back(detail);
    return plan;
}

/// The stable reason for an IK failure.
std::string ikReason(const IkResult& ik) {
    return ik.failure == IkFailure::JointLimits ? "outside joint limits" : "out of reach";
}

}  // namespace

TableTop TableTop::fromPlane(const Eigen::Vector4d& plane) {
    TableTop top;
    Eigen::Vector3d normal = plane.head<3>();
    double d = plane[3];
    const double length = normal.norm();
    if (!(length > 0.0) || !std::isfinite(d)) {
        top.frame.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
        return top;
    }
    normal /= length;
    d /= length;
    if (d < 0) {  // the origin must be on the up side: n . 0 + d > 0
        normal = -normal;
        d = -d;
    }
    top.frame.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal).toRotationMatrix();
    top.frame.translation() = -d * normal;
    return top;
}

double TableTop::heightAbove(const Eigen::Vector3d& p) const {
    return (frame.inverse() * p).z();
}

bool TableTop::isOverFootprint(const Eigen::Vector3d& p, double grow) const {
    const Eigen::Vector3d local = frame.inverse() * p;
    return std::abs(local.x()) <= width / 2 + grow && std::abs(local.y()) <= depth / 2 + grow;
}

TableTop TableTop::transformed(const Eigen::Isometry3d& newFromOld) const {
    TableTop out = *this;
    out.frame = newFromOld * frame;
    return out;
}

GraspPlannerOptions graspPlannerOptionsFrom(const ParameterSet& params) {
    GraspPlannerOptions options;
    options.pregraspDistanceM = params.get(param::grasp_plan_pregrasp_distance_m);
    options.liftHeightM = params.get(param::grasp_plan_lift_height_m);
    options.tableMarginM = params.get(param::grasp_plan_table_margin_m);
    options.handClearanceM = params.get(param::grasp_plan_hand_clearance_m);
    options.pathSamples = params.get(param::grasp_plan_path_samples);
    options.linear = linearPathOptionsFrom(params);
    options.ik = ikToleranceFrom(params);
    return options;
}

GraspPlanner::GraspPlanner(GraspPlannerOptions options)
    : options_(options), kinematics_(options.ik) {}

double GraspPlanner::tableClearance(const JacoJoints& joints, const TableTop& tableInBase) const {
    const std::array<Eigen::Isometry3d, 7> frames = kinematics_.jointFrames(joints);
    double clearance = std::numeric_limits<double>::infinity();
    // Segment k runs from frame k to frame k + 1; the last one (wrist to tool point) is the hand,
    // which closes around objects on the table and so only has to stay out of it. Segment 0
    // (base to shoulder) is the mount itself, which no motion moves: it is not checked.
    for (int k = 1; k + 1 < int(frames.size()); ++k) {
        const bool hand = k + 2 == int(frames.size());
        const double allowance = hand ? options_.handClearanceM : options_.tableMarginM;
        const Eigen::Vector3d a = frames[k].translation(), b = frames[k + 1].translation();
        const int samples = std::max(1, int(std::ceil((b - a).norm() * kAxisSamplesPerM)));
        for (int s = 0; s <= samples; ++s) {
            const Eigen::Vector3d p = a + (b - a) * (double(s) / samples);
            if (!tableInBase.isOverFootprint(p, allowance)) continue;
            clearance = std::min(clearance, tableInBase.heightAbove(p) - allowance);
        }
    }
    return clearance;
}

GraspPlan GraspPlanner::plan(const GraspRequest& request) const {
    GraspPlan plan;
    plan.cameraFromArmBase = request.cameraFromArmBase;
    if (!request.cameraFromObject) return failed(plan, "no pose estimate", "no pose estimate");
    if (!finitePose(*request.cameraFromObject)) {
        return failed(plan, "no pose estimate", "the pose estimate is not finite");
    }
    if (!request.objectFromGrasp) return failed(plan, "no taught grasp", "no taught grasp");
    if (!finitePose(*request.objectFromGrasp)) {
        return failed(plan, "no taught grasp", "the taught grasp is not a finite pose");
    }
    if (!finitePose(request.cameraFromArmBase)) {
        return failed(plan, "out of reach", "the arm mount (camera from arm base) is not finite");
    }
    const Eigen::Isometry3d baseFromCamera = request.cameraFromArmBase.inverse();
    const TableTop table = request.tableInCamera.transformed(baseFromCamera);
    const Eigen::Vector3d up = table.frame.linear().col(2);
    plan.grasp = baseFromCamera * *request.cameraFromObject * *request.objectFromGrasp;
    plan.pregrasp = plan.grasp * Eigen::Translation3d(0.0, 0.0, -options_.pregraspDistanceM);
    plan.lift = Eigen::Translation3d(options_.liftHeightM * up) * plan.grasp;

    // The grasp first, so that an unreachable object is "out of reach", not a path problem.
    const IkResult graspIk = kinematics_.inverseKinematics(plan.grasp, request.current.joints);
    if (!graspIk.ok) return failed(plan, ikReason(graspIk), "grasp: " + graspIk.status);
    plan.checks.push_back("grasp IK: " + graspIk.status);
    const IkResult preIk = kinematics_.inverseKinematics(plan.pregrasp, graspIk.joints);
    if (!preIk.ok) return failed(plan, ikReason(preIk), "pre-grasp: " + preIk.status);
    plan.checks.push_back("pre-grasp IK: " + preIk.status);
    plan.pregraspJoints = preIk.joints;

    // The table, then the other objects the camera sees (the fingers as they are now: the
    // driver checks each motion again with the closure it is sent with).
    const auto collision = [&](const JacoJoints& joints,
                               const std::string& where) -> std::optional<Failure> {
        const double clearance = tableClearance(joints, table);
        plan.tableClearanceM = std::min(plan.tableClearanceM, clearance);
        if (clearance < 0.0) {
            return Failure{
                "collides with the table",
                where + millimetres(": the arm is %.0f mm too close to the table", -clearance)};
        }
        if (!request.obstacles) return std::nullopt;
        std::string hit = request.obstacles->problem(ArmState{joints, request.current.fingers});
        if (hit.empty()) return std::nullopt;
        return Failure{"collides with an observed object", where + ": " + hit};
    };
    // The poses themselves first, so that a grasp under the table is reported as such.
    for (const auto& [joints, where] :
         {std::pair{graspIk.joints, "grasp"}, std::pair{preIk.joints, "pre-grasp"}}) {
        if (const auto failure = collision(joints, where)) {
            return failed(plan, failure->reason, failure->detail);
        }
    }
    const std::array<double, 6> toPregrasp = jointDelta(request.current.joints, preIk.joints);
    std::string why;
    if (!jointPathWithinLimits(request.current.joints, toPregrasp, &why)) {
        return failed(plan, "outside joint limits", "move to the pre-grasp: " + why);
    }
    for (int s = 0; s <= options_.pathSamples; ++s) {
        const JacoJoints joints =
            jointsAlong(request.current.joints, toPregrasp, double(s) / options_.pathSamples);
        if (const auto failure = collision(joints, "move to the pre-grasp")) {
            return failed(plan, failure->reason, failure->detail);
        }
    }

    // The approach and the lift: straight lines whose every waypoint is clear.
    const auto straight = [&](const JacoJoints& from, const Eigen::Isometry3d& to,
                              const std::string& name, const char* infeasible,
                              LinearPath& path) -> std::optional<Failure> {
        path = planLinearPath(kinematics_, from, to, options_.linear);
        if (!path.ok) return Failure{infeasible, name + ": " + path.reason};
        for (const JacoJoints& joints : path.joints) {
            if (auto failure = collision(joints, name)) return failure;
        }
        plan.checks.push_back(name + ": " + std::to_string(path.joints.size() - 1) +
                              " straight-line waypoints solved");
        return std::nullopt;
    };
    if (const auto failure = straight(preIk.joints, plan.grasp, "approach",
                                      "approach path not feasible", plan.approach)) {
        return failed(plan, failure->reason, failure->detail);
    }
    plan.graspJoints = plan.approach.joints.back();
    if (const auto failure = straight(plan.graspJoints, plan.lift, "lift", "lift path not feasible",
                                      plan.liftPath)) {
        return failed(plan, failure->reason, failure->detail);
    }
    plan.liftJoints = plan.liftPath.joints.back();
    plan.checks.push_back(
        std::isfinite(plan.tableClearanceM)
            ? millimetres("table: clear by %.0f mm beyond the margins", plan.tableClearanceM)
            : std::string("table: the arm never comes over it"));
    plan.feasible = true;
    return plan;
}

}  // namespace lasergrasp::core
