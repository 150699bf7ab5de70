#include "arm/SafetyEnvelope.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "arm/ArmGeometry.h"
#include "arm/ArmPath.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

namespace {

std::string centimetres(double m) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f cm", m * 100.0);
    return text;
}

/// How far a sphere reaches out of the box (0 when inside it).
double beyondBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& centre, double radius) {
    const Eigen::Vector3d low = box.min() - (centre.array() - radius).matrix();
    const Eigen::Vector3d high = (centre.array() + radius).matrix() - box.max();
    return std::max(0.0, low.cwiseMax(high).maxCoeff());
}

/// How deep a sphere reaches into the box (0 when clear of it).
double intoBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& centre, double radius) {
    return std::max(0.0, radius - box.exteriorDistance(centre));
}

/// Points along a capsule's axis at most half its radius apart, so that the spheres at them cover
/// it to within a few per cent of its radius: the per-sphere tests above then stand for the whole
/// capsule (Eigen has box-point distances, not box-segment ones).
std::vector<Eigen::Vector3d> axisPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        double radius) {
    const double length = (b - a).norm();
    const int steps = std::max(1, int(std::ceil(length / std::max(radius * 0.5, 1e-3))));
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k <= steps; ++k) points.push_back(a + (b - a) * (double(k) / steps));
    return points;
}

bool isHandOrFinger(ArmLink link) {
    return link != ArmLink::Base && link != ArmLink::Shoulder && link != ArmLink::Arm &&
           link != ArmLink::Forearm && link != ArmLink::Wrist1;
}

Eigen::AlignedBox3d boxFrom(const ParameterSet& params, const ParameterKey<double>& minX,
                            const ParameterKey<double>& maxX, const ParameterKey<double>& minY,
                            const ParameterKey<double>& maxY, const ParameterKey<double>& minZ,
                            const ParameterKey<double>& maxZ) {
    return Eigen::AlignedBox3d(
        Eigen::Vector3d(params.get(minX), params.get(minY), params.get(minZ)),
        Eigen::Vector3d(params.get(maxX), params.get(maxY), params.get(maxZ)));
}

}  // namespace

SafetyEnvelopeOptions safetyEnvelopeOptionsFrom(const ParameterSet& params) {
    SafetyEnvelopeOptions o;
    o.workspace =
        boxFrom(params, param::arm_envelope_workspace_min_x, param::arm_envelope_workspace_max_x,
                param::arm_envelope_workspace_min_y, param::arm_envelope_workspace_max_y,
                param::arm_envelope_workspace_min_z, param::arm_envelope_workspace_max_z);
    o.userKeepOut = params.get(param::arm_envelope_user_keep_out);
    o.user = boxFrom(params, param::arm_envelope_user_min_x, param::arm_envelope_user_max_x,
                     param::arm_envelope_user_min_y, param::arm_envelope_user_max_y,
                     param::arm_envelope_user_min_z, param::arm_envelope_user_max_z);
    o.tableMarginM = params.get(param::arm_envelope_table_margin_m);
    o.nearUserM = params.get(param::arm_envelope_near_user_m);
    o.nearUserSpeed = params.get(param::arm_envelope_near_user_speed);
    o.sampleStepRad = params.get(param::arm_envelope_sample_step_deg) * M_PI / 180.0;
    return o;
}

SafetyEnvelope::SafetyEnvelope(SafetyEnvelopeOptions options) : options_(options) {
    if (options_.workspace.isEmpty() || (options_.userKeepOut && options_.user.isEmpty())) {
        throw std::invalid_argument("safety envelope: a box has a minimum above its maximum");
    }
    if (!(options_.sampleStepRad > 0.0) || !(options_.nearUserSpeed > 0.0)) {
        throw std::invalid_argument("safety envelope: sample step and near-user speed must be > 0");
    }
}

std::string SafetyEnvelope::problem(const ArmState& state, bool* nearUser) const {
    std::string why;
    if (!withinLimits(state.joints, &why)) return "out of joint limits: " + why;
    const ArmLinkPoses poses = armLinkPoses(state);
    for (ArmLink link : allArmLinks()) {
        if (link == ArmLink::Base) continue;  // bolted to the wheelchair: it never moves
        const Eigen::Isometry3d& baseFromLink = poses[link];
        for (const Capsule& c : linkProxies(link)) {
            for (const Eigen::Vector3d& p :
                 axisPoints(baseFromLink * c.a, baseFromLink * c.b, c.radius)) {
                if (const double out = beyondBox(options_.workspace, p, c.radius); out > 0.0) {
                    return std::string("the ") + armLinkName(link) +
                           " would leave the workspace box (by " + centimetres(out) + ")";
                }
                if (const double in = intoBox(options_.user, p, c.radius);
                    options_.userKeepOut && in > 0.0) {
                    return std::string("the ") + armLinkName(link) +
                           " would enter the user's keep-out box (by " + centimetres(in) + ")";
                }
                if (!table_ || !isHandOrFinger(link)) continue;
                const double low = table_->head<3>().dot(p) + (*table_)[3] - c.radius;
                if (low < options_.tableMarginM) {
                    return std::string("the ") + armLinkName(link) + " would be " +
                           centimetres(options_.tableMarginM - low) +
                           " below the table top plus its margin";
                }
            }
        }
    }
    if (obstacles_) {
        if (std::string hit = obstacles_->problem(state); !hit.empty()) return hit;
    }
    if (nearUser) {
        *nearUser = options_.userKeepOut &&
                    options_.user.exteriorDistance(poses.baseFromEndEffector.translation()) <
                        options_.nearUserM;
    }
    return {};
}

EnvelopeCheck SafetyEnvelope::checkPath(const std::vector<JacoJoints>& waypoints,
                                        const FingerClosure& fingers) const {
    EnvelopeCheck check;
    bool slow = false;
    const auto checkOne = [&](const JacoJoints& joints, const std::string& where) {
        bool near = false;
        if (std::string why = problem(ArmState{joints, fingers}, &near); !why.empty()) {
            check.reason = where + ": " + why;
            return false;
        }
        slow = slow || near;
        return true;
    };
    // The waypoints first: a target outside the envelope is refused for itself, not for the
    // first sample on the way to it.
    const std::string of = " of " + std::to_string(waypoints.size());
    const auto name = [&](std::size_t k) {
        return k + 1 == waypoints.size() ? std::string("the target")
                                         : "waypoint " + std::to_string(k + 1) + of;
    };
    for (std::size_t k = 0; k < waypoints.size(); ++k) {
        if (!checkOne(waypoints[k], name(k))) return check;
    }
    for (std::size_t k = 1; k < waypoints.size(); ++k) {
        const std::array<double, 6> delta = jointDelta(waypoints[k - 1], waypoints[k]);
        double largest = 0.0;
        for (double d : delta) largest = std::max(largest, std::abs(d));
        const int steps = int(std::ceil(largest / options_.sampleStepRad));
        const std::string where = "on the way to " + name(k);
        for (int s = 1; s < steps; ++s) {
            if (!checkOne(jointsAlong(waypoints[k - 1], delta, double(s) / steps), where)) {
                return check;
            }
        }
    }
    check.ok = true;
    check.speedFactor = slow ? options_.nearUserSpeed : 1.0;
    return check;
}

}  // namespace lasergrasp::core
