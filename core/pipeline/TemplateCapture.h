#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "cloud/TabletopSegmenter.h"
#include "params/ParameterTable.h"
#include "pose/TemplateLibrary.h"
#include "sensor/Frame.h"
#include "sim/Rasterizer.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// Frames of one object moved on a turntable: the simulated turntable, or a real camera with the
/// caregiver turning the object and confirming each view.
class TurntableSource {
public:
    virtual ~TurntableSource() = default;
    /// "simulation: cup on the turntable", ...
    virtual std::string name() const = 0;
    /// The turntable frame in camera coordinates: origin on the table on the axis, Z up it.
    virtual Eigen::Isometry3d cameraFromTurntable() const = 0;
    /// A frame with the object moved by `motion` (turntable frame) from its initial placement;
    /// a different `take` gives fresh sensor noise.
    virtual Frame frame(const Eigen::Isometry3d& motion, int take) = 0;
};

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

    /// The object at worldFromObject * motion as the camera would see it without noise: its
    /// ideal depth and labels (the benchmark's ground truth).
    RenderOutput idealRender(const Eigen::Isometry3d& motion) const;

    /// The object as placed initially.
    const SceneObject& object() const { return scene_.objects.front(); }

private:
    Scene scene_;  ///< the table and the one object at its initial pose
    ParameterSet params_;
};

/// One view captured from a frame, or why not.
struct CapturedView {
    std::optional<TemplateView> view;
    std::string status;  ///< "view 2 of 6: 812 points", "view 2 of 6: no object on the axis ..."
};

/// Index of the segmented cluster whose centroid is nearest the turntable axis, if one lies
/// within `maxDistanceM` of it; -1 otherwise.
int clusterOnAxis(const TabletopSegmentation& segmentation,
                  const Eigen::Isometry3d& cameraFromTurntable, double maxDistanceM);

/// Segments a turntable frame and keeps the object on the axis as view `index` of `k`, with its
/// yaw 2*pi*index/k and its VFH (pose.vfh.*). Never throws for a bad frame.
CapturedView captureView(const Frame& frame, const Eigen::Isometry3d& cameraFromTurntable,
                         int index, int k, const ParameterSet& params);

/// Called after each captured view with (views done, k); returning false cancels the capture.
using CaptureProgress = std::function<bool(int done, int k)>;

/// Captures k views equiangularly about the turntable axis (pose.capture.k when k is 0).
/// Throws std::runtime_error naming the view and the reason when a view cannot be segmented,
/// or "capture cancelled" when `progress` returns false.
TemplateLibrary captureTemplates(TurntableSource& source, const std::string& name, ObjectKind kind,
                                 int k, const ParameterSet& params,
                                 const CaptureProgress& progress = {});

}  // namespace lasergrasp::core
