#pragma once

#include <string>

#include "common/Mesh.h"
#include "common/SceneError.h"

namespace lasergrasp::core {

/// Loads every triangle of a mesh file that assimp reads (OBJ, STL, PLY, DAE, glTF, ...), all
/// meshes merged with their node transforms applied, in file coordinates times scale. Generates
/// smooth normals when the file has none. Throws SceneError naming the file and the problem.
Mesh loadMeshFile(const std::string& path, double scale = 1.0);

/// Rotates a Y-up mesh (most OBJ exports) to the Z-up Mesh convention: (x, y, z) -> (x, -z, y).
void rotateYUpToZUp(Mesh& mesh);

/// Moves a mesh so its bounding box is centred on the z axis and its lowest point is at z = 0.
void restOnTable(Mesh& mesh);

}  // namespace lasergrasp::core
