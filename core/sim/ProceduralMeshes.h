#pragma once

#include "common/Mesh.h"
#include "common/ObjectKind.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// A procedurally generated mesh of a household object of the given kind, at its real size, in
/// the Mesh convention (metres, z up, resting on z = 0, bounding box centred on the z axis; the
/// cup's axis is the z axis and its handle points along +x). Closed, outward, smooth normals,
/// 400-2600 triangles. Sizes (x, y, z), long side along x: ball 6.5 cm; orange 7.5 x 7.5 x 6.9;
/// banana 18.3 x 5.0 x 3.5 (a 19 cm arc, 3.5 cm thick, lying); cup 8 cm across, 9.5 high,
/// 10.9 with the handle; fork 19.2 x 2.5 x 1.1 (3 mm plate, raised neck); spoon 17 x 4 x 1.1;
/// mouse 11 x 6 x 3.5; toy (a robot) 3.2 x 7.4 x 10.6.
Mesh makeObjectMesh(ObjectKind kind);

/// A caregiver's hand turning an object, as an occluder: a palm (9 x 4 x 10 cm) centred on the
/// origin, the fingers' side towards -x, and the forearm rising from it along +x and +z.
Mesh makeHandMesh();

/// Skin: the hand's look.
Material handMaterial();

/// The typical look of an object of the given kind (colour, gloss).
Material defaultMaterial(ObjectKind kind);

}  // namespace lasergrasp::core
