#include "arm/ObstacleMap.h"

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <cstdio>

#include "arm/ArmGeometry.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

namespace {

/// The distance from p to the segment a-b.
double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
}

/// Whether p lies within `padding` of one of the arm's link proxies.
bool onTheArm(const Eigen::Vector3d& p, const ArmLinkPoses& arm, double padding) {
    for (ArmLink link : allArmLinks()) {
        for (const Capsule& c : linkProxies(link)) {
            if (distanceToSegment(p, arm[link] * c.a, arm[link] * c.b) <= c.radius + padding) {
                return true;
            }
        }
    }
    return false;
}

/// A capsule of the base frame as an FCL object: FCL's capsule is centred on its origin along
/// its z, so it is turned onto the segment and moved to its middle.
fcl::CollisionObjectd capsuleObject(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    double radius) {
    const Eigen::Vector3d axis = b - a;
    const double length = axis.norm();
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = 0.5 * (a + b);
    if (length < 1e-9) return fcl::CollisionObjectd(std::make_shared<fcl::Sphered>(radius), pose);
    pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
                        .toRotationMatrix();
    return fcl::CollisionObjectd(std::make_shared<fcl::Capsuled>(radius, length), pose);
}

std::string pointText(const Eigen::Vector3d& p) {
    char text[64];
    std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f) m", p.x(), p.y(), p.z());
    return text;
}

}  // namespace

ObstacleMapOptions obstacleMapOptionsFrom(const ParameterSet& params) {
    ObstacleMapOptions o;
    o.enabled = params.get(param::arm_collision_enabled);
    o.voxelM = params.get(param::arm_collision_voxel_m);
    o.marginM = params.get(param::arm_collision_margin_m);
    o.selfPaddingM = params.get(param::arm_collision_self_padding_m);
    o.tableBandM = params.get(param::arm_collision_table_band_m);
    return o;
}

/// The occupied voxels as FCL sees them.
struct ObstacleMap::Octree {
    std::shared_ptr<octomap::OcTree> voxels;
    std::unique_ptr<fcl::CollisionObjectd> object;
};

ObstacleMap::ObstacleMap(const std::vector<Eigen::Vector3d>& points,
                         const ObstacleMapOptions& options, const std::optional<ArmState>& armNow,
                         const std::optional<Eigen::Vector4d>& tableInBase)
    : octree_(std::make_unique<Octree>()), marginM_(options.marginM) {
    octree_->voxels = std::make_shared<octomap::OcTree>(options.voxelM);
    const std::optional<ArmLinkPoses> arm =
        armNow ? std::optional<ArmLinkPoses>(armLinkPoses(*armNow)) : std::nullopt;
    for (const Eigen::Vector3d& p : points) {
        if (!p.allFinite()) continue;
        const bool table =
            tableInBase && tableInBase->head<3>().dot(p) + (*tableInBase)[3] < options.tableBandM;
        if (table || (arm && onTheArm(p, *arm, options.selfPaddingM))) {
            ++leftOut_;
            continue;
        }
        // Lazy: the inner nodes are brought up to date once, below.
        octree_->voxels->updateNode(octomap::point3d(float(p.x()), float(p.y()), float(p.z())),
                                    true, true);
    }
    octree_->voxels->updateInnerOccupancy();
    for (auto leaf = octree_->voxels->begin_leafs(); leaf != octree_->voxels->end_leafs(); ++leaf) {
        occupied_ += octree_->voxels->isNodeOccupied(*leaf) ? 1 : 0;
    }
    if (occupied_ > 0) {
        octree_->object = std::make_unique<fcl::CollisionObjectd>(
            std::make_shared<fcl::OcTreed>(octree_->voxels));
    }
}

ObstacleMap::~ObstacleMap() = default;

std::string ObstacleMap::problem(const ArmState& state) const {
    if (!octree_->object) return {};
    const ArmLinkPoses poses = armLinkPoses(state);
    for (ArmLink link : allArmLinks()) {
        if (link == ArmLink::Base) continue;  // bolted to the wheelchair: it never moves
        for (const Capsule& c : linkProxies(link)) {
            const fcl::CollisionObjectd proxy =
                capsuleObject(poses[link] * c.a, poses[link] * c.b, c.radius + marginM_);
            fcl::CollisionRequestd request(1, true);
            fcl::CollisionResultd result;
            fcl::collide(&proxy, octree_->object.get(), request, result);
            if (!result.isCollision()) continue;
            return std::string("the ") + armLinkName(link) + " would touch an observed object at " +
                   pointText(result.getContact(0).pos);
        }
    }
    return {};
}

}  // namespace lasergrasp::core
