#pragma once

#include "arm/ArmState.h"
#include "common/Mesh.h"

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lasergrasp::core {

class ParameterSet;

/// The drawable, collidable links of the j2n6s300, from the base to the fingertips. Finger 0 is
/// the thumb (kinova-ros's finger 1), fingers 1 and 2 are kinova-ros's fingers 2 and 3.
enum class ArmLink {
    Base,
    Shoulder,
    Arm,
    Forearm,
    Wrist1,
    Wrist2,
    Hand,
    Proximal0,
    Proximal1,
    Proximal2,
    Distal0,
    Distal1,
    Distal2,
};

/// How many ArmLink values there are.
constexpr int kArmLinkCount = 13;

/// Every link, in ArmLink order (for range-for loops).
const std::array<ArmLink, kArmLinkCount>& allArmLinks();

/// A short stable name: "base", "shoulder", "arm", "forearm", "wrist 1", "wrist 2", "hand",
/// "finger 0 proximal", ..., "finger 2 distal".
const char* armLinkName(ArmLink link);

/// The proximal or distal link of finger 0, 1 or 2.
ArmLink proximalLink(int finger);
ArmLink distalLink(int finger);

/// Every point within `radius` of the segment a-b (a sphere when a == b), in a link's frame.
struct Capsule {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double radius = 0.0;
};

/// The contact surface on the inner face of a finger link: the rectangle centre +- halfLength
/// +- halfWidth, in the link's frame; `normal` points out of the finger, toward what it grasps.
struct FingerPad {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Vector3d halfLength = Eigen::Vector3d::Zero();
    Eigen::Vector3d halfWidth = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::UnitY();

    /// A 3 x 3 grid over the rectangle (corners, edge midpoints, centre), in the same frame.
    std::array<Eigen::Vector3d, 9> samplePoints() const;
    /// The point of the rectangle closest to p (same frame).
    Eigen::Vector3d closestPoint(const Eigen::Vector3d& p) const;
};

/// Where every link frame is, in the arm base frame, plus the end effector (JacoKinematics's
/// tool frame). A link's mesh, proxies and pad are given in its link frame.
struct ArmLinkPoses {
    std::array<Eigen::Isometry3d, kArmLinkCount> baseFromLink;
    Eigen::Isometry3d baseFromEndEffector = Eigen::Isometry3d::Identity();

    /// The pose of one link.
    const Eigen::Isometry3d& operator[](ArmLink link) const {
        return baseFromLink[static_cast<int>(link)];
    }
};

/// The proximal finger joint angle (rad) at a closure in [0, 1] (clamped): closure times the
/// xacro's upper limit of 1.51 rad. NaN closes nothing: it is taken as 0.
double fingerJointAngle(double closure);

/// All link poses for an arm state, in the arm base frame: kinova-ros's joint origins chained
/// with the joint angles (Kinova's convention, as JacoJoints). The end effector equals
/// JacoKinematics::forwardKinematics to rounding (tested). Pure Eigen: thread safe.
ArmLinkPoses armLinkPoses(const ArmState& state);

/// The hand and finger link poses (others left at identity) for a hand whose end effector is at
/// `frameFromEndEffector`, in that same frame: for judging a grasp without the arm's joints.
ArmLinkPoses handLinkPoses(const Eigen::Isometry3d& frameFromEndEffector,
                           const FingerClosure& fingers);

/// The collision proxies of a link in its frame: capsules that cover the link (one per link,
/// three for the hand: the wrist end and two along the palm), from the sizes of kinova-ros's
/// meshes, so collisions are the same whether or not the meshes are loaded.
const std::vector<Capsule>& linkProxies(ArmLink link);

/// The pad of a finger link (proximal or distal) in its frame; nullopt for the other links.
std::optional<FingerPad> fingerPad(ArmLink link);

/// The look of the arm: kinova-ros's STL meshes (with the joint rings the xacro adds) when they
/// can be read, else generated shapes (the collision capsules, tessellated). Never throws:
/// status() says what was loaded and why not. Copies share the meshes.
class ArmGeometry {
public:
    /// Reads the meshes from `meshDir` (empty: defaultMeshDir()); generated shapes when that
    /// folder or a file in it is missing or unreadable.
    static ArmGeometry load(const std::string& meshDir);
    /// load() of the folder in arm.mesh_dir.
    static ArmGeometry fromParameters(const ParameterSet& params);
    /// Generated shapes only; `why` becomes the start of status().
    static ArmGeometry generated(const std::string& why);
    /// <shared data>/jaco/kinova-ros/meshes, as the CNN models find ../shared/data.
    static std::string defaultMeshDir();

    /// Whether the kinova-ros meshes were loaded (else generated shapes).
    bool meshesLoaded() const { return meshesLoaded_; }
    /// "loaded 10 kinova-ros meshes from DIR" or why the generated shapes are used.
    const std::string& status() const { return status_; }
    /// The link's mesh in its link frame (metres).
    const Mesh& mesh(ArmLink link) const { return *meshes_[static_cast<int>(link)]; }
    /// The same mesh, shared (for a renderer that keeps it).
    std::shared_ptr<const Mesh> sharedMesh(ArmLink link) const {
        return meshes_[static_cast<int>(link)];
    }

private:
    ArmGeometry() = default;
    std::array<std::shared_ptr<const Mesh>, kArmLinkCount> meshes_;
    bool meshesLoaded_ = false;
    std::string status_;
};

}  // namespace lasergrasp::core
