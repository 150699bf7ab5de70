#include "common/Mesh.h"

#include <Eigen/Geometry>

namespace lasergrasp::core {

Eigen::Vector3f Mesh::minCorner() const {
    if (vertices.empty()) return Eigen::Vector3f::Zero();
    Eigen::Vector3f lo = vertices.front();
    for (const auto& v : vertices) lo = lo.cwiseMin(v);
    return lo;
}

Eigen::Vector3f Mesh::maxCorner() const {
    if (vertices.empty()) return Eigen::Vector3f::Zero();
    Eigen::Vector3f hi = vertices.front();
    for (const auto& v : vertices) hi = hi.cwiseMax(v);
    return hi;
}

void Mesh::computeNormals() {
    normals.assign(vertices.size(), Eigen::Vector3f::Zero());
    for (const auto& t : triangles) {
        const Eigen::Vector3f n =
            (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
        for (int k = 0; k < 3; ++k) normals[t[k]] += n;  // area-weighted: |n| is twice the area
    }
    for (auto& n : normals) {
        const float len = n.norm();
        n = len > 0.0f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
    }
}

}  // namespace lasergrasp::core
