#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkSmartPointer.h>
#include <QColor>
#include <QString>

#include "arm/ArmGeometry.h"
#include "params/ParameterTable.h"
#include "runtime/FrameResult.h"
#include "runtime/Worker.h"

namespace pcl::visualization {
class PCLVisualizer;
}
class vtkActor;
class vtkLineSource;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkSphereSource;
class vtkTextActor;

namespace lasergrasp::ui {

/// What a point of the cloud view is, for its colour.
enum class PointRole : unsigned char {
    Other,     ///< neither table nor object (outside the working range, unclustered)
    Table,     ///< within the plane inlier distance of the table plane
    Cluster,   ///< part of an object cluster that is not the selected one
    Selected,  ///< part of the cluster the determination chose (the locked object)
};

/// The role of each point of `cloud` (same order, same size) and, in `clusterOf`, the cluster
/// index of Cluster and Selected points (-1 for the others). Core decides the clusters: a point
/// belongs to the cluster that `clusterLabels` (core::clusterLabelImage of the frame: the same
/// rule the pose stage's points come from) gives the pixel it projects to; a point of no cluster
/// within `planeDistanceM` (cloud.plane.distance_m) of the table plane is Table. `selected` is
/// the determination's cluster or -1. Works on the organized display cloud and on the
/// segmentation's filtered cloud alike; points with NaN coordinates are Other.
std::vector<PointRole> classifyPoints(const core::CloudXYZRGB& cloud,
                                      const core::TabletopSegmentation& segmentation,
                                      const cv::Mat& clusterLabels, int selected,
                                      const core::CameraIntrinsics& intrinsics,
                                      double planeDistanceM, std::vector<int>* clusterOf = nullptr);

/// The 3D view of the current frame (camera frame, metres), drawn by a PCLVisualizer inside a
/// QVTKOpenGLNativeWidget, coloured by the table-top segmentation: the table plane faded,
/// each cluster in a palette colour, the locked object's cluster in the lock blue with larger
/// points and its centroid as a sphere drawn on top, and a text line with the segmentation and
/// determination status. When the result has a pose, the matched template is drawn at the
/// estimated pose over the object (orange, or red for a poor fit, on top of the cloud) and a
/// status line gives its library, template and fit. It shows either the frame's display cloud (raw)
/// or the cloud the plane was fit to (filtered: pass-through and voxel grid). The camera starts
/// behind the sensor, looking along +z with y down, so the cloud appears as in the image; an axis
/// marker shows the sensor. When the result has an arm (FrameResult::grasp), the arm is drawn at
/// its joints in grey (kinova-ros's meshes or generated shapes, loaded once on the first such
/// result) and the planned gripper, hand and open fingers, at the planned grasp in green when
/// feasible, red with the reason when not, with a line from the pre-grasp. Anti-aliasing is off
/// so that screenshots are reproducible. GUI thread only.
class CloudView : public QVTKOpenGLNativeWidget {
    Q_OBJECT
public:
    explicit CloudView(QWidget* parent = nullptr);
    ~CloudView() override;

    /// Shows a result's cloud coloured by its segmentation, replacing the previous one; null
    /// removes it. A result without segmentation shows its cloud in the camera's colours.
    void setResult(core::FrameResultPtr result);
    /// Filtered (true) or raw (false) cloud; redraws the current result.
    void setShowFiltered(bool filtered);
    /// Whether the filtered cloud is shown.
    bool showsFiltered() const { return showFiltered_; }
    /// Takes the cloud.* values that decide the points' roles from the next redraw on, and
    /// arm.mesh_dir, the arm's meshes (loaded again on the next result with an arm when it
    /// changed).
    void setParameters(const core::ParameterSet& params);
    /// Draws the arm (true, the default) or hides it; the planned gripper stays, since it is
    /// what the user confirms. Redraws the current result.
    void setShowArm(bool shown);
    /// Whether the arm is drawn when the result has one.
    bool showsArm() const { return showArm_; }

    /// Points shown (0 when none).
    std::size_t pointCount() const { return roles_.size(); }
    /// Role of each shown point, in the order of the shown cloud (display or filtered).
    const std::vector<PointRole>& pointRoles() const { return roles_; }
    /// The status text drawn over the view (empty when nothing is shown).
    QString statusText() const { return statusText_; }
    /// Template points drawn at the estimated pose (0 when there is no pose overlay).
    std::size_t templatePointCount() const { return templatePoints_; }
    /// The colour of the template overlay of a good fit.
    static const QColor kTemplateGood;
    /// The colour of the template overlay of a poor fit.
    static const QColor kTemplatePoor;
    /// Whether the arm is on show now (an arm in the result, Show arm on).
    bool armShown() const { return armShown_; }
    /// Whether the planned gripper is on show now (a plan in the result).
    bool plannedGripperShown() const { return gripperShown_; }
    /// The label drawn at the planned grasp ("feasible grasp" or the reason it is not).
    QString planLabelText() const { return planLabelText_; }
    /// What the arm's look was loaded from (ArmGeometry::status()); empty before the first arm.
    QString armGeometryStatus() const;
    /// The colour the arm's links are drawn in (lit, so shaded around it).
    static const QColor kArmGrey;
    /// Puts the camera back to the fixed start view.
    void resetCamera();

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

signals:
    /// A message for the log: where the arm's meshes came from, or why generated shapes are used.
    void logMessage(lasergrasp::core::MessageLevel level, const QString& text);

private:
    /// Loads the arm's look once (again after arm.mesh_dir changed) and builds its actors.
    void ensureArmGeometry();
    /// Places the arm and the planned gripper of `grasp` (none: hidden); returns the plan's
    /// status line for the text.
    QString showGrasp(const core::GraspResult* grasp);
    /// Rebuilds the cloud actors, the centroid marker and the text from result_.
    void redraw();
    /// Shows the matched template of `pose` (none when null) and returns its status line.
    QString showTemplate(const core::PoseResult* pose);
    void render();

    std::unique_ptr<pcl::visualization::PCLVisualizer> viewer_;
    vtkSmartPointer<vtkRenderer> overlay_;  ///< layer over the cloud: centroid marker and text
    vtkSmartPointer<vtkSphereSource> centroidSource_;
    vtkSmartPointer<vtkActor> centroidActor_;
    vtkSmartPointer<vtkPolyDataMapper> templateMapper_;
    vtkSmartPointer<vtkActor> templateActor_;
    vtkSmartPointer<vtkTextActor> text_;
    core::FrameResultPtr result_;
    cv::Mat clusterLabels_;      ///< core's cluster label image of result_, made once per result
    core::ParameterSet params_;  ///< the segmentation's, for the cluster labels
    bool showFiltered_ = false;
    std::vector<PointRole> roles_;
    std::size_t templatePoints_ = 0;
    QString statusText_;

    vtkSmartPointer<vtkRenderer> scene_;  ///< the cloud's renderer (layer 0)
    std::string meshDir_;                 ///< arm.mesh_dir
    std::optional<core::ArmGeometry> armGeometry_;
    std::string armGeometryDir_;  ///< the arm.mesh_dir armGeometry_ was loaded from
    /// One actor per link for the arm, and one per hand link for the planned gripper; their
    /// meshes are static, only their user matrices change from result to result.
    std::array<vtkSmartPointer<vtkActor>, core::kArmLinkCount> armActors_;
    std::vector<std::pair<core::ArmLink, vtkSmartPointer<vtkActor>>> gripperActors_;
    vtkSmartPointer<vtkLineSource> pregraspLine_;
    vtkSmartPointer<vtkActor> pregraspActor_;
    vtkSmartPointer<vtkTextActor> planLabel_;
    bool showArm_ = true;
    bool armShown_ = false;
    bool gripperShown_ = false;
    QString planLabelText_;
};

}  // namespace lasergrasp::ui
