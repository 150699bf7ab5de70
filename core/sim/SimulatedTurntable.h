#pragma once

#include <optional>

#include <Eigen/Geometry>

#include "params/ParameterTable.h"
#include "pose/TemplateCapture.h"
#include "sim/Rasterizer.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The simulated turntable: one object of a scene alone on the table (the others removed, as a
/// caregiver clears the table for capture), the laser off, turned about its own Z axis.
class SimulatedTurntable : public TurntableSource {
public:
    /// The object `objectId` of `scene`; throws SceneError when the scene has no such object.
    SimulatedTurntable(const Scene& scene, int objectId, const ParameterSet& params);

    std::string name() const override;
    Eigen::Isometry3d cameraFromTurntable() const override;
    /// Renders the object at worldFromObject * motion with noise seeded by (sim.seed, take).
    Frame frame(const Eigen::Isometry3d& motion, int take) override;
    /// frame(), with a caregiver's hand (makeHandMesh()) at `turntableFromHand` when given.
    Frame frameWithHand(const Eigen::Isometry3d& motion,
                        const std::optional<Eigen::Isometry3d>& turntableFromHand, int take);

    /// The object at worldFromObject * motion as the camera would see it without noise: its
    /// ideal depth and labels (the benchmark's ground truth).
    RenderOutput idealRender(const Eigen::Isometry3d& motion) const;

    /// The object as placed initially.
    const SceneObject& object() const { return scene_.objects.front(); }

private:
    Scene scene_;  ///< the table and the one object at its initial pose
    ParameterSet params_;
};

}  // namespace lasergrasp::core
