#pragma once

#include "common/Mesh.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The table as a closed box mesh in world coordinates: top face on z = 0, bottom at
/// z = -thickness, centred on the world origin; one flat normal per face.
Mesh makeTableMesh(const Table& table);

}  // namespace lasergrasp::core
