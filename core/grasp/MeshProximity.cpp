#include "grasp/MeshProximity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lasergrasp::core {

namespace {

constexpr int kLeafSize = 4;

/// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    }
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

MeshProximity::MeshProximity(std::shared_ptr<const Mesh> mesh) : mesh_(std::move(mesh)) {
    if (!mesh_) mesh_ = std::make_shared<const Mesh>();
    vertices_.reserve(mesh_->vertices.size());
    for (const Eigen::Vector3f& v : mesh_->vertices) {
        vertices_.push_back(v.cast<double>());
        bounds_.extend(vertices_.back());
    }
    const int n = static_cast<int>(vertices_.size());
    for (const Eigen::Vector3i& t : mesh_->triangles) {
        if ((t.array() < 0).any() || (t.array() >= n).any()) continue;
        const Eigen::Vector3d normal =
            (vertices_[t[1]] - vertices_[t[0]]).cross(vertices_[t[2]] - vertices_[t[0]]);
        if (!(normal.norm() > 1e-15)) continue;
        triangles_.push_back(t);
        faceNormals_.push_back(normal.normalized());
    }
    order_.resize(triangles_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    if (!triangles_.empty()) build(0, static_cast<int>(triangles_.size()));
    computeCentroid();
}

int MeshProximity::build(int begin, int end) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Eigen::AlignedBox3d box, centres;
    for (int i = begin; i < end; ++i) {
        const Eigen::Vector3i& t = triangles_[order_[i]];
        for (int k = 0; k < 3; ++k) box.extend(vertices_[t[k]]);
        centres.extend((vertices_[t[0]] + vertices_[t[1]] + vertices_[t[2]]) / 3.0);
    }
    nodes_[id].box = box;
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    if (end - begin <= kLeafSize) return id;
    int axis = 0;
    centres.sizes().maxCoeff(&axis);
    const int middle = (begin + end) / 2;
    const auto centreOf = [&](int tri) {
        const Eigen::Vector3i& t = triangles_[tri];
        return vertices_[t[0]][axis] + vertices_[t[1]][axis] + vertices_[t[2]][axis];
    };
    std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                     [&](int a, int b) { return centreOf(a) < centreOf(b); });
    const int left = build(begin, middle);
    const int right = build(middle, end);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
}

void MeshProximity::computeCentroid() {
    // Divergence theorem: the volume is the sum of the signed tetrahedra (origin, triangle).
    double volume = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    double area = 0.0;
    Eigen::Vector3d areaMoment = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3i& t : triangles_) {
        const Eigen::Vector3d &a = vertices_[t[0]], &b = vertices_[t[1]], &c = vertices_[t[2]];
        const double v = a.dot(b.cross(c)) / 6.0;
        volume += v;
        moment += v * (a + b + c) / 4.0;
        const double s = 0.5 * (b - a).cross(c - a).norm();
        area += s;
        areaMoment += s * (a + b + c) / 3.0;
    }
    // A closed mesh encloses a volume of the order of its bounding box; a flat or open one
    // (a sheet) has next to none, and its surface is its best centre.
    const double boxVolume = bounds_.isEmpty() ? 0.0 : bounds_.volume();
    if (std::abs(volume) > 1e-3 * boxVolume && volume != 0.0) {
        centroid_ = moment / volume;
    } else if (area > 0.0) {
        centroid_ = areaMoment / area;
    }
}

MeshProximity::Nearest MeshProximity::nearest(const Eigen::Vector3d& p) const {
    Nearest best;
    best.signedDistance = std::numeric_limits<double>::infinity();
    if (nodes_.empty() || !p.allFinite()) return best;
    double bestSq = std::numeric_limits<double>::infinity();
    double bestFacing = -1.0;
    // Ties (the same closest point on several faces) are kept within a tiny relative slack.
    const auto slack = [](double sq) { return sq * (1.0 + 1e-9) + 1e-24; };
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (node.box.squaredExteriorDistance(p) > slack(bestSq)) continue;
        if (node.left < 0) {
            for (int i = node.begin; i < node.end; ++i) {
                const int tri = order_[i];
                const Eigen::Vector3i& t = triangles_[tri];
                const Eigen::Vector3d q =
                    closestOnTriangle(p, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]);
                const double sq = (p - q).squaredNorm();
                if (sq > slack(bestSq)) continue;
                const double length = std::sqrt(sq);
                const double facing =
                    length > 0.0 ? std::abs((p - q).dot(faceNormals_[tri])) / length : 1.0;
                if (sq < bestSq / (1.0 + 1e-9) - 1e-24 || facing > bestFacing) {
                    bestSq = std::min(bestSq, sq);
                    bestFacing = facing;
                    best.point = q;
                    best.triangle = tri;
                }
            }
            continue;
        }
        const double dl = nodes_[node.left].box.squaredExteriorDistance(p);
        const double dr = nodes_[node.right].box.squaredExteriorDistance(p);
        // The nearer child is pushed last so that it is searched first; the tree's depth is
        // log2(triangles / 4) + 1, far below the stack's size.
        if (dl < dr) {
            stack[top++] = node.right;
            stack[top++] = node.left;
        } else {
            stack[top++] = node.left;
            stack[top++] = node.right;
        }
    }
    best.normal = faceNormals_[best.triangle];
    const double distance = (p - best.point).norm();
    best.signedDistance = (p - best.point).dot(best.normal) < 0.0 ? -distance : distance;
    return best;
}

}  // namespace lasergrasp::core
