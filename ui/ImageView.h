#pragma once

#include <optional>

#include <QImage>
#include <QPointF>
#include <QStringList>
#include <QTransform>
#include <QWidget>

#include "ui/DetectionOverlay.h"

namespace lasergrasp::ui {

/// The live colour image, scaled to fit with its aspect ratio kept, with the detections and the
/// lock drawn over it (DetectionOverlay: yellow frames, the locked one blue, the laser marker,
/// the lock status bar under the image), a text overlay in the top-left corner (rate, latency)
/// and a message when there is no image or the source failed.
/// Moving the mouse over the image reports the image pixel under the cursor (that is how the
/// user aims the simulated laser).
class ImageView : public QWidget {
    Q_OBJECT
public:
    explicit ImageView(QWidget* parent = nullptr);

    /// Shows a new image (the view keeps a shallow, implicitly shared copy).
    void setImage(const QImage& image);
    /// Lines drawn in the overlay box; an empty list hides the box.
    void setOverlayLines(const QStringList& lines);
    /// Centred when there is no image, as a banner at the bottom otherwise; empty hides it.
    void setMessage(const QString& text);
    /// The detections and lock of the shown image (their boxes are in its pixels).
    void setDetections(const core::Detections& detections, const core::LockState& lock);

    const QImage& image() const { return image_; }
    const QString& message() const { return message_; }
    /// The lock status shown in the bar under the image ("locked: cup 0.93"); empty when none.
    QString lockStatus() const { return detections_.statusText(); }

    /// Maps image coordinates (pixel i spans [i, i+1)) to widget coordinates. Everything drawn
    /// on the image (the image itself, the detection frames) goes through this transform.
    QTransform imageToWidget() const;
    /// The image pixel under a widget position, in OpenCV's convention (pixel centres at integer
    /// coordinates); nullopt outside the image or when there is none.
    std::optional<QPointF> widgetToImage(const QPointF& widgetPos) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

signals:
    /// The mouse moved over image pixel `pixel` (OpenCV convention, see widgetToImage).
    void imagePointHovered(const QPointF& pixel);
    /// The left button was pressed over image pixel `pixel` (the labelling aid marks the dot).
    void imagePointClicked(const QPointF& pixel);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;

private:
    /// The image's rectangle in widget coordinates.
    QRectF imageArea() const;
    void paintOverlay(QPainter& painter) const;
    void paintMessage(QPainter& painter) const;

    QImage image_;
    DetectionOverlay detections_;
    QStringList overlay_;
    QString message_;
};

}  // namespace lasergrasp::ui
