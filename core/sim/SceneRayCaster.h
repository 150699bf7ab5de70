#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "common/Mesh.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The first surface a ray meets.
struct RayHit {
    double distance = 0.0;  ///< along the unit ray direction, metres
    Eigen::Vector3d pointWorld = Eigen::Vector3d::Zero();
    Eigen::Vector3d normalWorld = Eigen::Vector3d::UnitZ();  ///< face normal, toward the origin
    int objectId = 0;                                        ///< 0 when the table was hit
    bool table = false;
};

/// Casts single rays (the laser beam, a mouse pick) against the table and every object mesh.
/// One ray per frame does not pay for an acceleration structure: a bounding-box test per object
/// and Möller–Trumbore on the triangles of the boxes the ray crosses.
class SceneRayCaster {
public:
    /// Keeps the scene's meshes (shared) and their poses; the scene may be destroyed afterwards.
    explicit SceneRayCaster(const Scene& scene);

    /// First hit of the ray origin + t * direction (t > 0) or nullopt when it hits nothing.
    /// The direction need not be unit length; a zero or non-finite ray hits nothing.
    std::optional<RayHit> cast(const Eigen::Vector3d& originWorld,
                               const Eigen::Vector3d& directionWorld) const;

private:
    struct Target {
        int objectId = 0;
        bool table = false;
        std::shared_ptr<const Mesh> mesh;
        Eigen::Isometry3d worldFromObject;
        Eigen::Isometry3d objectFromWorld;
        Eigen::Vector3d boxMin;
        Eigen::Vector3d boxMax;
    };
    std::vector<Target> targets_;
};

}  // namespace lasergrasp::core
