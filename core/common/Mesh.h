#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace lasergrasp::core {

/// A triangle mesh in its object frame (metres; z up, resting on z = 0, centred on the z axis).
struct Mesh {
    std::vector<Eigen::Vector3f> vertices;
    std::vector<Eigen::Vector3f> normals;    ///< one unit normal per vertex (same size as vertices)
    std::vector<Eigen::Vector3i> triangles;  ///< counter-clockwise seen from outside

    /// Axis-aligned bounds of the vertices; both zero when the mesh is empty.
    Eigen::Vector3f minCorner() const;
    Eigen::Vector3f maxCorner() const;
    /// Recomputes vertex normals as area-weighted means of the adjacent face normals.
    void computeNormals();
};

}  // namespace lasergrasp::core
