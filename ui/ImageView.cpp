#include "ui/ImageView.h"

#include <QFontDatabase>
#include <QMouseEvent>
#include <QPainter>

namespace lasergrasp::ui {

namespace {
const QColor kBackground(0x1e, 0x1f, 0x22);
constexpr int kMargin = 8;   ///< between the overlay boxes and the widget's edge
constexpr int kPadding = 6;  ///< inside the overlay boxes
}  // namespace

ImageView::ImageView(QWidget* parent) : QWidget(parent) {
    setMouseTracking(true);  // hover, not drag, aims the laser
    setAttribute(Qt::WA_OpaquePaintEvent);
    setCursor(Qt::CrossCursor);
}

void ImageView::setImage(const QImage& image) {
    image_ = image;
    update();
}

void ImageView::setOverlayLines(const QStringList& lines) {
    if (lines == overlay_) return;
    overlay_ = lines;
    update();
}

void ImageView::setMessage(const QString& text) {
    if (text == message_) return;
    message_ = text;
    update();
}

void ImageView::setDetections(const core::Detections& detections, const core::LockState& lock) {
    detections_.setResult(detections, lock);
    update();
}

QTransform ImageView::imageToWidget() const {
    if (image_.isNull()) return {};
    const double scale =
        std::min(double(width()) / image_.width(), double(height()) / image_.height());
    const double dx = (width() - scale * image_.width()) / 2.0;
    const double dy = (height() - scale * image_.height()) / 2.0;
    return QTransform(scale, 0, 0, scale, dx, dy);
}

std::optional<QPointF> ImageView::widgetToImage(const QPointF& widgetPos) const {
    if (image_.isNull() || width() <= 0 || height() <= 0) return std::nullopt;
    const QPointF edge = imageToWidget().inverted().map(widgetPos);
    if (edge.x() < 0 || edge.y() < 0 || edge.x() >= image_.width() || edge.y() >= image_.height()) {
        return std::nullopt;
    }
    return edge - QPointF(0.5, 0.5);
}

QSize ImageView::sizeHint() const {
    return {640, 480};
}

QSize ImageView::minimumSizeHint() const {
    return {320, 240};
}

void ImageView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), kBackground);
    if (!image_.isNull()) {
        painter.save();
        painter.setRenderHint(QPainter::SmoothPixmapTransform);
        painter.setTransform(imageToWidget());
        painter.drawImage(QPointF(0, 0), image_);
        painter.restore();
        detections_.paint(painter, imageToWidget());
        detections_.paintStatus(painter, imageArea(), rect());
    }
    paintOverlay(painter);
    paintMessage(painter);
}

QRectF ImageView::imageArea() const {
    return imageToWidget().mapRect(QRectF(0, 0, image_.width(), image_.height()));
}

void ImageView::paintOverlay(QPainter& painter) const {
    if (overlay_.isEmpty() || image_.isNull()) return;
    QFont font = QFontDatabase::systemFont(QFontDatabase::FixedFont);
    painter.setFont(font);
    const QFontMetrics metrics(font);
    const QRectF area = imageArea();
    // Long lines (a detector's error) are cut to the image's width rather than covering the view.
    const int maxTextWidth = std::max(0, int(area.width()) - 2 * (kMargin + kPadding));
    QStringList lines;
    int textWidth = 0;
    for (const QString& line : overlay_) {
        lines << metrics.elidedText(line, Qt::ElideRight, maxTextWidth);
        textWidth = std::max(textWidth, metrics.horizontalAdvance(lines.back()));
    }
    const QRectF box(area.left() + kMargin, area.top() + kMargin, textWidth + 2 * kPadding,
                     overlay_.size() * metrics.height() + 2 * kPadding);
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(0, 0, 0, 160));
    painter.drawRoundedRect(box, 4, 4);
    painter.setPen(Qt::white);
    for (int i = 0; i < overlay_.size(); ++i) {
        painter.drawText(QPointF(box.left() + kPadding,
                                 box.top() + kPadding + i * metrics.height() + metrics.ascent()),
                         lines[i]);
    }
}

void ImageView::paintMessage(QPainter& painter) const {
    if (message_.isEmpty()) return;
    QFont font = painter.font();
    font.setPointSizeF(font.pointSizeF() * 1.15);
    painter.setFont(font);
    if (image_.isNull()) {
        painter.setPen(QColor(0xd0, 0xd0, 0xd0));
        painter.drawText(rect().adjusted(2 * kMargin, 0, -2 * kMargin, 0),
                         Qt::AlignCenter | Qt::TextWordWrap, message_);
        return;
    }
    const QFontMetrics metrics(font);
    const QRect textRect = metrics.boundingRect(rect().adjusted(4 * kMargin, 0, -4 * kMargin, 0),
                                                Qt::AlignHCenter | Qt::TextWordWrap, message_);
    QRect box = textRect.adjusted(-kPadding, -kPadding, kPadding, kPadding);
    box.moveBottom(height() - kMargin);
    box.moveLeft((width() - box.width()) / 2);
    // Above the lock status bar, which would otherwise hide it or be hidden.
    const QRectF status = detections_.statusRect(imageArea(), rect(), painter.font());
    if (!status.isNull() && status.intersects(box)) {
        box.moveBottom(int(status.top()) - kMargin);
    }
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(0, 0, 0, 170));
    painter.drawRoundedRect(box, 4, 4);
    painter.setPen(Qt::white);
    painter.drawText(box, Qt::AlignCenter | Qt::TextWordWrap, message_);
}

void ImageView::mouseMoveEvent(QMouseEvent* event) {
    if (const auto pixel = widgetToImage(event->localPos())) emit imagePointHovered(*pixel);
    QWidget::mouseMoveEvent(event);
}

void ImageView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton) {
        if (const auto pixel = widgetToImage(event->localPos())) emit imagePointClicked(*pixel);
    }
    QWidget::mousePressEvent(event);
}

}  // namespace lasergrasp::ui
