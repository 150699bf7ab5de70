#include "grasp/GraspOutcome.h"

#include "params/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lasergrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kBisections = 8;  // refines the closure at contact to step / 256
// Object vertices farther than this from a finger's joint cannot reach its pads: the proximal
// link (4.4 cm) and the distal one (4.4 cm) with the pad's width and a margin.
constexpr double kFingerReachM = 0.12;

/// A pad rectangle carried into another frame.
FingerPad movedPad(const FingerPad& pad, const Eigen::Isometry3d& frameFromLink) {
    FingerPad moved;
    moved.centre = frameFromLink * pad.centre;
    moved.halfLength = frameFromLink.linear() * pad.halfLength;
    moved.halfWidth = frameFromLink.linear() * pad.halfWidth;
    moved.normal = frameFromLink.linear() * pad.normal;
    return moved;
}

/// The closest approach of one finger's pads to the object, in the object frame.
struct PadTouch {
    double gap = std::numeric_limits<double>::infinity();
    Eigen::Vector3d padPoint = Eigen::Vector3d::Zero();
    ArmLink link = ArmLink::Distal0;
};

/// Measures the gap of finger `finger` at `closure` both ways: the pad's sample points against
/// the surface (signed, so a pad inside the object counts) and the object's vertices near the
/// finger against the pad rectangle (a fork's 3 mm edge can pass between sample points).
PadTouch fingerGap(int finger, double closure, const Eigen::Isometry3d& objectFromEndEffector,
                   const MeshProximity& object, const std::vector<Eigen::Vector3d>& nearVertices,
                   double tolerance) {
    FingerClosure fingers;
    fingers.value[finger] = closure;
    const ArmLinkPoses poses = handLinkPoses(objectFromEndEffector, fingers);
    PadTouch best;
    for (ArmLink link : {proximalLink(finger), distalLink(finger)}) {
        const FingerPad pad = movedPad(*fingerPad(link), poses[link]);
        for (const Eigen::Vector3d& s : pad.samplePoints()) {
            const double d = object.nearest(s).signedDistance;
            if (d < best.gap) best = {d, s, link};
        }
        for (const Eigen::Vector3d& v : nearVertices) {
            if ((v - pad.centre).dot(pad.normal) < -tolerance) continue;  // behind the pad
            const Eigen::Vector3d q = pad.closestPoint(v);
            const double d = (v - q).norm();
            if (d < best.gap) best = {d, q, link};
        }
    }
    return best;
}

std::string formatted(const char* format, double a, double b = 0.0, double c = 0.0) {
    char text[240];
    std::snprintf(text, sizeof text, format, a, b, c);
    return text;
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

}  // namespace

GraspSuccessParams graspSuccessParamsFrom(const ParameterSet& params) {
    GraspSuccessParams p;
    p.contactToleranceM = params.get(param::grasp_success_contact_tolerance_m);
    p.closureStep = params.get(param::grasp_success_closure_step);
    p.minOpposingAngleRad = params.get(param::grasp_success_opposing_angle_deg) * kDeg;
    p.maxCentreOffsetM = params.get(param::grasp_success_centre_offset_m);
    p.maxPalmPenetrationM = params.get(param::grasp_success_palm_penetration_m);
    p.tableMarginM = params.get(param::grasp_success_table_margin_m);
    return p;
}

FingerClosure ClosedFingers::closure() const {
    FingerClosure c;
    for (int f = 0; f < 3; ++f) c.value[f] = fingers[f].closure;
    return c;
}

ClosedFingers closeFingersOnObject(const Eigen::Isometry3d& worldFromEndEffector,
                                   const FingerClosure& start, const MeshProximity& object,
                                   const Eigen::Isometry3d& worldFromObject,
                                   const GraspSuccessParams& params) {
    const Eigen::Isometry3d objectFromEndEffector =
        worldFromObject.inverse() * worldFromEndEffector;
    const double tolerance = params.contactToleranceM;
    const double step = std::clamp(params.closureStep, 1e-4, 1.0);
    const ArmLinkPoses open = handLinkPoses(objectFromEndEffector, FingerClosure{});
    ClosedFingers result;
    for (int f = 0; f < 3; ++f) {
        const Eigen::Vector3d joint = open[proximalLink(f)].translation();
        std::vector<Eigen::Vector3d> near;
        for (const Eigen::Vector3f& v : object.mesh().vertices) {
            if ((v.cast<double>() - joint).norm() < kFingerReachM) near.push_back(v.cast<double>());
        }
        const auto gapAt = [&](double c) {
            return fingerGap(f, c, objectFromEndEffector, object, near, tolerance);
        };
        double free = std::isfinite(start.value[f]) ? std::clamp(start.value[f], 0.0, 1.0) : 0.0;
        PadTouch touch = gapAt(free);
        double closure = free;
        bool contact = touch.gap <= tolerance;
        while (!contact && free < 1.0) {
            closure = std::min(1.0, free + step);
            touch = gapAt(closure);
            contact = touch.gap <= tolerance;
            if (!contact) free = closure;
        }
        if (contact && closure > free) {
            for (int i = 0; i < kBisections; ++i) {
                const double middle = 0.5 * (free + closure);
                const PadTouch t = gapAt(middle);
                if (t.gap <= tolerance) {
                    closure = middle;
                    touch = t;
                } else {
                    free = middle;
                }
            }
        }
        FingerContact& out = result.fingers[f];
        out.closure = contact ? closure : 1.0;
        out.inContact = contact;
        out.link = touch.link;
        out.gapM = touch.gap;
        if (contact) {
            // The surface point nearest the touching pad point, and the face there that looks
            // at the pad (an edge's side, not its top, when a pad meets it from the side).
            const MeshProximity::Nearest n = object.nearest(touch.padPoint);
            out.pointWorld = worldFromObject * n.point;
            out.normalWorld = worldFromObject.linear() * n.normal;
        }
    }
    return result;
}

const std::vector<std::string>& graspFailureReasons() {
    static const std::vector<std::string> reasons = {
        grasp_reason::kArmCollidesWithTable,   grasp_reason::kPalmCollidesWithObject,
        grasp_reason::kClosedOnNothing,        grasp_reason::kNoThumbContact,
        grasp_reason::kNoOpposingContact,      grasp_reason::kContactsNotOpposing,
        grasp_reason::kCentreNotBetweenFingers};
    return reasons;
}

GraspJudgement judgeGrasp(const ArmState& state, const Eigen::Isometry3d& worldFromArmBase,
                          const MeshProximity& object, const Eigen::Isometry3d& worldFromObject,
                          double tableTopZ, const GraspSuccessParams& params) {
    GraspJudgement j;
    const Eigen::Isometry3d worldFromEndEffector =
        worldFromArmBase * armLinkPoses(state).baseFromEndEffector;
    j.closed =
        closeFingersOnObject(worldFromEndEffector, state.fingers, object, worldFromObject, params);
    j.closedState = state;
    j.closedState.fingers = j.closed.closure();
    j.handFromObject = worldFromEndEffector.inverse() * worldFromObject;
    const ArmLinkPoses poses = armLinkPoses(j.closedState);
    const auto fail = [&](const char* reason, std::string detail) {
        j.reason = reason;
        j.detail = std::move(detail);
        return j;
    };

    // (e) The table. The base and the shoulder turn about the vertical joint 1 only: their
    // height is the mount's, not the grasp's.
    j.lowestLinkZ = std::numeric_limits<double>::infinity();
    for (ArmLink link : allArmLinks()) {
        if (link == ArmLink::Base || link == ArmLink::Shoulder) continue;
        const Eigen::Isometry3d worldFromLink = worldFromArmBase * poses[link];
        for (const Capsule& c : linkProxies(link)) {
            const double z =
                std::min((worldFromLink * c.a).z(), (worldFromLink * c.b).z()) - c.radius;
            if (z < j.lowestLinkZ) {
                j.lowestLinkZ = z;
                j.lowestLink = link;
            }
        }
    }
    if (j.lowestLinkZ < tableTopZ + params.tableMarginM) {
        return fail(grasp_reason::kArmCollidesWithTable,
                    std::string(armLinkName(j.lowestLink)) +
                        formatted(" reaches z = %.4f m, below the table top %.4f m + %.4f m",
                                  j.lowestLinkZ, tableTopZ, params.tableMarginM));
    }

    // (d) The hand in the object: its capsules' axes sampled at a quarter radius, whose
    // distance to the surface is then within 1 % of the radius of the capsule's.
    const Eigen::Isometry3d objectFromHand =
        worldFromObject.inverse() * worldFromArmBase * poses[ArmLink::Hand];
    for (const Capsule& c : linkProxies(ArmLink::Hand)) {
        const int samples = 1 + static_cast<int>(std::ceil((c.b - c.a).norm() / (0.25 * c.radius)));
        for (int i = 0; i <= samples; ++i) {
            const Eigen::Vector3d p = objectFromHand * (c.a + (c.b - c.a) * i / samples);
            j.palmPenetrationM =
                std::max(j.palmPenetrationM, c.radius - object.nearest(p).signedDistance);
        }
    }
    if (j.palmPenetrationM > params.maxPalmPenetrationM) {
        return fail(grasp_reason::kPalmCollidesWithObject,
                    formatted("the hand is %.4f m inside the object (tolerance %.4f m)",
                              j.palmPenetrationM, params.maxPalmPenetrationM));
    }

    // (a) Contacts.
    const auto& f = j.closed.fingers;
    if (!f[0].inContact && !f[1].inContact && !f[2].inContact) {
        return fail(grasp_reason::kClosedOnNothing, "all three fingers closed fully");
    }
    if (!f[0].inContact) {
        return fail(grasp_reason::kNoThumbContact, "the thumb closed fully without a touch");
    }
    if (!f[1].inContact && !f[2].inContact) {
        return fail(grasp_reason::kNoOpposingContact, "fingers 1 and 2 closed without a touch");
    }

    // (b) Opposition of the surface normals.
    Eigen::Vector3d opposite = Eigen::Vector3d::Zero();
    for (int k = 1; k <= 2; ++k) {
        if (!f[k].inContact) continue;
        const double angle = angleBetween(f[0].normalWorld, f[k].normalWorld);
        j.opposingAngleRad = std::max(j.opposingAngleRad, angle);
        if (angle > params.minOpposingAngleRad) {
            ++j.opposingFingers;
            opposite += f[k].pointWorld;
        }
    }
    if (j.opposingFingers == 0) {
        return fail(grasp_reason::kContactsNotOpposing,
                    formatted("the contact normals are at most %.1f deg apart (need %.1f deg)",
                              j.opposingAngleRad / kDeg, params.minOpposingAngleRad / kDeg));
    }

    // (c) The centre between the pads.
    opposite /= j.opposingFingers;
    const Eigen::Vector3d centre = worldFromObject * object.centroid();
    const Eigen::Vector3d segment = opposite - f[0].pointWorld;
    const double lengthSq = segment.squaredNorm();
    j.centreAlong = lengthSq > 1e-12 ? (centre - f[0].pointWorld).dot(segment) / lengthSq : 0.5;
    j.centreOffsetM = (centre - (f[0].pointWorld + j.centreAlong * segment)).norm();
    if (j.centreAlong < 0.0 || j.centreAlong > 1.0 || j.centreOffsetM > params.maxCentreOffsetM) {
        return fail(grasp_reason::kCentreNotBetweenFingers,
                    formatted("the centre projects at %.2f of the pad segment (0-1), %.4f m off "
                              "it (at most %.4f m)",
                              j.centreAlong, j.centreOffsetM, params.maxCentreOffsetM));
    }
    j.success = true;
    j.reason = grasp_reason::kGrasped;
    j.detail = formatted(
        "%d opposing finger(s), normals %.1f deg apart, centre %.4f m off the "
        "pad segment",
        j.opposingFingers, j.opposingAngleRad / kDeg, j.centreOffsetM);
    return j;
}

}  // namespace lasergrasp::core
