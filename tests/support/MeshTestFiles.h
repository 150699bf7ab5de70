#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "TempFolder.h"
#include "common/Mesh.h"

namespace lasergrasp::test {

/// The volume a closed mesh encloses: positive when its triangles face outward.
inline double signedVolume(const core::Mesh& mesh) {
    double volume = 0.0;
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
        const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
        const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
        volume += a.dot(b.cross(c)) / 6.0;
    }
    return volume;
}

/// OBJ text of an axis-aligned box from (0, 0, 0) to size, six outward quads, no normals.
inline std::string boxObj(double sx, double sy, double sz) {
    std::string text;
    for (int i = 0; i < 8; ++i) {
        text += "v " + std::to_string(i & 1 ? sx : 0.0) + " " + std::to_string(i & 2 ? sy : 0.0) +
                " " + std::to_string(i & 4 ? sz : 0.0) + "\n";
    }
    // Vertex i has x from bit 0, y from bit 1, z from bit 2 (OBJ indices start at 1).
    return text + "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\n";
}

/// A fresh folder per test for the scene and mesh files it writes; removed afterwards.
using SceneFilesTest = TempFolderTest;

}  // namespace lasergrasp::test
