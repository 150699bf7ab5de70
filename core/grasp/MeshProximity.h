#pragma once

#include "common/Mesh.h"

#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace lasergrasp::core {

/// Nearest-surface queries on one triangle mesh, in the mesh's own frame: the closest point, the
/// outward normal there and a signed distance (negative inside). Objects have under 20k
/// triangles and a grasp asks a few thousand points, so a small bounding-volume tree over the
/// triangles answers exactly in microseconds. Written by hand: FCL's distance queries give no
/// sign (inside or out) and no surface normal, libigl is not in the build, and PCL's kd-tree
/// over sampled surface points would be approximate by the sampling step, which is as large as
/// a fork is thick. Immutable after
/// construction: safe to share between threads.
class MeshProximity {
public:
    /// The nearest surface point to a query.
    struct Nearest {
        Eigen::Vector3d point = Eigen::Vector3d::Zero();
        Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< the face's outward unit normal
        double signedDistance = 0.0;                        ///< negative inside the mesh
        int triangle = -1;                                  ///< -1 for an empty mesh
    };

    /// Builds the tree over the mesh's triangles (degenerate ones are skipped).
    explicit MeshProximity(std::shared_ptr<const Mesh> mesh);

    /// The closest point of the surface to p. The sign comes from the closest face; where
    /// several faces share the closest point (an edge, a corner), from the one that faces p
    /// most directly, which is right for closed meshes. An empty mesh gives +infinity.
    Nearest nearest(const Eigen::Vector3d& p) const;

    /// The mesh queried.
    const Mesh& mesh() const { return *mesh_; }
    /// The centre of the enclosed volume (the area centroid for an open or flat mesh).
    const Eigen::Vector3d& centroid() const { return centroid_; }
    /// The axis-aligned bounds of the mesh.
    const Eigen::AlignedBox3d& bounds() const { return bounds_; }

private:
    struct Node {
        Eigen::AlignedBox3d box;
        int left = -1;  ///< child nodes, or -1 for a leaf over order_[begin, end)
        int right = -1;
        int begin = 0;
        int end = 0;
    };
    int build(int begin, int end);
    void computeCentroid();

    std::shared_ptr<const Mesh> mesh_;
    std::vector<Eigen::Vector3d> vertices_;
    std::vector<Eigen::Vector3i> triangles_;
    std::vector<Eigen::Vector3d> faceNormals_;
    std::vector<int> order_;
    std::vector<Node> nodes_;
    Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
    Eigen::AlignedBox3d bounds_;
};

}  // namespace lasergrasp::core
