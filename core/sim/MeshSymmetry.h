#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "common/Mesh.h"

namespace lasergrasp::core {

/// The rotations that leave a mesh as it is, so that pose errors must ignore them: a ball's,
/// an orange's turn about its axis, a toy's half turn when its front is its back.
struct MeshSymmetry {
    /// 0: every turn about the mesh's z axis leaves it as it is (a body of revolution); n >= 1:
    /// the turns by multiples of 360/n deg do (1: only the identity).
    int turnsAboutZ = 1;
    /// Set when every rotation about this point (mesh frame) leaves the mesh as it is: a sphere.
    std::optional<Eigen::Vector3d> sphereCentre;

    bool bodyOfRevolution() const { return turnsAboutZ == 0; }
    /// "sphere", "revolution", "half turn", "1/3 turn" ... or "none".
    std::string name() const;
};

/// The symmetry of a mesh, tested on its geometry, not on the object's kind: points sampled
/// evenly on the surface, rotated, must each land within `toleranceM` of a sample of the
/// unrotated surface. Turns about z of 360/n deg are tried for n up to 6.
MeshSymmetry meshSymmetry(const Mesh& mesh, double toleranceM = 0.002);

}  // namespace lasergrasp::core
