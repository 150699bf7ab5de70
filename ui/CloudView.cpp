#include "ui/CloudView.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <QVTKInteractor.h>
#include <pcl/point_types.h>
#include <pcl/visualization/pcl_visualizer.h>
#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLineSource.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <QStringList>

#include "cloud/ClusterPixels.h"
#include "ui/DetectionOverlay.h"
#include "ui/GraspPanel.h"

namespace lasergrasp::ui {

namespace {
const char* const kCloudId = "frame";
const char* const kSelectedId = "selected";
/// Screen pixels: fills the gaps of a stride-2 display cloud; the filtered cloud, a voxel grid,
/// is sparser on screen and gets larger points.
constexpr double kPointSize = 2.0;
constexpr double kFilteredPointSize = 3.0;
constexpr double kSelectedExtraSize = 2.0;  ///< the locked object's points stand out
/// The template's points are sparser than the object's (a voxel grid): larger, so that the
/// overlay reads as a surface.
constexpr double kTemplatePointSize = kPointSize + kSelectedExtraSize + 1.0;
constexpr double kCentroidRadiusM = 0.007;
constexpr int kFontSize = 13;
constexpr int kApproxGlyphWidthPx = 7;  ///< VTK's Arial at kFontSize, for wrapping
/// Vertical view angle of the Xtion-like camera (2 atan(240 / 570)), so that the 3D view frames
/// the scene as the image does.
constexpr double kViewAngleDeg = 45.7;

using Rgb = std::array<int, 3>;
/// Table points are blended toward this grey so that the objects stand out.
constexpr Rgb kFadeGrey{80, 82, 88};
constexpr double kFadeKeep = 0.3;  ///< share of the camera's colour a table point keeps
/// Saturated colours far from the lock blue, which only the locked object may wear.
constexpr std::array<Rgb, 8> kPalette{{{230, 159, 0},
                                       {0, 170, 120},
                                       {240, 228, 66},
                                       {213, 94, 0},
                                       {204, 121, 167},
                                       {150, 220, 60},
                                       {220, 60, 220},
                                       {0, 200, 200}}};
/// The centroid marker: white shows on the lock blue and on the faded table alike.
constexpr double kCentroidColour[3] = {1.0, 1.0, 1.0};

/// A flat palette colour would hide the object's shape; the camera's brightness keeps it.
void shade(pcl::PointXYZRGB& p, const Rgb& colour) {
    const double luminance = (0.299 * p.r + 0.587 * p.g + 0.114 * p.b) / 255.0;
    const double factor = 0.6 + 0.4 * luminance;
    p.r = static_cast<std::uint8_t>(colour[0] * factor);
    p.g = static_cast<std::uint8_t>(colour[1] * factor);
    p.b = static_cast<std::uint8_t>(colour[2] * factor);
}

void fade(pcl::PointXYZRGB& p) {
    const auto mix = [](std::uint8_t own, int grey) {
        return static_cast<std::uint8_t>(kFadeKeep * own + (1.0 - kFadeKeep) * grey);
    };
    p.r = mix(p.r, kFadeGrey[0]);
    p.g = mix(p.g, kFadeGrey[1]);
    p.b = mix(p.b, kFadeGrey[2]);
}

/// The hand links drawn for the planned gripper (handLinkPoses() places only these).
constexpr std::array<core::ArmLink, 7> kGripperLinks{
    core::ArmLink::Hand,      core::ArmLink::Proximal0, core::ArmLink::Proximal1,
    core::ArmLink::Proximal2, core::ArmLink::Distal0,   core::ArmLink::Distal1,
    core::ArmLink::Distal2};
constexpr double kPregraspLineWidth = 2.0;

/// A link mesh as VTK polygons with its vertex normals, for smooth shading.
vtkSmartPointer<vtkPolyData> toPolyData(const core::Mesh& mesh) {
    vtkNew<vtkPoints> points;
    points->SetNumberOfPoints(vtkIdType(mesh.vertices.size()));
    vtkNew<vtkFloatArray> normals;
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(vtkIdType(mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        points->SetPoint(vtkIdType(i), mesh.vertices[i].x(), mesh.vertices[i].y(),
                         mesh.vertices[i].z());
        if (i < mesh.normals.size()) normals->SetTuple(vtkIdType(i), mesh.normals[i].data());
    }
    vtkNew<vtkCellArray> triangles;
    for (const Eigen::Vector3i& t : mesh.triangles) {
        const vtkIdType ids[3] = {t.x(), t.y(), t.z()};
        triangles->InsertNextCell(3, ids);
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points);
    data->SetPolys(triangles);
    if (mesh.normals.size() == mesh.vertices.size()) data->GetPointData()->SetNormals(normals);
    return data;
}

/// Puts `pose` into the actor's user matrix, in place: the mesh stays, only the matrix changes.
void place(vtkActor& actor, const Eigen::Isometry3d& pose) {
    vtkMatrix4x4* m = actor.GetUserMatrix();
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) m->SetElement(r, c, pose.matrix()(r, c));
    }
    m->Modified();
}

/// A lit actor of one colour with its own user matrix.
vtkSmartPointer<vtkActor> meshActor(const QColor& colour) {
    auto actor = vtkSmartPointer<vtkActor>::New();
    vtkNew<vtkPolyDataMapper> mapper;
    actor->SetMapper(mapper);
    vtkNew<vtkMatrix4x4> matrix;
    actor->SetUserMatrix(matrix);
    actor->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
    actor->GetProperty()->SetSpecular(0.2);
    actor->VisibilityOff();
    return actor;
}

void setColour(vtkActor& actor, const QColor& colour) {
    actor.GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
}

/// Word-wraps `text` to lines of at most `maxChars` characters (a longer word stays whole).
QStringList wrap(const QString& text, int maxChars) {
    QStringList lines;
    QString line;
    for (const QString& word : text.split(' ', Qt::SkipEmptyParts)) {
        if (!line.isEmpty() && line.size() + 1 + word.size() > maxChars) {
            lines << line;
            line.clear();
        }
        line += (line.isEmpty() ? QString() : QStringLiteral(" ")) + word;
    }
    if (!line.isEmpty()) lines << line;
    return lines;
}
}  // namespace

std::vector<PointRole> classifyPoints(const core::CloudXYZRGB& cloud,
                                      const core::TabletopSegmentation& segmentation,
                                      const cv::Mat& clusterLabels, int selected,
                                      const core::CameraIntrinsics& intrinsics,
                                      double planeDistanceM, std::vector<int>* clusterOf) {
    std::vector<PointRole> roles(cloud.size(), PointRole::Other);
    if (clusterOf) clusterOf->assign(cloud.size(), -1);
    if (!segmentation.planeFound || intrinsics.width <= 0 || intrinsics.height <= 0) return roles;
    const bool labelled = clusterLabels.type() == CV_32SC1 &&
                          clusterLabels.cols == intrinsics.width &&
                          clusterLabels.rows == intrinsics.height;
    const Eigen::Vector3f normal = segmentation.plane.head<3>();
    const float offset = segmentation.plane[3];
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3f p = cloud.points[i].getVector3fMap();
        if (!p.allFinite() || !(p.z() > 0.0f)) continue;
        const Eigen::Vector2d uv = intrinsics.project(p.cast<double>());
        const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
        const int label = labelled && intrinsics.contains(u, v) ? clusterLabels.at<int>(v, u) : 0;
        if (label > 0) {
            roles[i] = label - 1 == selected ? PointRole::Selected : PointRole::Cluster;
            if (clusterOf) (*clusterOf)[i] = label - 1;
        } else if (std::abs(normal.dot(p) + offset) <= planeDistanceM) {
            roles[i] = PointRole::Table;
        }
    }
    return roles;
}

// Far from the lock blue and from each other; drawn flat (no lighting), so exact in screenshots.
const QColor CloudView::kTemplateGood(255, 140, 0);
const QColor CloudView::kTemplatePoor(255, 0, 80);
const QColor CloudView::kArmGrey(150, 154, 162);

CloudView::CloudView(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    window->SetMultiSamples(0);  // anti-aliasing would make screenshots differ between GPUs
    window->SetNumberOfLayers(2);
    setRenderWindow(window);
    vtkNew<vtkRenderer> renderer;
    window->AddRenderer(renderer);
    scene_ = renderer.GetPointer();
    viewer_ = std::make_unique<pcl::visualization::PCLVisualizer>(renderer, renderWindow(), "cloud",
                                                                  /*create_interactor=*/false);
    viewer_->setupInteractor(interactor(), renderWindow());
    viewer_->setShowFPS(false);  // the window shows the pipeline's rate; this one is run-dependent
    viewer_->setBackgroundColor(0.118, 0.122, 0.133);
    viewer_->addCoordinateSystem(0.08, "sensor");

    // The centroid lies inside the object, behind its visible surface: drawn in a layer of its
    // own, with the cloud's camera, it stays in sight. The layer takes no interaction, so the
    // mouse still moves the cloud's camera.
    overlay_ = vtkSmartPointer<vtkRenderer>::New();
    overlay_->SetLayer(1);
    overlay_->InteractiveOff();
    overlay_->SetActiveCamera(renderer->GetActiveCamera());
    window->AddRenderer(overlay_);
    centroidSource_ = vtkSmartPointer<vtkSphereSource>::New();
    centroidSource_->SetRadius(kCentroidRadiusM);
    centroidSource_->SetThetaResolution(16);
    centroidSource_->SetPhiResolution(16);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(centroidSource_->GetOutputPort());
    centroidActor_ = vtkSmartPointer<vtkActor>::New();
    centroidActor_->SetMapper(mapper);
    centroidActor_->GetProperty()->SetColor(kCentroidColour[0], kCentroidColour[1],
                                            kCentroidColour[2]);
    centroidActor_->VisibilityOff();
    overlay_->AddActor(centroidActor_);
    // The template lies on the object's surface: in the overlay layer it shows over the
    // object's points rather than fighting them for depth.
    templateMapper_ = vtkSmartPointer<vtkPolyDataMapper>::New();
    templateActor_ = vtkSmartPointer<vtkActor>::New();
    templateActor_->SetMapper(templateMapper_);
    templateActor_->GetProperty()->LightingOff();
    templateActor_->GetProperty()->SetPointSize(kTemplatePointSize);
    templateActor_->VisibilityOff();
    overlay_->AddActor(templateActor_);
    text_ = vtkSmartPointer<vtkTextActor>::New();
    vtkTextProperty* style = text_->GetTextProperty();
    style->SetFontSize(kFontSize);
    style->SetColor(0.9, 0.9, 0.9);
    style->SetBackgroundColor(0.0, 0.0, 0.0);
    style->SetBackgroundOpacity(0.55);
    style->SetVerticalJustificationToTop();
    text_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text_->GetPositionCoordinate()->SetValue(0.012, 0.985);
    text_->VisibilityOff();
    overlay_->AddActor2D(text_);

    // The arm and the planned gripper share the cloud's depth: the hand disappears into the
    // object as it does in the world.
    for (auto& actor : armActors_) {
        actor = meshActor(kArmGrey);
        scene_->AddActor(actor);
    }
    for (const core::ArmLink link : kGripperLinks) {
        gripperActors_.emplace_back(link, meshActor(GraspPanel::kFeasible));
        scene_->AddActor(gripperActors_.back().second);
    }
    pregraspLine_ = vtkSmartPointer<vtkLineSource>::New();
    vtkNew<vtkPolyDataMapper> lineMapper;
    lineMapper->SetInputConnection(pregraspLine_->GetOutputPort());
    pregraspActor_ = vtkSmartPointer<vtkActor>::New();
    pregraspActor_->SetMapper(lineMapper);
    pregraspActor_->GetProperty()->SetLineWidth(kPregraspLineWidth);
    pregraspActor_->GetProperty()->LightingOff();
    pregraspActor_->VisibilityOff();
    scene_->AddActor(pregraspActor_);
    // The reason must stay readable whatever stands in front of the grasp: in the overlay.
    planLabel_ = vtkSmartPointer<vtkTextActor>::New();
    vtkTextProperty* labelStyle = planLabel_->GetTextProperty();
    labelStyle->SetFontSize(kFontSize);
    labelStyle->SetBold(true);
    labelStyle->SetBackgroundColor(0.0, 0.0, 0.0);
    labelStyle->SetBackgroundOpacity(0.6);
    labelStyle->SetVerticalJustificationToBottom();
    planLabel_->GetPositionCoordinate()->SetCoordinateSystemToWorld();
    planLabel_->VisibilityOff();
    overlay_->AddActor2D(planLabel_);
    resetCamera();
}

CloudView::~CloudView() = default;

void CloudView::setResult(core::FrameResultPtr result) {
    result_ = std::move(result);
    // The cluster labels cost a nearest-neighbour search per object pixel: once per result, not
    // at every redraw (the view toggles redraw the same result).
    clusterLabels_ = result_ && result_->frame && result_->segmentation
                         ? core::clusterLabelImage(*result_->frame, *result_->segmentation, params_)
                         : cv::Mat();
    redraw();
}

void CloudView::setShowFiltered(bool filtered) {
    if (filtered == showFiltered_) return;
    showFiltered_ = filtered;
    redraw();
}

void CloudView::setParameters(const core::ParameterSet& params) {
    params_ = params;
    meshDir_ = params.get(core::param::arm_mesh_dir);
}

void CloudView::setShowArm(bool shown) {
    if (shown == showArm_) return;
    showArm_ = shown;
    redraw();
}

QString CloudView::armGeometryStatus() const {
    return armGeometry_ ? QString::fromStdString(armGeometry_->status()) : QString();
}

void CloudView::ensureArmGeometry() {
    if (armGeometry_ && armGeometryDir_ == meshDir_) return;
    // About 0.2 s for the STL files: once, on the first result with an arm, not per frame.
    armGeometry_ = core::ArmGeometry::load(meshDir_);
    armGeometryDir_ = meshDir_;
    std::array<vtkSmartPointer<vtkPolyData>, core::kArmLinkCount> meshes;
    for (const core::ArmLink link : core::allArmLinks()) {
        meshes[std::size_t(link)] = toPolyData(armGeometry_->mesh(link));
        static_cast<vtkPolyDataMapper*>(armActors_[std::size_t(link)]->GetMapper())
            ->SetInputData(meshes[std::size_t(link)]);
    }
    for (const auto& [link, actor] : gripperActors_) {
        static_cast<vtkPolyDataMapper*>(actor->GetMapper())
            ->SetInputData(meshes[std::size_t(link)]);
    }
    const QString status = QString::fromStdString(armGeometry_->status());
    emit logMessage(
        armGeometry_->meshesLoaded() ? core::MessageLevel::Info : core::MessageLevel::Warning,
        tr("Arm look: %1").arg(status));
}

QString CloudView::showGrasp(const core::GraspResult* grasp) {
    armShown_ = grasp && showArm_;
    const core::GraspPlan* plan = grasp && grasp->plan ? &*grasp->plan : nullptr;
    gripperShown_ = plan != nullptr;
    if (grasp) ensureArmGeometry();
    if (armShown_) {
        const core::ArmLinkPoses poses = core::armLinkPoses(grasp->arm);
        for (const core::ArmLink link : core::allArmLinks()) {
            place(*armActors_[std::size_t(link)], grasp->cameraFromArmBase * poses[link]);
        }
    }
    for (const auto& actor : armActors_) actor->SetVisibility(armShown_);
    planLabelText_.clear();
    if (plan) {
        const QColor& colour = plan->feasible ? GraspPanel::kFeasible : GraspPanel::kInfeasible;
        const core::ArmLinkPoses hand = core::handLinkPoses(plan->grasp, core::FingerClosure{});
        for (const auto& [link, actor] : gripperActors_) {
            place(*actor, plan->cameraFromArmBase * hand[link]);
            setColour(*actor, colour);
        }
        const Eigen::Vector3d at = plan->cameraFromArmBase * plan->grasp.translation();
        const Eigen::Vector3d from = plan->cameraFromArmBase * plan->pregrasp.translation();
        pregraspLine_->SetPoint1(from.data());
        pregraspLine_->SetPoint2(at.data());
        setColour(*pregraspActor_, colour);
        planLabelText_ = plan->feasible
                             ? tr("feasible grasp")
                             : tr("not feasible: %1").arg(QString::fromStdString(plan->reason));
        planLabel_->SetInput(planLabelText_.toUtf8().constData());
        planLabel_->GetTextProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
        // Beside the pre-grasp end of the line, clear of the hand drawn at the grasp.
        planLabel_->GetPositionCoordinate()->SetValue(from.x(), from.y(), from.z());
    }
    for (const auto& [link, actor] : gripperActors_) actor->SetVisibility(gripperShown_);
    pregraspActor_->SetVisibility(gripperShown_);
    planLabel_->SetVisibility(gripperShown_);
    if (!grasp || grasp->planStatus.empty()) return {};
    return tr("grasp: %1").arg(QString::fromStdString(grasp->planStatus));
}

void CloudView::redraw() {
    // Replaced rather than updated: PCL 1.13's updatePointCloud casts the actor's
    // vtkDataSetMapper to vtkPolyDataMapper (undefined behaviour that UBSan reports).
    viewer_->removePointCloud(kCloudId);
    viewer_->removePointCloud(kSelectedId);
    centroidActor_->VisibilityOff();
    templateActor_->VisibilityOff();
    templatePoints_ = 0;
    text_->VisibilityOff();
    roles_.clear();
    statusText_.clear();
    if (!result_) {
        showGrasp(nullptr);
        render();
        return;
    }
    const core::TabletopSegmentation* segmentation = result_->segmentation.get();
    const core::CloudXYZRGBConstPtr shown =
        showFiltered_ ? (segmentation ? segmentation->filtered : nullptr) : result_->cloud;
    const int selected = result_->determination.cluster;
    std::vector<int> clusterOf;
    if (shown && segmentation && result_->frame) {
        roles_ = classifyPoints(*shown, *segmentation, clusterLabels_, selected,
                                result_->frame->intrinsics,
                                params_.get(core::param::cloud_plane_distance_m), &clusterOf);
    } else if (shown) {
        roles_.assign(shown->size(), PointRole::Other);
    }

    if (shown) {
        auto rest = std::make_shared<core::CloudXYZRGB>();
        auto picked = std::make_shared<core::CloudXYZRGB>();
        rest->reserve(shown->size());
        for (std::size_t i = 0; i < shown->size(); ++i) {
            pcl::PointXYZRGB p = shown->points[i];
            if (!p.getVector3fMap().allFinite()) continue;
            switch (roles_[i]) {
                case PointRole::Table:
                    fade(p);
                    break;
                case PointRole::Cluster:
                    shade(p, kPalette[std::size_t(clusterOf[i]) % kPalette.size()]);
                    break;
                case PointRole::Selected:
                    shade(p, {DetectionOverlay::kLocked.red(), DetectionOverlay::kLocked.green(),
                              DetectionOverlay::kLocked.blue()});
                    break;
                case PointRole::Other:
                    break;
            }
            (roles_[i] == PointRole::Selected ? picked : rest)->push_back(p);
        }
        const double size = showFiltered_ ? kFilteredPointSize : kPointSize;
        const std::pair<const char*, core::CloudXYZRGBConstPtr> parts[] = {{kCloudId, rest},
                                                                           {kSelectedId, picked}};
        for (const auto& [id, part] : parts) {
            if (part->empty()) continue;
            const pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB> colours(
                part);
            viewer_->addPointCloud<pcl::PointXYZRGB>(part, colours, id);
            viewer_->setPointCloudRenderingProperties(
                pcl::visualization::PCL_VISUALIZER_POINT_SIZE,
                id == kSelectedId ? size + kSelectedExtraSize : size, id);
        }
    }

    if (segmentation && result_->determination.found() &&
        std::size_t(selected) < segmentation->clusters.size()) {
        const Eigen::Vector3f& c = segmentation->clusters[std::size_t(selected)].centroid;
        centroidSource_->SetCenter(c.x(), c.y(), c.z());
        centroidActor_->VisibilityOn();
    }

    QString title =
        showFiltered_ ? tr("Filtered cloud (pass-through)") : tr("Raw cloud");
    if (segmentation) {
        title += QStringLiteral(": ") + QString::fromStdString(segmentation->status);
    } else if (!result_->ok()) {
        title += QStringLiteral(": ") + QString::fromStdString(result_->error);
    }
    QStringList lines{title};
    if (segmentation && !result_->determination.status.empty()) {
        lines << QString::fromStdString(result_->determination.status);
    }
    if (const QString pose = showTemplate(result_->pose.get()); !pose.isEmpty()) lines << pose;
    if (const QString grasp = showGrasp(result_->grasp.get()); !grasp.isEmpty()) lines << grasp;
    const int maxChars = std::max(24, width() / kApproxGlyphWidthPx);
    QStringList wrapped;
    for (const QString& line : lines) wrapped << wrap(line, maxChars);
    statusText_ = wrapped.join('\n');
    text_->SetInput(statusText_.toUtf8().constData());
    text_->VisibilityOn();
    render();
}

QString CloudView::showTemplate(const core::PoseResult* pose) {
    if (!pose) return {};
    const core::PoseEstimate& e = pose->estimate;
    const QString library = QString::fromStdString(pose->library);
    if (!e.found || !pose->matchedTemplate) {
        return tr("pose: %1: no fit (%2)").arg(library, QString::fromStdString(e.status));
    }
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> vertices;
    for (const auto& p : pose->matchedTemplate->points) {
        if (!p.getVector3fMap().allFinite()) continue;
        const vtkIdType id = points->InsertNextPoint(p.x, p.y, p.z);
        vertices->InsertNextCell(1, &id);
    }
    vtkNew<vtkPolyData> templateCloud;
    templateCloud->SetPoints(points);
    templateCloud->SetVerts(vertices);
    templateMapper_->SetInputData(templateCloud);
    const QColor& colour = e.good ? kTemplateGood : kTemplatePoor;
    templateActor_->GetProperty()->SetColor(colour.redF(), colour.greenF(), colour.blueF());
    templatePoints_ = std::size_t(points->GetNumberOfPoints());
    templateActor_->SetVisibility(templatePoints_ > 0);
    return tr("pose: %1 template %2 of %3, RMSE %4 mm, inliers %5% (%6)")
        .arg(library)
        .arg(e.templateIndex + 1)
        .arg(e.coarse.distances.size())
        .arg(e.precise.inlierRmseM * 1000.0, 0, 'f', 2)
        .arg(e.precise.inlierRatio * 100.0, 0, 'f', 0)
        .arg(e.good ? tr("good fit") : tr("poor fit"));
}

void CloudView::resetCamera() {
    // Behind and slightly above the sensor, looking along +z with y down: the cloud appears as
    // in the image, the sensor's axis marker stays in view and the table's depth shows.
    viewer_->setCameraPosition(0.0, -0.15, -0.45, 0.0, 0.05, 0.8, 0.0, -1.0, 0.0);
    viewer_->setCameraFieldOfView(kViewAngleDeg * M_PI / 180.0);
    viewer_->setCameraClipDistances(0.01, 20.0);
    render();
}

void CloudView::render() {
    // Before the widget's OpenGL context exists VTK cannot render; paintGL() will, once shown.
    if (isValid()) {
        renderWindow()->Render();
    } else {
        update();
    }
}

QSize CloudView::sizeHint() const {
    return {640, 480};
}

QSize CloudView::minimumSizeHint() const {
    return {320, 240};
}

}  // namespace lasergrasp::ui
