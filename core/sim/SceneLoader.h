#pragma once

#include <cstdint>
#include <string>

#include "common/SceneError.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The embedded default world: a 1.2 x 0.8 m table with all 8 object kinds (ids 1..8, procedural
/// meshes), two lights, the wheelchair-mounted camera 0.5 m above the table top behind its near
/// edge looking down 42 degrees at objects 0.5-0.9 m away, the Jaco's base on the wheelchair's
/// side at (0.12, -0.45, 0) facing the table, and the laser in the user's hand.
/// resources/scenes/demo.json is the same scene as a file.
Scene demoScene();

/// The demo world with a random set of 4 to 8 of the object kinds at random positions and yaws on
/// the visible part of the table, never overlapping; the same seed gives the same scene.
Scene randomTabletopScene(std::uint64_t seed);

/// Loads a JSON scene file. World frame: metres, table top is z = 0 centred on the origin, x to
/// the right and y away from the user. Schema 1 (fields marked * are required, the others take
/// the default shown; unknown fields are errors, so that typos do not go unnoticed):
///
///   *schema: 1, name: file stem, description: ignored text,
///   table: {width: 1.2, depth: 0.8, thickness: 0.04, color: [0.55,0.45,0.35], glossiness: 0.05,
///           shininess: 10},
///   camera: {*position: [x,y,z], *look_at: [x,y,z]}   (default: the demo camera; image-down is
///           as close to world -z as the view allows),
///   arm_base: {*position: [x,y,z], yaw_deg: 0} (the Jaco's base frame: origin on its mounting
///           plate, turned by yaw about world z; default: the demo's mount, yaw 90),
///   laser_origin: [x,y,z] (the demo's), ambient: 0.25 (0..1),
///   lights: [{*position: [x,y,z], intensity: 1}] (default: the demo's two lights),
///   *objects: [{*class: banana|orange|ball|toy|mouse|cup|fork|spoon, name: the class,
///           mesh: "procedural" or a file assimp reads (relative to the scene file's folder),
///           scale: 1 (file units to metres), up: "z" | "y" (Y-up files are turned Z-up),
///           rest_on_table: true (centre the file mesh's box on its z axis, lowest point z = 0),
///           *position: [x,y,z] (z = 0 stands on the table), yaw_deg: 0, pitch_deg: 0,
///           roll_deg: 0 (rotation Rz(yaw) Ry(pitch) Rx(roll) about the object's origin),
///           color: [r,g,b] 0..1, glossiness: 0..1, shininess (defaults: defaultMaterial(class))}]
///
/// Objects get ids 1..N in file order. Throws SceneError with a message naming the file, the
/// field and the problem, e.g. "scene.json: objects[2].class 'knife' is not one of banana, ...".
Scene loadScene(const std::string& path);

/// A scene and, when the requested file could not be used, why the demo scene was used instead.
struct SceneLoadResult {
    Scene scene;
    std::string warning;  ///< empty when the requested scene was loaded
};

/// "demo" or "" gives demoScene(); a file that fails to load gives demoScene() plus a warning
/// "could not load <file>: <reason>; using the demo scene". Never throws.
SceneLoadResult loadSceneOrDemo(const std::string& pathOrDemo);

/// The first object of `kind` in `scene`; throws SceneError ("the scene 'demo' has no fork").
const SceneObject& objectOfKind(const Scene& scene, ObjectKind kind);

/// The camera pose (OpenCV convention: x right, y down, z forward) at position looking at
/// target, with image-down as close to world -z as possible (world +y is image-up when looking
/// straight down). Throws SceneError when position and target coincide.
Eigen::Isometry3d cameraLookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target);

}  // namespace lasergrasp::core
