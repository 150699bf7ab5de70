#include "arm/ArmPath.h"

#include "params/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lasergrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string degrees(double rad) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f deg", rad / kDeg);
    return text;
}

}  // namespace

std::array<double, 6> jointDelta(const JacoJoints& from, const JacoJoints& to) {
    const JacoJoints a = canonicalJoints(from);
    const JacoJoints b = canonicalJoints(to);
    std::array<double, 6> delta{};
    for (int i = 0; i < 6; ++i) {
        const double direct = b.q[i] - a.q[i];
        delta[i] = jacoJointLimits()[i].continuous ? std::remainder(direct, 2 * kPi) : direct;
    }
    return delta;
}

JacoJoints jointsAlong(const JacoJoints& from, const std::array<double, 6>& delta, double s) {
    const JacoJoints start = canonicalJoints(from);
    JacoJoints out;
    for (int i = 0; i < 6; ++i) out.q[i] = start.q[i] + s * delta[i];
    return canonicalJoints(out);
}

bool jointPathWithinLimits(const JacoJoints& from, const std::array<double, 6>& delta,
                           std::string* why) {
    const JacoJoints start = canonicalJoints(from);
    for (int i = 0; i < 6; ++i) {
        const JacoJointLimit& limit = jacoJointLimits()[i];
        if (limit.continuous) continue;
        // The path is linear in the joint's angle, so its ends bound it; the end is not wrapped,
        // because a limited joint cannot turn through the gap between its limits.
        const double end = start.q[i] + delta[i];
        const auto inside = [&](double q) { return q >= limit.lowerRad && q <= limit.upperRad; };
        if (!(std::isfinite(end) && inside(start.q[i]) && inside(end))) {
            if (why) {
                *why = "joint " + std::to_string(i + 1) + " would leave its limits " +
                       std::to_string(int(std::lround(limit.lowerRad / kDeg))) + "-" +
                       std::to_string(int(std::lround(limit.upperRad / kDeg))) + " deg (from " +
                       degrees(start.q[i]) + " by " + degrees(delta[i]) + ")";
            }
            return false;
        }
    }
    return true;
}

double jointMotionSeconds(const std::array<double, 6>& delta, double speedFraction) {
    double seconds = 0.0;
    for (int i = 0; i < 6; ++i) {
        seconds = std::max(
            seconds, std::abs(delta[i]) / (jacoJointLimits()[i].maxSpeedRadPerS * speedFraction));
    }
    return seconds;
}

namespace {

/// The largest change of any joint's velocity between two legs.
double largestChange(const std::array<double, 6>& from, const std::array<double, 6>& to) {
    double largest = 0.0;
    for (int i = 0; i < 6; ++i) largest = std::max(largest, std::abs(to[i] - from[i]));
    return largest;
}

}  // namespace

JointTrajectory::JointTrajectory(std::vector<JacoJoints> via, const std::vector<double>& legS,
                                 double maxAccelRadPerS2) {
    for (JacoJoints& q : via) q = canonicalJoints(q);
    // Legs of no duration go nowhere: their via points are dropped.
    via_.push_back(via.at(0));
    std::vector<double> legs;
    for (std::size_t k = 0; k + 1 < via.size(); ++k) {
        if (!(legS.at(k) > 0.0)) continue;
        std::array<double, 6> v = jointDelta(via_.back(), via[k + 1]);
        for (double& x : v) x /= legS[k];
        velocity_.push_back(v);
        legs.push_back(legS[k]);
        via_.push_back(via[k + 1]);
    }
    // The velocity change at each via point, at rest before the first and after the last.
    const std::array<double, 6> rest{};
    for (std::size_t j = 0; j < via_.size(); ++j) {
        const std::array<double, 6>& before = j == 0 ? rest : velocity_[j - 1];
        const std::array<double, 6>& after = j == legs.size() ? rest : velocity_[j];
        blendS_.push_back(largestChange(before, after) / maxAccelRadPerS2);
    }
    // Slowing by s scales the blends by s and the legs by 1 / s.
    for (std::size_t k = 0; k < legs.size(); ++k) {
        const double blends = 0.5 * (blendS_[k] + blendS_[k + 1]);
        if (blends > legs[k]) speedScale_ = std::min(speedScale_, std::sqrt(legs[k] / blends));
    }
    for (double& b : blendS_) b *= speedScale_;
    for (auto& v : velocity_) {
        for (double& x : v) x *= speedScale_;
    }
    viaS_.push_back(0.5 * blendS_.front());
    for (double leg : legs) viaS_.push_back(viaS_.back() + leg / speedScale_);
    durationS_ = viaS_.back() + 0.5 * blendS_.back();
}

JacoJoints JointTrajectory::at(double t) const {
    if (t <= 0.0) return via_.front();
    if (t >= durationS_) return via_.back();
    const std::array<double, 6> rest{};
    for (std::size_t j = 0; j < via_.size(); ++j) {
        const double since = t - viaS_[j];
        const std::array<double, 6>& before = j == 0 ? rest : velocity_[j - 1];
        std::array<double, 6> offset{};
        if (std::abs(since) <= 0.5 * blendS_[j] && blendS_[j] > 0.0) {
            // In the blend: the velocity goes from `before` to `after` at a constant rate.
            const std::array<double, 6>& after = j + 1 == via_.size() ? rest : velocity_[j];
            const double into = since + 0.5 * blendS_[j];
            for (int i = 0; i < 6; ++i) {
                offset[i] =
                    before[i] * since + 0.5 * (after[i] - before[i]) / blendS_[j] * into * into;
            }
            return jointsAlong(via_[j], offset, 1.0);
        }
        if (j + 1 < via_.size() && since >= 0.0 && t <= viaS_[j + 1] - 0.5 * blendS_[j + 1]) {
            for (int i = 0; i < 6; ++i) offset[i] = velocity_[j][i] * since;
            return jointsAlong(via_[j], offset, 1.0);
        }
    }
    return via_.back();
}

LinearPathOptions linearPathOptionsFrom(const ParameterSet& params) {
    return {params.get(param::arm_linear_step_m), params.get(param::arm_linear_step_deg) * kDeg,
            params.get(param::arm_linear_max_joint_step_deg) * kDeg};
}

LinearPath planLinearPath(const JacoKinematics& kinematics, const JacoJoints& start,
                          const Eigen::Isometry3d& target, const LinearPathOptions& options) {
    LinearPath path;
    if (!target.matrix().allFinite()) {
        path.reason = "the target is not a finite pose";
        return path;
    }
    const Eigen::Isometry3d from = kinematics.forwardKinematics(start);
    if (!from.matrix().allFinite()) {
        path.reason = "the start joints are not finite";
        return path;
    }
    const Eigen::Quaterniond q0(from.linear()), q1(target.linear());
    path.lengthM = (target.translation() - from.translation()).norm();
    path.turnRad = q0.angularDistance(q1);
    const int steps = std::max({1, int(std::ceil(path.lengthM / options.stepM)),
                                int(std::ceil(path.turnRad / options.stepRad))});
    path.poses.push_back(from);
    path.joints.push_back(canonicalJoints(start));
    for (int k = 1; k <= steps; ++k) {
        const double s = double(k) / steps;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = q0.slerp(s, q1).toRotationMatrix();
        pose.translation() = (1 - s) * from.translation() + s * target.translation();
        if (k == steps) pose = target;  // exactly the target, not its interpolated round-off
        const IkResult ik = kinematics.inverseKinematics(pose, path.joints.back());
        const std::string where = std::to_string(k) + " of " + std::to_string(steps);
        if (!ik.ok) {
            path.reason = "waypoint " + where + " out of reach: " + ik.status;
            return path;
        }
        const std::array<double, 6> delta = jointDelta(path.joints.back(), ik.joints);
        for (int i = 0; i < 6; ++i) {
            if (std::abs(delta[i]) > options.maxJointStepRad) {
                path.reason = "joint " + std::to_string(i + 1) + " would jump " +
                              degrees(std::abs(delta[i])) + " between waypoints " +
                              std::to_string(k - 1) + " and " + std::to_string(k) + " (limit " +
                              degrees(options.maxJointStepRad) + ")";
                return path;
            }
        }
        std::string why;
        if (!jointPathWithinLimits(path.joints.back(), delta, &why)) {
            path.reason = "waypoint " + where + ": " + why;
            return path;
        }
        path.poses.push_back(pose);
        path.joints.push_back(ik.joints);
    }
    path.ok = true;
    return path;
}

}  // namespace lasergrasp::core
