#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include <pcl/search/kdtree.h>
#include <Eigen/Geometry>
#include <opencv2/core/types.hpp>

#include "cloud/TabletopSegmenter.h"
#include "params/ParameterTable.h"
#include "pose/TemplateLibrary.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// The turntable frame of an object standing on a table: origin where the vertical through
/// `centroid` meets `plane`, Z along the plane's normal towards the camera (up), X along the
/// camera's x axis laid onto the plane. What a caregiver's hand turn is measured about.
Eigen::Isometry3d turntableFrameOnPlane(const Eigen::Vector4f& plane,
                                        const Eigen::Vector3f& centroid);

/// The guided capture's settings (pose.guided.*).
struct GuidedCaptureSettings {
    double toleranceRad = 0.0;
    int stillFrames = 0;
    double stillM = 0.0;
    double inlierM = 0.0;
    double searchStepRad = 0.0;
    double minInlierRatio = 0.0;
    double ambiguityMargin = 0.0;
    double handMarginM = 0.0;
    static GuidedCaptureSettings fromParameters(const ParameterSet& params);
};

/// A motion of an object on the table (turntable frame): turned by yawRad about Z, then
/// shifted by shiftM along the table.
struct TableMotion {
    double yawRad = 0.0;
    Eigen::Vector2d shiftM = Eigen::Vector2d::Zero();
    Eigen::Isometry3d matrix() const;
};

/// The turn of a view from the first one: its motion, and how well the views taken explain it.
struct MeasuredTurn {
    TableMotion motion;        ///< yaw in (-pi, pi]
    double inlierRatio = 0.0;  ///< of the view's points within pose.guided.inlier_m
};

/// The views already taken, moved back onto the first one (turntable frame): what a new view's
/// turn is measured against.
class TurnReference {
public:
    /// Adds a view (turntable frame) that `motion` took from the first; `inlierM` is
    /// pose.guided.inlier_m (the same for every view).
    void add(const CloudXYZRGB& view, const TableMotion& motion, double inlierM);
    void clear();

    /// How `view` (turntable frame) moved from the first view. First a search over turns
    /// (every pose.guided.search_step_deg of the full circle, as a hand may turn the object by
    /// any amount between two still frames), each scored on a few points against a dilated
    /// voxel set of the views: with `shiftSpanM` 0 turns about the axis, otherwise with shifts
    /// within that span of the one laying the centroids onto each other (the turn's centre is
    /// not known before the first turn). Of the peaks over turns explaining nearly the most
    /// (within pose.guided.ambiguity_margin) the one nearest `expectedYawRad` (where the object
    /// was last seen), else the best; then PCL's ICP with TransformationEstimation2D (x, y and
    /// yaw on the table) from it, scored on every point.
    MeasuredTurn measure(const CloudXYZRGB& view, const GuidedCaptureSettings& s, double shiftSpanM,
                         std::optional<double> expectedYawRad = std::nullopt) const;

private:
    std::shared_ptr<CloudXYZRGB> merged_;  ///< every view added, moved back to the first
    std::shared_ptr<pcl::search::KdTree<pcl::PointXYZRGB>> tree_;  ///< over merged_
    std::unordered_set<std::int64_t> near_;  ///< voxels within about inlier_m of merged_
    Eigen::Vector2d centroid_ = Eigen::Vector2d::Zero();  ///< of merged_, on the table
    double voxelM_ = 0.0;
    void dilate(const CloudXYZRGB& points);
    bool isNear(const pcl::PointXYZRGB& p) const;
    /// The share of `view`'s points near the views after undoing the motion (turned by `back`
    /// undone, then shifted by `shift`).
    double explainedAfterUndoing(const CloudXYZRGB& view, const Eigen::Rotation2Dd& back,
                                 const Eigen::Vector2d& shift) const;
    /// How well points moved back onto the views fit them.
    struct Fit {
        double inlierRatio = 0.0;  ///< the share within pose.guided.inlier_m of a view's point
        /// The mean of 1 - (d / inlier_m)^2 over the points (0 beyond): it still grows when a
        /// turn brings points that were all inliers closer, which the ratio does not see.
        double closeness = 0.0;
    };
    Fit fitOf(const CloudXYZRGB& moved, double inlierM) const;
    /// The turn of `view` by PCL's ICP with TransformationEstimation2D from undoing `seed`,
    /// scored on every point (within pose.guided.inlier_m); the seed itself when the ICP does
    /// not bring the points closer to the views.
    MeasuredTurn refine(const CloudXYZRGB& view, const TableMotion& seed,
                        const GuidedCaptureSettings& s) const;
};

/// The centre on the table the views' motions turned about (turntable frame), in the least
/// squares sense: a motion (R, s) about centre c has s = (I - R) c. nullopt while the turns are
/// too small (together under 10 deg) to place it.
std::optional<Eigen::Vector2d> turnCentre(const std::vector<TableMotion>& motions);

/// What the guided capture shows after a frame: the ring of target turns, the ones covered,
/// where the object stands now, and what the caregiver should do.
struct GuidedCaptureState {
    int k = 0;
    /// Signed turns of the views taken so far (view 0 is 0); +1 or -1 times the target turns
    /// once the caregiver's turning direction is known.
    std::vector<double> capturedYawsRad;
    int direction = 0;  ///< +1 anticlockwise seen from above, -1 clockwise, 0 unknown
    std::optional<double> currentYawRad;  ///< the object's last measured turn, from view 0
    std::string hint;          ///< "turn about 60° more", "too far: back 15°", "hold still", ...
    bool capturedNow = false;  ///< this frame became a view
    bool done = false;         ///< all k views are taken
    cv::Rect objectBox;        ///< the object's box in the image; empty when not found

    /// The target turn of view i (i * 360°/k in the known direction, anticlockwise until then).
    double targetYawRad(int i) const;
};

/// Caregiver-assisted template capture with any camera: the caregiver turns the object on the
/// table by hand (or on a lazy Susan) while frames arrive. The object is segmented on the live
/// table plane; each frame's turn about the table normal is measured from every pixel's point of
/// the object against the views already taken (TurnReference); a view is taken when the turn is
/// within pose.guided.tolerance_deg of the ring's next target and the object has been still for
/// pose.guided.still_frames frames. Frames
/// with a hand in view (points above or beyond the object's extent) are waited out. The
/// library records the measured turns. A body of revolution (a ball, an orange) looks the same
/// however it is turned, so its turn reads as none: one view (k = 1) is its whole library.
class GuidedCapture {
public:
    /// k views (pose.capture.k when 0) of the object whose box contains `objectPixel`, or of the
    /// largest cluster when none is given.
    GuidedCapture(std::string name, ObjectKind kind, int k, const ParameterSet& params,
                  std::optional<cv::Point> objectPixel = std::nullopt);

    /// Takes the next frame with its segmentation (the pipeline's, or segmentFrame()).
    const GuidedCaptureState& update(const Frame& frame, const TabletopSegmentation& segmentation);
    /// Segments `frame` with cloud.* and takes it.
    const GuidedCaptureState& update(const Frame& frame);
    const GuidedCaptureState& state() const { return state_; }
    /// The views taken so far, in the order taken.
    const std::vector<TemplateView>& views() const { return views_; }
    /// Drops the views from `index` on (not view 0: that is a new capture): the caregiver turns
    /// the object back to view index-1 and on again.
    void retakeFrom(int index);

    /// The library of a finished capture, views ordered by turn in [0, 2 pi), each view's turn
    /// measured again against all the others (closedLoopMotions()). Throws
    /// std::logic_error before all k views are taken.
    TemplateLibrary library(const std::string& sourceName) const;

private:
    int findObject(const TabletopSegmentation& segmentation) const;
    void beginOnObject(const Frame& frame, const TabletopSegmentation& segmentation, int cluster);
    void followObject(const Frame& frame, const TabletopSegmentation& segmentation, int cluster);
    bool handInView(const CloudXYZRGB& cluster) const;
    /// Whether the object's centroid stayed put since the last frame; counts stillCount_.
    bool stillSince(const Eigen::Vector3f& centroid);
    /// Forgets the stillness so far: a hand, a lost object or a new view comes between.
    void restartStillness();
    void takeView(const Frame& frame, const TabletopSegmentation& segmentation, int cluster,
                  const TableMotion& motion);
    /// Moves the turntable frame onto the centre the views turned about and rebuilds the
    /// reference in it.
    void recentre();
    CloudXYZRGB inTurntableFrame(const CloudXYZRGB& cloud) const;
    /// The views' motions measured again against all the others, and the centre they turned
    /// about (turntable frame).
    struct ClosedLoop {
        std::vector<TableMotion> motions;  ///< about `centre`
        Eigen::Vector2d centre;
    };
    /// Rounds of measuring each view against all the other views, the centre placed again from
    /// the turns after each: while capturing, a view is measured against the ones before it
    /// only, which see less of the object and pull its turn towards them, and the centre comes
    /// from those turns.
    ClosedLoop closedLoopMotions() const;

    std::string name_;
    ObjectKind kind_;
    ParameterSet params_;
    GuidedCaptureSettings settings_;
    std::optional<cv::Point> objectPixel_;
    std::optional<Eigen::Isometry3d> cameraFromTurntable_;
    TurnReference reference_;
    std::vector<TemplateView> views_;
    std::vector<TableMotion> motions_;  ///< each view's motion from view 0
    double heightM_ = 0.0;  ///< the object's height and reach from the axis over the views taken
    double radiusM_ = 0.0;
    int stillCount_ = 0;
    bool centreKnown_ = false;  ///< the frame stands on the centre the views turned about
    std::optional<Eigen::Vector3f> lastCentroid_;
    std::vector<double> stillTurns_;  ///< the turns measured while the object stands still
    GuidedCaptureState state_;
};

}  // namespace lasergrasp::core
