#pragma once

#include <memory>

#include <QVTKOpenGLNativeWidget.h>

#include "pipeline/FrameResult.h"

namespace pcl::visualization {
class PCLVisualizer;
}

namespace lasergrasp::ui {

/// The 3D view of the current frame's coloured cloud (camera frame, metres), drawn by a
/// PCLVisualizer inside a QVTKOpenGLNativeWidget. The camera starts behind the sensor, looking
/// along +z with y down, so the cloud appears as in the image; an axis marker shows the sensor.
/// Anti-aliasing is off so that screenshots are reproducible. GUI thread only.
class CloudView : public QVTKOpenGLNativeWidget {
    Q_OBJECT
public:
    explicit CloudView(QWidget* parent = nullptr);
    ~CloudView() override;

    /// Shows a cloud, replacing the previous one; null removes it.
    void setCloud(core::CloudXYZRGBConstPtr cloud);
    /// Points of the cloud shown (0 when none).
    std::size_t pointCount() const;
    /// Puts the camera back to the fixed start view.
    void resetCamera();

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

private:
    void render();

    std::unique_ptr<pcl::visualization::PCLVisualizer> viewer_;
    core::CloudXYZRGBConstPtr cloud_;
};

}  // namespace lasergrasp::ui
