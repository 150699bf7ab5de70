#include "sim/SceneRayCaster.h"

#include <cmath>
#include <limits>

#include "sim/RayTriangle.h"
#include "sim/TableMesh.h"

namespace lasergrasp::core {

namespace {

/// Slab test: whether the ray crosses the box at some t in (0, tMax).
bool crossesBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
                const Eigen::Vector3d& hi, double tMax) {
    double t0 = 0.0;
    double t1 = tMax;
    for (int k = 0; k < 3; ++k) {
        if (std::abs(d[k]) < 1e-15) {
            if (o[k] < lo[k] || o[k] > hi[k]) return false;
            continue;
        }
        double a = (lo[k] - o[k]) / d[k];
        double b = (hi[k] - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        if (t0 > t1) return false;
    }
    return true;
}

}  // namespace

SceneRayCaster::SceneRayCaster(const Scene& scene) {
    auto add = [this](int id, bool table, std::shared_ptr<const Mesh> mesh,
                      const Eigen::Isometry3d& worldFromObject) {
        if (!mesh || mesh->vertices.empty()) return;
        // Slightly enlarged so that rays grazing a flat mesh (a box of zero height) still test it.
        const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-6);
        targets_.push_back({id, table, mesh, worldFromObject, worldFromObject.inverse(),
                            mesh->minCorner().cast<double>() - pad,
                            mesh->maxCorner().cast<double>() + pad});
    };
    add(0, true, std::make_shared<const Mesh>(makeTableMesh(scene.table)),
        Eigen::Isometry3d::Identity());
    for (const auto& object : scene.objects)
        add(object.id, false, object.mesh, object.worldFromObject);
}

std::optional<RayHit> SceneRayCaster::cast(const Eigen::Vector3d& originWorld,
                                           const Eigen::Vector3d& directionWorld) const {
    const double length = directionWorld.norm();
    if (!(length > 0.0) || !std::isfinite(length) || !originWorld.allFinite()) return std::nullopt;
    const Eigen::Vector3d dirWorld = directionWorld / length;

    std::optional<RayHit> best;
    double bestT = std::numeric_limits<double>::infinity();
    for (const auto& target : targets_) {
        // Rigid transforms keep distances, so t is the same in the object frame.
        const Eigen::Vector3d o = target.objectFromWorld * originWorld;
        const Eigen::Vector3d d = target.objectFromWorld.linear() * dirWorld;
        if (!crossesBox(o, d, target.boxMin, target.boxMax, bestT)) continue;
        const auto& vertices = target.mesh->vertices;
        const int count = int(vertices.size());
        int bestTriangle = -1;
        for (std::size_t i = 0; i < target.mesh->triangles.size(); ++i) {
            const Eigen::Vector3i& tri = target.mesh->triangles[i];
            if ((tri.array() < 0).any() || (tri.array() >= count).any()) continue;
            const auto hit = intersectRayTrianglePlane<double>(
                o, d, vertices[tri[0]].cast<double>(), vertices[tri[1]].cast<double>(),
                vertices[tri[2]].cast<double>());
            if (hit && hit->inside() && hit->t > 1e-9 && hit->t < bestT) {
                bestT = hit->t;
                bestTriangle = int(i);
            }
        }
        if (bestTriangle < 0) continue;
        const Eigen::Vector3i& tri = target.mesh->triangles[bestTriangle];
        const Eigen::Vector3d e1 = (vertices[tri[1]] - vertices[tri[0]]).cast<double>();
        const Eigen::Vector3d e2 = (vertices[tri[2]] - vertices[tri[0]]).cast<double>();
        Eigen::Vector3d normal = target.worldFromObject.linear() * e1.cross(e2).normalized();
        if (normal.dot(dirWorld) > 0.0) normal = -normal;
        best = RayHit{bestT, originWorld + bestT * dirWorld, normal, target.objectId, target.table};
    }
    return best;
}

}  // namespace lasergrasp::core
