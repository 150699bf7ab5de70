#pragma once

#include <QColor>
#include <QFont>
#include <QRectF>
#include <QString>
#include <QTransform>

#include "vision/Detection.h"
#include "vision/LockTracker.h"

class QPainter;

namespace lasergrasp::ui {

/// What the detection and lock stages found, drawn over the live image: every object box in
/// yellow, the locked object's box in blue and thicker, a tag with label and score on each
/// (placed so that tags do not hide each other where there is room), the dwell progress of the
/// object the laser is on (a thin blue line growing around its box), a green ring with cross
/// hairs on the laser dot, and the lock status as a bar under the image. A plain value with
/// paint functions, so ImageView stays about the image and tests can draw it.
class DetectionOverlay {
public:
    static inline const QColor kDetected{255, 204, 0};  ///< yellow: an object was detected
    static inline const QColor kLocked{0, 102, 255};    ///< blue: the object the laser locked
    /// Green: against the red dot, the beige table and the blue frame alike.
    static inline const QColor kLaser{0, 230, 118};
    static inline const QColor kNeutral{58, 61, 66};  ///< status bar while nothing is locked
    static constexpr int kDetectedPenPx = 2;
    static constexpr int kLockedPenPx = 4;
    static constexpr int kDwellPenPx = 2;
    /// Gap between an object's frame and its dwell progress line, so both stay visible.
    static constexpr int kDwellOffsetPx = 3;

    /// Replaces what is drawn.
    void setResult(const core::Detections& detections, const core::LockState& lock);

    /// The lock's status line ("locked: cup 0.93", "laser on the table"); empty hides the bar.
    QString statusText() const { return QString::fromStdString(lock_.status); }
    /// Whether an object is locked (its box is drawn blue).
    bool locked() const { return lock_.locked && lock_.target.has_value(); }

    /// Draws boxes, tags and the laser marker. The painter works in widget pixels (so pens and
    /// text keep their size at any zoom); `imageToWidget` maps image coordinates (pixel i spans
    /// [i, i+1)) to them.
    void paint(QPainter& painter, const QTransform& imageToWidget) const;
    /// Where the status bar goes: right under the image when `bounds` leaves room for it, over
    /// the image's bottom edge otherwise. Null when there is no status.
    QRectF statusRect(const QRectF& imageArea, const QRectF& bounds, const QFont& base) const;
    /// Draws the status bar at statusRect(): blue while locked, neutral otherwise.
    void paintStatus(QPainter& painter, const QRectF& imageArea, const QRectF& bounds) const;

private:
    bool isTarget(const core::Detection& object) const;
    void paintDwell(QPainter& painter, const QRectF& box) const;

    core::Detections detections_;
    core::LockState lock_;
};

}  // namespace lasergrasp::ui
