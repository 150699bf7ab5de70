#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/Mesh.h"
#include "common/ObjectKind.h"

namespace lasergrasp::core {

/// Surface appearance for the simulated colour camera.
struct Material {
    Eigen::Vector3f albedoRgb{0.7f, 0.7f, 0.7f};  ///< diffuse colour, linear 0..1, RGB order
    float glossiness = 0.0f;  ///< 0 matte .. 1 mirror-like: strength of the specular highlight
    float shininess = 40.0f;  ///< Blinn-Phong exponent: larger = smaller, sharper highlight
};

/// One object placed on the table.
struct SceneObject {
    int id = 1;  ///< >= 1, unique in the scene
    std::string name;
    ObjectKind kind = ObjectKind::Ball;
    std::string meshSource;  ///< "procedural" or the mesh file it was loaded from
    std::shared_ptr<const Mesh> mesh;
    Eigen::Isometry3d worldFromObject = Eigen::Isometry3d::Identity();
    Material material;
};

/// The table: a box whose top face is the world plane z = 0, centred on the world origin.
struct Table {
    double width = 1.2;  ///< along world x, metres
    double depth = 0.8;  ///< along world y
    double thickness = 0.04;
    Material material{{0.55f, 0.45f, 0.35f}, 0.05f, 10.0f};
};

/// A point light.
struct Light {
    Eigen::Vector3d positionWorld{0.0, 0.0, 1.5};
    float intensity = 1.0f;
};

/// A complete simulated world: table, objects, lights, camera and the laser pointer's hand.
struct Scene {
    std::string name = "demo";
    Table table;
    std::vector<SceneObject> objects;
    std::vector<Light> lights;
    float ambient = 0.25f;
    Eigen::Isometry3d worldFromCamera = Eigen::Isometry3d::Identity();
    /// The Jaco's base frame (z up along joint 1, origin on the mounting plate) on the wheelchair.
    Eigen::Isometry3d worldFromArmBase = Eigen::Isometry3d::Identity();
    Eigen::Vector3d laserOriginWorld{0.0, -0.6, 0.35};  ///< the user's hand holding the pointer
};

}  // namespace lasergrasp::core
