#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cloud/TabletopSegmenter.h"
#include "params/ParameterTable.h"
#include "pose/TemplateLibrary.h"
#include "sensor/Frame.h"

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

/// One view captured from a frame, or why not.
struct CapturedView {
    std::optional<TemplateView> view;
    std::string status;  ///< "view 2 of 6: 812 points", "view 2 of 6: no object on the axis ..."
};

/// Index of the segmented cluster whose centroid is nearest the turntable axis, if one lies
/// within `maxDistanceM` of it; -1 otherwise.
int clusterOnAxis(const TabletopSegmentation& segmentation,
                  const Eigen::Isometry3d& cameraFromTurntable, double maxDistanceM);

/// Cluster `cluster` of `segmentation` of `frame` as view `index` turned by `yawRad`: its points
/// at full resolution (clusterPointsAtFullResolution) and their VFH (pose.vfh.*).
TemplateView makeView(const Frame& frame, const TabletopSegmentation& segmentation, int cluster,
                      int index, double yawRad, const ParameterSet& params);

/// Segments a turntable frame and keeps the object on the axis as view `index` of `k`, with its
/// yaw 2*pi*index/k and its VFH (pose.vfh.*). Never throws for a bad frame.
CapturedView captureView(const Frame& frame, const Eigen::Isometry3d& cameraFromTurntable,
                         int index, int k, const ParameterSet& params);

/// Turns the turntable to view `index` of `k` (yaw 2*pi*index/k), takes a frame with sensor
/// noise `take` and captures the view from it (captureView). `shown`, when given, receives the
/// frame (the GUI's thumbnail). Never throws: a failing turntable is a failed view.
CapturedView captureTurntableView(TurntableSource& source, int index, int k, int take,
                                  const ParameterSet& params, Frame* shown = nullptr);

/// The library of a finished capture: `views` in index order (all k of them), the source's name
/// and turntable frame, the capture time (now) and the voxel leaf (cloud.voxel_leaf_m).
TemplateLibrary assembleLibrary(const std::string& name, ObjectKind kind,
                                const std::string& sourceName,
                                const Eigen::Isometry3d& cameraFromTurntable,
                                std::vector<TemplateView> views, const ParameterSet& params);

/// Called after each captured view with (views done, k); returning false cancels the capture.
using CaptureProgress = std::function<bool(int done, int k)>;

/// Captures k views equiangularly about the turntable axis (pose.capture.k when k is 0).
/// Throws std::runtime_error naming the view and the reason when a view cannot be segmented,
/// or "capture cancelled" when `progress` returns false.
TemplateLibrary captureTemplates(TurntableSource& source, const std::string& name, ObjectKind kind,
                                 int k, const ParameterSet& params,
                                 const CaptureProgress& progress = {});

}  // namespace lasergrasp::core
