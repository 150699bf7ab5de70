#include "runtime/GraspStage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "grasp/ArmMount.h"

namespace lasergrasp::core {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// Whether two poses differ by more than the distance or the angle.
bool movedApart(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double metres,
                double radians) {
    return (a.translation() - b.translation()).norm() > metres ||
           Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() > radians;
}

std::string centimetres(double m) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f m", m);
    return text;
}

const TemplateLibrary* findLibrary(
    const std::vector<std::shared_ptr<const TemplateLibrary>>& libraries, const std::string& name) {
    for (const auto& library : libraries) {
        if (library && library->name == name) return library.get();
    }
    return nullptr;
}

/// The table top as the plane n.p + d = 0 of the arm base frame (n up), for the envelope;
/// nullopt when the fit is not a plane.
std::optional<Eigen::Vector4d> planeInBase(const TableTop& inCamera,
                                           const Eigen::Isometry3d& cameraFromArmBase) {
    const TableTop top = inCamera.transformed(cameraFromArmBase.inverse());
    if (!top.frame.matrix().allFinite()) return std::nullopt;
    const Eigen::Vector3d up = top.frame.linear().col(2);
    Eigen::Vector4d plane;
    plane << up, -up.dot(top.frame.translation());
    return plane;
}

}  // namespace

GraspStage::GraspStage(ArmSetup setup, const ParameterSet& params)
    : setup_(std::move(setup)),
      execution_(setup_.driver ? *setup_.driver
                               : throw std::invalid_argument("the grasp stage needs an arm driver"),
                 setup_.world.get(), graspExecutionOptionsFrom(params)) {
    setParameters(params);
}

void GraspStage::setParameters(const ParameterSet& params) {
    params_ = params;
    cameraFromArmBase_ = setup_.cameraFromArmBase.value_or(cameraFromArmBaseParams(params));
    planner_ = GraspPlanner(graspPlannerOptionsFrom(params));
    setup_.driver->setEnvelopeOptions(safetyEnvelopeOptionsFrom(params));
    observed_.setOptions(obstacleMapOptionsFrom(params));
    execution_.setOptions(graspExecutionOptionsFrom(params));
    plan_.reset();  // planned again on the next frame, with the new options
}

void GraspStage::clearLatchedFault() {
    if (setup_.driver->fault().latched) setup_.driver->clearFault();
}

std::string GraspStage::objectRefusal() const {
    if (execution_.running()) return "the arm is executing a grasp";
    if (!locked_) return "no object locked";
    if (!object_) return "no pose for the locked object";
    if (!object_->good) return "the locked object's pose is a poor fit: " + object_->poseStatus;
    return {};
}

std::string GraspStage::teachRefusal() const {
    if (std::string why = objectRefusal(); !why.empty()) return why;
    if (setup_.driver->isMoving()) return "the arm is moving";
    return {};
}

std::string GraspStage::executeRefusal() const {
    if (std::string why = objectRefusal(); !why.empty()) return why;
    if (!taughtGrasp_) return "no taught grasp for '" + object_->library + "': teach one first";
    if (setup_.driver->isMoving()) return "the arm is moving";
    if (!plan_) return "not planned yet";
    if (!plan_->feasible) return "not feasible: " + plan_->reason;
    return {};
}

void GraspStage::replanIfNeeded(const TemplateLibrary* library) {
    taughtGrasp_ = library ? library->turntableFromGrasp : std::nullopt;
    if (execution_.running()) return;  // the plan being executed stays as it is
    if (!locked_ || !object_ || !object_->good || !taughtGrasp_ || !table_) {
        plan_.reset();
        if (!locked_) {
            planStatus_ = "no object locked";
        } else if (!object_ || !object_->good) {
            planStatus_ = "no pose for the locked object";
        } else if (!taughtGrasp_) {
            planStatus_ = "no taught grasp for '" + object_->library + "': teach one first";
        } else {
            planStatus_ = "no table plane to plan against";
        }
        return;
    }
    const JacoJoints joints = setup_.driver->state().joints;
    const std::array<double, 6> turned = jointDelta(plannedJoints_, joints);
    const double jointLimit = params_.get(param::grasp_replan_joint_deg) * kDeg;
    const bool replan = !plan_ ||
                        movedApart(plannedObject_, object_->cameraFromObject,
                                   params_.get(param::grasp_replan_translation_m),
                                   params_.get(param::grasp_replan_rotation_deg) * kDeg) ||
                        !plannedGrasp_.isApprox(*taughtGrasp_) || plannedObstacles_ != obstacles_ ||
                        std::any_of(turned.begin(), turned.end(),
                                    [&](double d) { return std::abs(d) > jointLimit; });
    if (!replan) return;
    GraspRequest request;
    request.cameraFromObject = object_->cameraFromObject;
    request.objectFromGrasp = taughtGrasp_;
    request.cameraFromArmBase = cameraFromArmBase_;
    request.tableInCamera = *table_;
    request.current = setup_.driver->state();
    request.obstacles = obstacles_;
    plan_ = planner_.plan(request);
    plannedObstacles_ = obstacles_;
    plannedObject_ = object_->cameraFromObject;
    plannedGrasp_ = *taughtGrasp_;
    plannedJoints_ = joints;
    planStatus_ = plan_->feasible
                      ? "feasible: clear of the table by " + centimetres(plan_->tableClearanceM)
                      : "not feasible: " + plan_->reason + " (" + plan_->detail + ")";
}

std::shared_ptr<const GraspResult> GraspStage::update(
    const FrameResult& frame,
    const std::vector<std::shared_ptr<const TemplateLibrary>>& libraries) {
    // What the camera says this frame.
    locked_ = frame.lock.locked && frame.determination.found();
    observation_ = {};
    // The lock has its own hysteresis; a frame whose cluster was not matched to it loses only
    // the centroid, not the lock.
    observation_.locked = frame.lock.locked;
    if (locked_ && frame.segmentation) {
        const auto& cluster =
            frame.segmentation->clusters.at(std::size_t(frame.determination.cluster));
        observation_.objectCentroid = cluster.centroid.cast<double>();
    }
    if (frame.segmentation && frame.segmentation->planeFound) {
        table_ = TableTop::fromPlane(frame.segmentation->plane.cast<double>());
        setup_.driver->setTable(planeInBase(*table_, cameraFromArmBase_));
    }
    obstacles_ = observed_.update(
        frame.segmentation.get(), locked_ ? frame.determination.cluster : -1,
        cameraFromArmBase_.inverse(), setup_.driver->state(), setup_.driver->envelope().table());
    setup_.driver->setObstacles(obstacles_);
    object_.reset();
    const TemplateLibrary* library = nullptr;
    if (locked_ && frame.pose) {
        library = findLibrary(libraries, frame.pose->library);
        if (library) {
            LockedObject object;
            object.library = library->name;
            // The estimate is single precision: its rotation is orthonormal to 1e-7, not to
            // the tolerance IK checks a target's rotation with, so it is made exactly so.
            Eigen::Isometry3d targetFromInitial(
                frame.pose->estimate.targetFromInitial.cast<double>());
            targetFromInitial.linear() =
                Eigen::Quaterniond(targetFromInitial.linear()).normalized().toRotationMatrix();
            object.cameraFromObject = targetFromInitial * library->cameraFromTurntable;
            object.good = frame.pose->estimate.good;
            object.poseStatus = frame.pose->estimate.status;
            object_ = object;
        }
    }

    // The arm to the frame's time, the execution with it.
    double dt = 0.0;
    if (frame.frame) {
        const double now = frame.frame->timestampS;
        if (lastTimestampS_) {
            dt = std::clamp(now - *lastTimestampS_, 0.0,
                            params_.get(param::grasp_exec_max_frame_step_s));
        }
        lastTimestampS_ = now;
    }
    execution_.advance(dt, observation_);
    replanIfNeeded(library);

    auto result = std::make_shared<GraspResult>();
    result->arm = setup_.driver->state();
    result->cameraFromArmBase = cameraFromArmBase_;
    result->armMoving = setup_.driver->isMoving();
    result->armFault = setup_.driver->fault().message;
    result->plan = execution_.running() ? execution_.plan() : plan_;
    result->planStatus = execution_.running() ? "executing the plan" : planStatus_;
    result->phase = execution_.phase();
    result->executionStatus = execution_.status();
    result->succeeded = execution_.succeeded();
    result->outcomeReason = execution_.outcomeReason();
    result->teachUnavailable = teachRefusal();
    result->canTeach = result->teachUnavailable.empty();
    result->executeUnavailable = executeRefusal();
    result->canExecute = result->executeUnavailable.empty();
    return result;
}

void GraspStage::jog(const JogCommand& command) {
    if (execution_.running())
        throw std::runtime_error("the arm is executing a grasp: stop it first");
    if (!command.translationM.allFinite() || !command.rotationRad.allFinite() ||
        !std::isfinite(command.fingerDelta)) {
        throw std::runtime_error("the jog step is not a finite number");
    }
    clearLatchedFault();
    ArmDriver& driver = *setup_.driver;
    const ArmState state = driver.state();
    if (!command.translationM.isZero() || !command.rotationRad.isZero()) {
        // Steps given faster than the arm moves add up from where the last one is heading.
        const Eigen::Isometry3d from = driver.isMoving() && jogTarget_
                                           ? *jogTarget_
                                           : kinematics_.forwardKinematics(state.joints);
        Eigen::Isometry3d target = from;
        target.translation() += command.translationM;
        target.linear() =
            from.linear() * (Eigen::AngleAxisd(command.rotationRad.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(command.rotationRad.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(command.rotationRad.x(), Eigen::Vector3d::UnitX()))
                                .matrix();
        const ArmCommandResult r =
            driver.moveLinear(target, params_.get(param::grasp_jog_linear_speed_mps));
        if (!r.accepted) throw std::runtime_error("jog refused: " + r.reason);
        jogTarget_ = target;
    }
    if (command.fingerDelta != 0.0) {
        FingerClosure fingers = state.fingers;
        for (double& c : fingers.value) c = std::clamp(c + command.fingerDelta, 0.0, 1.0);
        const ArmCommandResult r = driver.setFingers(fingers);
        if (!r.accepted) throw std::runtime_error("fingers refused: " + r.reason);
    }
}

TemplateLibrary GraspStage::taughtLibrary(
    const std::vector<std::shared_ptr<const TemplateLibrary>>& libraries) const {
    if (std::string why = teachRefusal(); !why.empty()) throw std::runtime_error(why);
    const TemplateLibrary* library = findLibrary(libraries, object_->library);
    if (!library) {
        throw std::runtime_error("the library '" + object_->library + "' is no longer loaded");
    }
    TemplateLibrary taught = *library;
    taught.turntableFromGrasp = object_->cameraFromObject.inverse() * cameraFromArmBase_ *
                                kinematics_.forwardKinematics(setup_.driver->state().joints);
    return taught;
}

void GraspStage::execute() {
    clearLatchedFault();
    if (std::string why = executeRefusal(); !why.empty()) throw std::runtime_error(why);
    if (!execution_.start(*plan_, observation_)) throw std::runtime_error(execution_.status());
}

}  // namespace lasergrasp::core
