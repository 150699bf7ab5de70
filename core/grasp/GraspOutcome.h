#pragma once

#include "arm/ArmGeometry.h"
#include "arm/ArmState.h"
#include "grasp/MeshProximity.h"

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace lasergrasp::core {

class ParameterSet;

/// The thresholds of the simulated closing and of the success judgement (grasp.success.*).
struct GraspSuccessParams {
    double contactToleranceM{};    ///< a pad this close to the surface touches it
    double closureStep{};          ///< closure advanced per step while a finger closes
    double minOpposingAngleRad{};  ///< between normals
    double maxCentreOffsetM{};     ///< object centre to the pad-to-pad segment
    double maxPalmPenetrationM{};  ///< of a hand proxy into the object
    double tableMarginM{};         ///< a link proxy lower than table top + this collides
};

/// The thresholds from the parameter table.
GraspSuccessParams graspSuccessParamsFrom(const ParameterSet& params);

/// Where one finger stopped while closing on an object.
struct FingerContact {
    double closure = 0.0;    ///< in [0, 1], where the finger stopped
    bool inContact = false;  ///< a pad touches the object (else it closed fully on nothing)
    ArmLink link = ArmLink::Distal0;  ///< the link whose pad touches (when in contact)
    Eigen::Vector3d pointWorld = Eigen::Vector3d::Zero();    ///< on the object's surface
    Eigen::Vector3d normalWorld = Eigen::Vector3d::UnitZ();  ///< the surface's outward normal
    double gapM = 0.0;  ///< pad to surface at the stop (negative: the pad is inside)
};

/// The three fingers after closing (finger 0 is the thumb).
struct ClosedFingers {
    std::array<FingerContact, 3> fingers;

    /// The closures the fingers stopped at, as an ArmState's fingers.
    FingerClosure closure() const;
};

/// Closes each finger from `start` in steps of params.closureStep until one of its pads
/// (proximal or distal) comes within the contact tolerance of the object's surface, or the finger
/// is fully closed; the step of contact is refined by bisection. The hand is given by its end
/// effector (JacoKinematics's tool frame) in the world; the object by its mesh's proximity tree
/// and pose. The fingers do not collide with each other (the real ones interleave).
ClosedFingers closeFingersOnObject(const Eigen::Isometry3d& worldFromEndEffector,
                                   const FingerClosure& start, const MeshProximity& object,
                                   const Eigen::Isometry3d& worldFromObject,
                                   const GraspSuccessParams& params);

/// Failure reasons of judgeGrasp, short and stable (keys of the grasp-trials JSON).
namespace grasp_reason {
inline constexpr const char* kGrasped = "grasped";
inline constexpr const char* kArmCollidesWithTable = "arm collides with table";
inline constexpr const char* kPalmCollidesWithObject = "palm collides with object";
inline constexpr const char* kClosedOnNothing = "fingers closed on nothing";
inline constexpr const char* kNoThumbContact = "no thumb contact";
inline constexpr const char* kNoOpposingContact = "no opposing contact";
inline constexpr const char* kContactsNotOpposing = "contacts not opposing";
inline constexpr const char* kCentreNotBetweenFingers = "centre not between fingers";
}  // namespace grasp_reason

/// Every failure reason judgeGrasp can give, in the order it checks them.
const std::vector<std::string>& graspFailureReasons();

/// The verdict on a simulated grasp and the figures it rests on.
struct GraspJudgement {
    bool success = false;
    std::string reason;  ///< grasp_reason::kGrasped, or the first failed check
    std::string detail;  ///< the figures behind the reason, for a person
    ClosedFingers closed;
    ArmState closedState;           ///< the input state with the fingers where they stopped
    int opposingFingers = 0;        ///< fingers 1, 2 in contact and opposing the thumb
    double opposingAngleRad = 0.0;  ///< the largest thumb-to-finger normal angle
    double centreAlong = 0.0;       ///< centre's projection on the pad segment (0 thumb, 1 other)
    double centreOffsetM = 0.0;     ///< centre to the pad segment
    double palmPenetrationM = 0.0;  ///< deepest hand proxy in the object
    double lowestLinkZ = 0.0;       ///< lowest point of the moving links' proxies (world)
    ArmLink lowestLink = ArmLink::Hand;
    /// The object in the end-effector frame, so it moves with the hand once grasped
    /// (worldFromObject = worldFromEndEffector * handFromObject).
    Eigen::Isometry3d handFromObject = Eigen::Isometry3d::Identity();
};

/// Closes the fingers of an arm in `state` (arm base at worldFromArmBase) on the object and
/// judges the grasp from the geometry alone, never from the object's kind. Success needs, in this
/// order: (e) no link proxy below tableTopZ + margin (the base and shoulder, whose height the
/// joints do not change, are left out), (d) no hand proxy deeper than the tolerance in the
/// object, (a) the thumb and finger 1 or 2 in contact, (b) their contact normals more than the
/// angle apart, (c) the object's centroid projecting inside the segment between the thumb's
/// contact and the mean of the opposing contacts, within the offset of it.
GraspJudgement judgeGrasp(const ArmState& state, const Eigen::Isometry3d& worldFromArmBase,
                          const MeshProximity& object, const Eigen::Isometry3d& worldFromObject,
                          double tableTopZ, const GraspSuccessParams& params);

}  // namespace lasergrasp::core
