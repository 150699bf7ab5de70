#include "ui/CaptureRing.h"

#include <algorithm>
#include <cmath>

#include <QPainter>

namespace lasergrasp::ui {

namespace {

constexpr int kHintHeightPx = 40;  ///< two lines of hint below the ring
constexpr double kDotRadiusPx = 9.0;

/// The point of the ring at `yawRad` (0 at the top, anticlockwise).
QPointF onRing(const QPointF& centre, double radius, double yawRad) {
    return centre + QPointF(-std::sin(yawRad) * radius, -std::cos(yawRad) * radius);
}

}  // namespace

CaptureRing::CaptureRing(QWidget* parent) : QWidget(parent) {
    setObjectName("captureRing");
    setMinimumSize(160, 160 + kHintHeightPx);
}

void CaptureRing::setState(const core::GuidedCaptureState& state) {
    state_ = state;
    setToolTip(QString::fromStdString(state.hint));
    update();
}

QSize CaptureRing::sizeHint() const {
    return {200, 200 + kHintHeightPx};
}

void CaptureRing::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    const QRectF ringArea(0, 0, width(), height() - kHintHeightPx);
    const QPointF centre = ringArea.center();
    const double radius = std::min(ringArea.width(), ringArea.height()) / 2.0 - kDotRadiusPx - 4;
    const QPalette& colours = palette();
    painter.setPen(QPen(colours.color(QPalette::Mid), 3));
    painter.drawEllipse(centre, radius, radius);
    // Target turns: ticks across the ring.
    painter.setPen(QPen(colours.color(QPalette::WindowText), 2));
    for (int i = 0; i < state_.k; ++i) {
        const double yaw = state_.targetYawRad(i);
        painter.drawLine(onRing(centre, radius - 8, yaw), onRing(centre, radius + 8, yaw));
    }
    // Where the object stands now.
    if (state_.currentYawRad) {
        painter.setPen(QPen(QColor(230, 140, 20), 3));
        painter.drawLine(centre, onRing(centre, radius, *state_.currentYawRad));
    }
    // The views taken, numbered.
    QFont numbers = font();
    numbers.setBold(true);
    painter.setFont(numbers);
    for (std::size_t i = 0; i < state_.capturedYawsRad.size(); ++i) {
        const QPointF at = onRing(centre, radius, state_.capturedYawsRad[i]);
        painter.setPen(Qt::NoPen);
        painter.setBrush(QColor(40, 150, 70));
        painter.drawEllipse(at, kDotRadiusPx, kDotRadiusPx);
        painter.setPen(Qt::white);
        painter.drawText(QRectF(at.x() - kDotRadiusPx, at.y() - kDotRadiusPx, 2 * kDotRadiusPx,
                                2 * kDotRadiusPx),
                         Qt::AlignCenter, QString::number(i + 1));
    }
    painter.setPen(colours.color(QPalette::WindowText));
    painter.drawText(QRectF(centre.x() - radius, centre.y() - 12, 2 * radius, 24), Qt::AlignCenter,
                     tr("%1 of %2").arg(state_.capturedYawsRad.size()).arg(state_.k));
    painter.setFont(font());
    painter.drawText(QRectF(0, height() - kHintHeightPx, width(), kHintHeightPx),
                     Qt::AlignCenter | Qt::TextWordWrap, QString::fromStdString(state_.hint));
}

}  // namespace lasergrasp::ui
