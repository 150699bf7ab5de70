#include "sim/TableMesh.h"

namespace lasergrasp::core {

Mesh makeTableMesh(const Table& table) {
    const float hx = float(table.width) / 2.0f;
    const float hy = float(table.depth) / 2.0f;
    const float t = float(table.thickness);
    Mesh mesh;
    // Four corners counter-clockwise seen from outside; separate vertices per face keep the
    // normals flat.
    auto addFace = [&mesh](const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                           const Eigen::Vector3f& c, const Eigen::Vector3f& d) {
        const int base = int(mesh.vertices.size());
        mesh.vertices.insert(mesh.vertices.end(), {a, b, c, d});
        mesh.triangles.emplace_back(base, base + 1, base + 2);
        mesh.triangles.emplace_back(base, base + 2, base + 3);
    };
    using V = Eigen::Vector3f;
    addFace(V(-hx, -hy, 0), V(hx, -hy, 0), V(hx, hy, 0), V(-hx, hy, 0));      // top
    addFace(V(-hx, -hy, -t), V(-hx, hy, -t), V(hx, hy, -t), V(hx, -hy, -t));  // bottom
    addFace(V(-hx, -hy, -t), V(hx, -hy, -t), V(hx, -hy, 0), V(-hx, -hy, 0));  // front (-y)
    addFace(V(hx, hy, -t), V(-hx, hy, -t), V(-hx, hy, 0), V(hx, hy, 0));      // back (+y)
    addFace(V(-hx, hy, -t), V(-hx, -hy, -t), V(-hx, -hy, 0), V(-hx, hy, 0));  // left (-x)
    addFace(V(hx, -hy, -t), V(hx, hy, -t), V(hx, hy, 0), V(hx, -hy, 0));      // right (+x)
    mesh.computeNormals();
    return mesh;
}

}  // namespace lasergrasp::core
