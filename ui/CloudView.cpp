#include "ui/CloudView.h"

#include <QVTKInteractor.h>
#include <pcl/point_types.h>
#include <pcl/visualization/pcl_visualizer.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

namespace lasergrasp::ui {

namespace {
const char* const kCloudId = "frame";
constexpr double kPointSize = 2.0;  ///< screen pixels; fills the gaps of a stride-2 cloud
/// Vertical view angle of the Xtion-like camera (2 atan(240 / 570)), so that the 3D view frames
/// the scene as the image does.
constexpr double kViewAngleDeg = 45.7;
}  // namespace

CloudView::CloudView(QWidget* parent) : QVTKOpenGLNativeWidget(parent) {
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    window->SetMultiSamples(0);  // anti-aliasing would make screenshots differ between GPUs
    setRenderWindow(window);
    vtkNew<vtkRenderer> renderer;
    window->AddRenderer(renderer);
    viewer_ = std::make_unique<pcl::visualization::PCLVisualizer>(renderer, renderWindow(), "cloud",
                                                                  /*create_interactor=*/false);
    viewer_->setupInteractor(interactor(), renderWindow());
    viewer_->setShowFPS(false);  // the window shows the pipeline's rate; this one is run-dependent
    viewer_->setBackgroundColor(0.118, 0.122, 0.133);
    viewer_->addCoordinateSystem(0.08, "sensor");
    resetCamera();
}

CloudView::~CloudView() = default;

void CloudView::setCloud(core::CloudXYZRGBConstPtr cloud) {
    cloud_ = std::move(cloud);
    // Replaced rather than updated: PCL 1.13's updatePointCloud casts the actor's
    // vtkDataSetMapper to vtkPolyDataMapper (undefined behaviour that UBSan reports).
    viewer_->removePointCloud(kCloudId);
    if (cloud_) {
        const pcl::visualization::PointCloudColorHandlerRGBField<pcl::PointXYZRGB> colors(cloud_);
        viewer_->addPointCloud<pcl::PointXYZRGB>(cloud_, colors, kCloudId);
        viewer_->setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE,
                                                  kPointSize, kCloudId);
    }
    render();
}

std::size_t CloudView::pointCount() const {
    return cloud_ ? cloud_->size() : 0;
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
