#pragma once

// Small worlds for the simulation tests, built from meshes the tests make themselves (a box, a
// sphere), so that expected values follow from geometry alone.

#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include "common/Mesh.h"
#include "sim/Scene.h"
#include "sim/TableMesh.h"

namespace lasergrasp::test {

/// A box of the given size resting on z = 0, centred on the z axis.
inline std::shared_ptr<const core::Mesh> boxMesh(float sx, float sy, float sz) {
    core::Table shape;
    shape.width = sx;
    shape.depth = sy;
    shape.thickness = sz;
    core::Mesh mesh = core::makeTableMesh(shape);  // top at z = 0: lift it onto the table
    for (auto& v : mesh.vertices) v.z() += sz;
    return std::make_shared<const core::Mesh>(std::move(mesh));
}

/// A UV sphere of the given radius resting on z = 0, with smooth normals.
inline std::shared_ptr<const core::Mesh> sphereMesh(float radius, int rings = 24,
                                                    int segments = 48) {
    core::Mesh mesh;
    for (int r = 0; r <= rings; ++r) {
        const float theta = float(M_PI) * float(r) / float(rings);  // from the top pole
        for (int s = 0; s < segments; ++s) {
            const float phi = 2.0f * float(M_PI) * float(s) / float(segments);
            const Eigen::Vector3f n(std::sin(theta) * std::cos(phi),
                                    std::sin(theta) * std::sin(phi), std::cos(theta));
            mesh.vertices.push_back(radius * n + Eigen::Vector3f(0, 0, radius));
            mesh.normals.push_back(n);
        }
    }
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const int a = r * segments + s;
            const int b = r * segments + (s + 1) % segments;
            const int c = a + segments;
            const int d = b + segments;
            // Counter-clockwise seen from outside (theta grows downward, phi eastward).
            mesh.triangles.emplace_back(a, c, b);
            mesh.triangles.emplace_back(b, c, d);
        }
    }
    return std::make_shared<const core::Mesh>(std::move(mesh));
}

/// A camera at the given height above the world origin looking straight down: image x along
/// world +x, image y along world -y.
inline Eigen::Isometry3d lookingDown(double height) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    pose.translation() = Eigen::Vector3d(0, 0, height);
    return pose;
}

/// A camera at eye looking at target (not straight up or down), image y pointing down.
inline Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() << x, z.cross(x), z;
    pose.translation() = eye;
    return pose;
}

/// A 2 x 2 m table, one light above, the camera looking straight down from the given height.
inline core::Scene flatScene(double cameraHeight) {
    core::Scene scene;
    scene.name = "test";
    scene.table.width = 2.0;
    scene.table.depth = 2.0;
    scene.lights = {core::Light{{0.2, -0.2, 1.0}, 0.8f}};
    scene.ambient = 0.2f;
    scene.worldFromCamera = lookingDown(cameraHeight);
    scene.laserOriginWorld = {0.0, -0.6, 0.35};
    return scene;
}

/// An object of the scene with the given mesh, standing at (x, y) on the table.
inline core::SceneObject placed(int id, std::shared_ptr<const core::Mesh> mesh, double x, double y,
                                core::Material material = {},
                                core::ObjectKind kind = core::ObjectKind::Ball) {
    core::SceneObject object;
    object.id = id;
    object.name = "object" + std::to_string(id);
    object.kind = kind;
    object.meshSource = "test";
    object.mesh = std::move(mesh);
    object.worldFromObject = Eigen::Translation3d(x, y, 0.0) * Eigen::Isometry3d::Identity();
    object.material = material;
    return object;
}

}  // namespace lasergrasp::test
