#pragma once

#include <cmath>
#include <optional>

#include <Eigen/Core>

namespace lasergrasp::core {

/// Where a ray meets the plane of a triangle: distance along the ray and barycentric weights
/// of vertices 1 and 2 (vertex 0 has 1 - u - v). The point may lie outside the triangle.
template <typename Scalar>
struct RayTrianglePlaneHit {
    Scalar t;
    Scalar u;
    Scalar v;

    /// Whether the point lies inside the triangle (edges included).
    bool inside() const { return u >= 0 && v >= 0 && u + v <= 1; }
};

/// Möller–Trumbore: the ray origin + t * direction against the plane of triangle (v0, v1, v2);
/// nullopt when the ray is parallel to the plane or the triangle is degenerate. Written by hand
/// because neither Eigen nor OpenCV has it, and both the rasterizer (one ray per pixel, float)
/// and the laser ray caster (double) need the same few lines.
template <typename Scalar>
std::optional<RayTrianglePlaneHit<Scalar>> intersectRayTrianglePlane(
    const Eigen::Matrix<Scalar, 3, 1>& origin, const Eigen::Matrix<Scalar, 3, 1>& direction,
    const Eigen::Matrix<Scalar, 3, 1>& v0, const Eigen::Matrix<Scalar, 3, 1>& v1,
    const Eigen::Matrix<Scalar, 3, 1>& v2) {
    const Eigen::Matrix<Scalar, 3, 1> e1 = v1 - v0;
    const Eigen::Matrix<Scalar, 3, 1> e2 = v2 - v0;
    const Eigen::Matrix<Scalar, 3, 1> p = direction.cross(e2);
    const Scalar det = e1.dot(p);
    // Relative test: the scale of det is |e1| |e2| |direction|.
    const Scalar scale = e1.squaredNorm() * e2.squaredNorm();
    if (!(det * det > Scalar(1e-12) * scale)) return std::nullopt;  // also rejects NaN
    const Scalar inv = Scalar(1) / det;
    const Eigen::Matrix<Scalar, 3, 1> s = origin - v0;
    const Eigen::Matrix<Scalar, 3, 1> q = s.cross(e1);
    return RayTrianglePlaneHit<Scalar>{e2.dot(q) * inv, s.dot(p) * inv, direction.dot(q) * inv};
}

}  // namespace lasergrasp::core
