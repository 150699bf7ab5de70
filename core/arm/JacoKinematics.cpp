#include "arm/JacoKinematics.h"

#include "params/ParameterTable.h"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace lasergrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kJoints = 6;

// The robot's published geometry, fixed data rather than rows of the parameter table: a user who
// changed one would make the model disagree with the arm, not tune it. Jaco 2 lengths (m) of
// Kinova's DH documentation, as in WPI's wpi_jaco_wrapper (jaco_kinematics.h, the JACO2 values;
// docs.ros.org/en/indigo/api/wpi_jaco_wrapper).
constexpr double kD1 = 0.2755;  // base to shoulder
constexpr double kD2 = 0.41;    // upper arm
constexpr double kE2 = 0.0098;  // elbow offset along joint 3
constexpr double kD3 = 0.2073;  // forearm
constexpr double kD4 = 0.0741;  // first wrist segment
constexpr double kD5 = 0.0741;  // second wrist segment
constexpr double kD6 = 0.160;   // wrist to the end effector (hand)

/// One classic DH row: Rz(theta) Tz(d) Tx(a) Rx(alpha), theta the joint's DH angle.
struct DhRow {
    double alpha;
    double a;
    double d;
};

// Classic DH rows of Kinova's "DH Parameters of Jaco" (v1.0.8, 2013), as reproduced in Peter
// Corke's Robotics Toolbox (mdl_jaco.m: alpha pi/2, pi, pi/2, 2aa, 2aa, pi; a 0, D2, 0...; d D1, 0,
// -e2, -d4b, -d5b, -d6b) and in wpi_jaco_wrapper. The 60 deg wrist has consecutive wrist axes
// 2 aa apart; d4b..d6b place the frames where those skewed axes intersect.
std::array<DhRow, kJoints> dhRows() {
    const double aa = 30.0 * kDeg;
    const double ratio = std::sin(aa) / std::sin(2.0 * aa);
    const double d4b = kD3 + ratio * kD4;
    const double d5b = ratio * kD4 + ratio * kD5;
    const double d6b = ratio * kD5 + kD6;
    return {{{kPi / 2, 0.0, kD1},
             {kPi, kD2, 0.0},
             {kPi / 2, 0.0, -kE2},
             {2 * aa, 0.0, -d4b},
             {2 * aa, 0.0, -d5b},
             {kPi, 0.0, -d6b}}};
}

// DH angle = sign * Kinova angle + offset (theta1 = -q1, theta2 = q2 - 90, theta3 = q3 + 90,
// theta4 = q4, theta5 = q5 - 180, theta6 = q6 + 90 deg): fitted to kinova-ros's j2n6s300 URDF,
// whose angles are those the arm reports; JacoKinematicsTest checks the match (0.08 mm).
constexpr std::array<double, kJoints> kDhSign = {-1, 1, 1, 1, 1, 1};
constexpr std::array<double, kJoints> kDhOffset = {0, -90 * kDeg,  90 * kDeg,
                                                   0, -180 * kDeg, 90 * kDeg};

// Joint limits of the j2n6s300 (kinova-ros kinova_description/urdf/j2n6s300.xacro, matching
// Kinova's specification): joints 2 and 3 stop short of folding the arm into itself.
const std::array<JacoJointLimit, kJoints> kLimits = {{
    {true, 0.0, 0.0, 36 * kDeg},
    {false, 47 * kDeg, 313 * kDeg, 36 * kDeg},
    {false, 19 * kDeg, 341 * kDeg, 36 * kDeg},
    {true, 0.0, 0.0, 48 * kDeg},
    {true, 0.0, 0.0, 48 * kDeg},
    {true, 0.0, 0.0, 48 * kDeg},
}};

// Spread restarts cover the other arm configurations (elbow, wrist flips) the seed's basin
// misses; a fixed RNG seed keeps the answer reproducible.
constexpr int kSeeds = 24;
constexpr unsigned kSeedRng = 20240601u;

double wrapPi(double angle) {
    const double w = std::remainder(angle, 2 * kPi);
    return w <= -kPi ? w + 2 * kPi : w;
}

double wrapTwoPi(double angle) {
    const double w = std::fmod(angle, 2 * kPi);
    return w < 0 ? w + 2 * kPi : w;
}

/// The joints in their canonical ranges (see JacoJoints).
JacoJoints canonical(const JacoJoints& joints) {
    JacoJoints out;
    for (int i = 0; i < kJoints; ++i) {
        out.q[i] = kLimits[i].continuous ? wrapPi(joints.q[i]) : wrapTwoPi(joints.q[i]);
    }
    return out;
}

KDL::JntArray toDh(const JacoJoints& joints) {
    KDL::JntArray theta(kJoints);
    for (int i = 0; i < kJoints; ++i) theta(i) = kDhSign[i] * joints.q[i] + kDhOffset[i];
    return theta;
}

JacoJoints fromDh(const KDL::JntArray& theta) {
    JacoJoints joints;
    for (int i = 0; i < kJoints; ++i) joints.q[i] = kDhSign[i] * (theta(i) - kDhOffset[i]);
    return canonical(joints);
}

KDL::Frame toKdl(const Eigen::Isometry3d& pose) {
    const Eigen::Matrix3d& r = pose.linear();
    const Eigen::Vector3d& p = pose.translation();
    return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                                    r(2, 1), r(2, 2)),
                      KDL::Vector(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d fromKdl(const KDL::Frame& frame) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) pose.linear()(r, c) = frame.M(r, c);
        pose.translation()(r) = frame.p(r);
    }
    return pose;
}

/// Position (m) and rotation (rad) distance between two poses.
std::pair<double, double> poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    const Eigen::AngleAxisd delta(a.linear().transpose() * b.linear());
    return {(a.translation() - b.translation()).norm(), std::abs(delta.angle())};
}

std::string formatted(const char* format, double a, double b = 0.0) {
    char text[200];
    std::snprintf(text, sizeof text, format, a, b);
    return text;
}

bool finitePose(const Eigen::Isometry3d& pose) {
    return pose.matrix().allFinite();
}

}  // namespace

JacoJoints canonicalJoints(const JacoJoints& joints) {
    return canonical(joints);
}

const std::array<JacoJointLimit, 6>& jacoJointLimits() {
    return kLimits;
}

JacoJoints homePose() {
    // The arm's Home position as a j2n6s300 reports it (rad; 275.3, 167.6, 57.4, 240.8, 82.8,
    // 75.8 deg): the HOME vector of several public Jaco 2 control projects built on kinova-ros
    // (kinova-ros's own Gazebo demo uses a rounded 0, 2.9, 1.3, 4.2, 1.4, 0).
    return canonical({{4.8046852, 2.92482, 1.002, 4.2031852, 1.4458, 1.3233}});
}

bool withinLimits(const JacoJoints& joints, std::string* why) {
    for (int i = 0; i < kJoints; ++i) {
        const double q = joints.q[i];
        std::string problem;
        if (!std::isfinite(q)) {
            problem = "joint " + std::to_string(i + 1) + " is not a finite number";
        } else if (!kLimits[i].continuous) {
            const double w = wrapTwoPi(q);
            if (w < kLimits[i].lowerRad || w > kLimits[i].upperRad) {
                problem = "joint " + std::to_string(i + 1) +
                          formatted(" at %.1f deg is out of its limits", w / kDeg) +
                          formatted(" %.0f-%.0f deg", kLimits[i].lowerRad / kDeg,
                                    kLimits[i].upperRad / kDeg);
            }
        }
        if (!problem.empty()) {
            if (why) *why = problem;
            return false;
        }
    }
    return true;
}

IkTolerance ikToleranceFrom(const ParameterSet& params) {
    return {params.get(param::arm_ik_position_tolerance_m),
            params.get(param::arm_ik_rotation_tolerance_rad)};
}

struct JacoKinematics::Solvers {
    KDL::Chain chain;
    std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
    std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
};

JacoKinematics::JacoKinematics(IkTolerance tolerance)
    : tolerance_(tolerance), solvers_(std::make_unique<Solvers>()) {
    for (const DhRow& row : dhRows()) {
        solvers_->chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                                KDL::Frame::DH(row.a, row.alpha, row.d, 0.0)));
    }
    solvers_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(solvers_->chain);
    // Rotation weighted by 0.1 m/rad, about the hand's size, so that neither error dominates; the
    // solver's own stop is far below the tolerance, which is checked on FK afterwards.
    Eigen::Matrix<double, 6, 1> weights;
    weights << 1, 1, 1, 0.1, 0.1, 0.1;
    solvers_->ik =
        std::make_unique<KDL::ChainIkSolverPos_LMA>(solvers_->chain, weights, 1e-8, 300, 1e-15);
}

JacoKinematics::~JacoKinematics() = default;
JacoKinematics::JacoKinematics(JacoKinematics&&) noexcept = default;
JacoKinematics& JacoKinematics::operator=(JacoKinematics&&) noexcept = default;

Eigen::Isometry3d JacoKinematics::forwardKinematics(const JacoJoints& joints) const {
    KDL::Frame frame;
    solvers_->fk->JntToCart(toDh(joints), frame);
    return fromKdl(frame);
}

std::array<Eigen::Isometry3d, 7> JacoKinematics::jointFrames(const JacoJoints& joints) const {
    std::vector<KDL::Frame> segments(kJoints);
    solvers_->fk->JntToCart(toDh(joints), segments);
    std::array<Eigen::Isometry3d, 7> frames;
    frames[0] = Eigen::Isometry3d::Identity();
    for (int i = 0; i < kJoints; ++i) frames[i + 1] = fromKdl(segments[i]);
    return frames;
}

double JacoKinematics::reachM() {
    // Triangle inequality over the physical segments from the shoulder: upper arm, forearm with
    // the elbow offset, the two wrist segments and the hand.
    return kD2 + std::hypot(kD3, kE2) + kD4 + kD5 + kD6;
}

Eigen::Vector3d JacoKinematics::shoulder() {
    return {0.0, 0.0, kD1};
}

IkResult JacoKinematics::inverseKinematics(const Eigen::Isometry3d& target,
                                           const JacoJoints& seed) const {
    IkResult result;
    result.joints = seed;
    result.positionErrorM = std::numeric_limits<double>::infinity();
    result.rotationErrorRad = std::numeric_limits<double>::infinity();
    if (!finitePose(target)) {
        result.failure = IkFailure::InvalidTarget;
        result.status = "invalid target: the pose has a value that is not a finite number";
        return result;
    }
    const Eigen::Matrix3d r = target.linear();
    if (!(r.transpose() * r).isIdentity(1e-6) || r.determinant() < 0) {
        result.failure = IkFailure::InvalidTarget;
        result.status = "invalid target: its rotation is not a proper orthonormal matrix";
        return result;
    }
    const double distance = (target.translation() - shoulder()).norm();
    if (distance > reachM()) {
        result.status =
            formatted("unreachable: the target is %.2f m from the shoulder, the arm reaches %.2f m",
                      distance, reachM());
        return result;
    }

    const bool seedUsable =
        std::all_of(seed.q.begin(), seed.q.end(), [](double q) { return std::isfinite(q); });
    std::mt19937 rng(kSeedRng);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const KDL::Frame goal = toKdl(target);
    std::string closestLimitProblem;
    for (int attempt = 0; attempt < kSeeds; ++attempt) {
        JacoJoints start = attempt == 0 && seedUsable ? seed : homePose();
        if (attempt >= 2) {
            for (int i = 0; i < kJoints; ++i) {
                const double lo = kLimits[i].continuous ? -kPi : kLimits[i].lowerRad;
                const double hi = kLimits[i].continuous ? kPi : kLimits[i].upperRad;
                start.q[i] = lo + (hi - lo) * unit(rng);
            }
        }
        KDL::JntArray theta(kJoints);
        solvers_->ik->CartToJnt(toDh(start), goal, theta);
        const JacoJoints joints = fromDh(theta);
        const auto [positionError, rotationError] = poseError(forwardKinematics(joints), target);
        const bool close =
            positionError <= tolerance_.positionM && rotationError <= tolerance_.rotationRad;
        std::string limitProblem;
        const bool allowed = withinLimits(joints, &limitProblem);
        if (close && allowed) {
            result.ok = true;
            result.failure = IkFailure::None;
            result.joints = joints;
            result.positionErrorM = positionError;
            result.rotationErrorRad = rotationError;
            result.status = formatted("reached: position error %.3f mm, rotation error %.3f deg",
                                      positionError * 1000.0, rotationError / kDeg);
            return result;
        }
        if (close) {
            closestLimitProblem = limitProblem;
        } else if (allowed && positionError < result.positionErrorM) {
            result.joints = joints;
            result.positionErrorM = positionError;
            result.rotationErrorRad = rotationError;
        }
    }
    if (!closestLimitProblem.empty()) {
        result.failure = IkFailure::JointLimits;
        result.status = "unreachable within the joint limits: in the last solution found, " +
                        closestLimitProblem;
    } else if (std::isfinite(result.positionErrorM)) {
        result.status = "unreachable: no solution from " + std::to_string(kSeeds) + " seeds" +
                        formatted("; the closest is %.1f mm and %.1f deg off",
                                  result.positionErrorM * 1000.0, result.rotationErrorRad / kDeg);
    } else {
        result.status = "unreachable: no solution within the joint limits from " +
                        std::to_string(kSeeds) + " seeds";
    }
    return result;
}

}  // namespace lasergrasp::core
