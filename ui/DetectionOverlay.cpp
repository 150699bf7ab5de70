#include "ui/DetectionOverlay.h"

#include <algorithm>
#include <optional>
#include <vector>

#include <QFontMetrics>
#include <QPainter>
#include <QPolygonF>

namespace lasergrasp::ui {

namespace {

constexpr int kTagFontPx = 11;
constexpr int kTagPaddingPx = 3;
constexpr int kStatusFontPx = 15;
constexpr int kStatusPaddingPx = 5;
constexpr double kLaserMinRadiusPx = 7.0;
constexpr double kLaserTickPx = 6.0;  ///< cross-hair ticks outside the ring, off the dot itself

QRectF toQRect(const cv::Rect2f& box) {
    return QRectF(box.x, box.y, box.width, box.height);
}

/// Both name the same box: the lock's target and candidate are copies of detections.
bool sameDetection(const core::Detection& a, const core::Detection& b) {
    return a.box == b.box && a.kind == b.kind;
}

/// Black on light tags (yellow, green), white on dark ones (blue), by Rec. 601 luma.
QColor textColourOn(const QColor& background) {
    const double luma =
        0.299 * background.red() + 0.587 * background.green() + 0.114 * background.blue();
    return luma > 128.0 ? QColor(Qt::black) : QColor(Qt::white);
}

QString tagText(const core::Detection& detection) {
    return QStringLiteral("%1 %2")
        .arg(QString::fromStdString(detection.label()))
        .arg(double(detection.score), 0, 'f', 2);
}

/// The size of a tag showing `text` in the painter's font.
QRectF tagSize(const QPainter& painter, const QString& text) {
    const QFontMetrics metrics(painter.font());
    return QRectF(0, 0, metrics.horizontalAdvance(text) + 2 * kTagPaddingPx, metrics.height());
}

/// A text on a filled rectangle, next to what it names.
struct Tag {
    QRectF rect;
    QString text;
    QColor background;
};

/// `rect` moved inside `bounds` where it would leave them.
QRectF keptInside(QRectF rect, const QRectF& bounds) {
    if (rect.right() > bounds.right()) rect.moveRight(bounds.right());
    if (rect.left() < bounds.left()) rect.moveLeft(bounds.left());
    if (rect.bottom() > bounds.bottom()) rect.moveBottom(bounds.bottom());
    if (rect.top() < bounds.top()) rect.moveTop(bounds.top());
    return rect;
}

/// Adds a tag at the first of `places` (in order of preference) that overlaps no tag placed
/// before it, or at the first when all do: neighbouring objects are often closer than a tag is
/// wide, and a tag hidden under the next one is unreadable.
void placeTag(std::vector<Tag>& tags, const std::vector<QRectF>& places, const QString& text,
              const QColor& background, const QRectF& bounds) {
    QRectF chosen = keptInside(places.front(), bounds);
    for (const QRectF& place : places) {
        const QRectF candidate = keptInside(place, bounds);
        const bool free = std::none_of(tags.begin(), tags.end(), [&](const Tag& tag) {
            return tag.rect.intersects(candidate);
        });
        if (free) {
            chosen = candidate;
            break;
        }
    }
    tags.push_back({chosen, text, background});
}

/// Places the tag of a box framed with a pen of `penPx`: on its top edge, flush with its outer
/// left side; else under its bottom edge; else inside its top-left corner.
void placeBoxTag(std::vector<Tag>& tags, const QPainter& painter, const QRectF& box, int penPx,
                 const QString& text, const QColor& background, const QRectF& bounds) {
    const QRectF size = tagSize(painter, text);
    const double halfPen = penPx / 2.0;
    QRectF above = size, below = size, inside = size;
    above.moveBottomLeft(QPointF(box.left() - halfPen, box.top() - halfPen));
    below.moveTopLeft(QPointF(box.left() - halfPen, box.bottom() + halfPen));
    inside.moveTopLeft(QPointF(box.left() + halfPen, box.top() + halfPen));
    placeTag(tags, {above, below, inside}, text, background, bounds);
}

void drawTag(QPainter& painter, const Tag& tag) {
    painter.fillRect(tag.rect, tag.background);
    painter.setPen(textColourOn(tag.background));
    painter.drawText(tag.rect, Qt::AlignCenter, tag.text);
}

void drawFrame(QPainter& painter, const QRectF& box, const QColor& colour, int penPx) {
    painter.setPen(QPen(colour, penPx, Qt::SolidLine, Qt::SquareCap, Qt::MiterJoin));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(box);
}

double laserMarkerRadius(const QRectF& dot) {
    return std::max(kLaserMinRadiusPx, std::max(dot.width(), dot.height()) / 2.0 + 4.0);
}

/// A ring round the laser dot (`dot`, widget pixels) with cross-hair ticks outside it, so the
/// dot itself stays visible.
void paintLaserMarker(QPainter& painter, const QRectF& dot) {
    const QPointF centre = dot.center();
    const double radius = laserMarkerRadius(dot);
    painter.setPen(QPen(DetectionOverlay::kLaser, 2));
    painter.setBrush(Qt::NoBrush);
    painter.drawEllipse(centre, radius, radius);
    for (const QPointF direction : {QPointF(1, 0), QPointF(-1, 0), QPointF(0, 1), QPointF(0, -1)}) {
        painter.drawLine(centre + direction * radius, centre + direction * (radius + kLaserTickPx));
    }
}

/// Places the laser's tag right of its marker, else left of it.
void placeLaserTag(std::vector<Tag>& tags, const QPainter& painter, const QRectF& dot,
                   const QString& text, const QRectF& bounds) {
    const double reach = laserMarkerRadius(dot) + kLaserTickPx + 2.0;  // clear of the ticks
    QRectF right = tagSize(painter, text), left = right;
    right.moveCenter(dot.center());
    right.moveLeft(dot.center().x() + reach);
    left.moveCenter(dot.center());
    left.moveRight(dot.center().x() - reach);
    placeTag(tags, {right, left}, text, DetectionOverlay::kLaser, bounds);
}

QFont sizedFont(QFont font, int pixelSize) {
    font.setPixelSize(pixelSize);
    font.setBold(true);
    return font;
}

}  // namespace

void DetectionOverlay::setResult(const core::Detections& detections, const core::LockState& lock) {
    detections_ = detections;
    lock_ = lock;
}

bool DetectionOverlay::isTarget(const core::Detection& object) const {
    return locked() && sameDetection(object, *lock_.target);
}

void DetectionOverlay::paint(QPainter& painter, const QTransform& imageToWidget) const {
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing, false);  // crisp, and the same in every run
    painter.setFont(sizedFont(painter.font(), kTagFontPx));
    const QRectF bounds(painter.viewport());
    const auto toWidget = [&](const core::Detection& d) {
        return imageToWidget.mapRect(toQRect(d.box));
    };
    const bool dwelling = !locked() && lock_.candidate && lock_.dwell > 0;

    for (const auto& object : detections_.objects) {
        if (!isTarget(object)) drawFrame(painter, toWidget(object), kDetected, kDetectedPenPx);
    }
    if (dwelling) paintDwell(painter, toWidget(*lock_.candidate));
    if (locked()) drawFrame(painter, toWidget(*lock_.target), kLocked, kLockedPenPx);

    // Placed by priority (the laser's, the locked object's, then the others), so that the
    // tags that matter most get their preferred places.
    std::vector<Tag> tags;
    const std::optional<QRectF> dot =
        detections_.laser ? std::optional<QRectF>(toWidget(*detections_.laser)) : std::nullopt;
    if (dot) placeLaserTag(tags, painter, *dot, tagText(*detections_.laser), bounds);
    const std::size_t firstBoxTag = tags.size();
    if (locked()) {
        placeBoxTag(tags, painter, toWidget(*lock_.target), kLockedPenPx, tagText(*lock_.target),
                    kLocked, bounds);
    }
    for (const auto& object : detections_.objects) {
        if (isTarget(object)) continue;
        QString text = tagText(object);
        if (dwelling && sameDetection(object, *lock_.candidate)) {
            text += QStringLiteral("  %1/%2").arg(lock_.dwell).arg(lock_.dwellNeeded);
        }
        placeBoxTag(tags, painter, toWidget(object), kDetectedPenPx, text, kDetected, bounds);
    }
    // Tags after every frame, so that no frame crosses a tag; the laser's marker on top.
    for (std::size_t i = firstBoxTag; i < tags.size(); ++i) drawTag(painter, tags[i]);
    if (dot) {
        paintLaserMarker(painter, *dot);
        drawTag(painter, tags.front());
    }
    painter.restore();
}

void DetectionOverlay::paintDwell(QPainter& painter, const QRectF& box) const {
    const double fraction = std::min(1.0, double(lock_.dwell) / std::max(1, lock_.dwellNeeded));
    const double offset = kDetectedPenPx / 2.0 + kDwellOffsetPx;
    const QRectF outer = box.adjusted(-offset, -offset, offset, offset);
    // Clockwise like a progress ring, from the top-right corner: the box's tag sits on the
    // top-left and hides only the last stretch, which the locked frame then replaces anyway.
    const QPolygonF corners({outer.topRight(), outer.bottomRight(), outer.bottomLeft(),
                             outer.topLeft(), outer.topRight()});
    double remaining = fraction * 2.0 * (outer.width() + outer.height());
    QPolygonF line({corners.first()});
    for (int i = 1; i < corners.size() && remaining > 0.0; ++i) {
        const QLineF side(corners[i - 1], corners[i]);
        const double step = std::min(remaining, side.length());
        line << side.pointAt(side.length() > 0.0 ? step / side.length() : 0.0);
        remaining -= step;
    }
    painter.setPen(QPen(kLocked, kDwellPenPx, Qt::SolidLine, Qt::FlatCap, Qt::MiterJoin));
    painter.drawPolyline(line);
}

QRectF DetectionOverlay::statusRect(const QRectF& imageArea, const QRectF& bounds,
                                    const QFont& base) const {
    if (lock_.status.empty()) return {};
    const QFontMetrics metrics(sizedFont(base, kStatusFontPx));
    QRectF bar(imageArea.left(), imageArea.bottom(), imageArea.width(),
               metrics.height() + 2 * kStatusPaddingPx);
    if (bar.bottom() > bounds.bottom()) bar.moveBottom(imageArea.bottom());
    return bar;
}

void DetectionOverlay::paintStatus(QPainter& painter, const QRectF& imageArea,
                                   const QRectF& bounds) const {
    const QRectF bar = statusRect(imageArea, bounds, painter.font());
    if (bar.isNull()) return;
    painter.save();
    const QColor background = locked() ? kLocked : kNeutral;
    painter.fillRect(bar, background);
    painter.setFont(sizedFont(painter.font(), kStatusFontPx));
    painter.setPen(textColourOn(background));
    const QRectF textArea = bar.adjusted(2 * kStatusPaddingPx, 0, -2 * kStatusPaddingPx, 0);
    const QString text = QFontMetrics(painter.font())
                             .elidedText(statusText(), Qt::ElideRight, int(textArea.width()));
    painter.drawText(textArea, Qt::AlignVCenter | Qt::AlignLeft, text);
    painter.restore();
}

}  // namespace lasergrasp::ui
