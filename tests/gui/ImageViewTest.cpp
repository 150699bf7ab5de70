#include <gtest/gtest.h>
#include <QCoreApplication>
#include <QImage>
#include <QMouseEvent>
#include <QSignalSpy>

#include "ui/ImageView.h"

namespace lasergrasp::ui {
namespace {

/// Sends a plain mouse move (no button) to the view, as a hovering mouse would.
void hover(ImageView& view, const QPointF& pos) {
    QMouseEvent move(QEvent::MouseMove, pos, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(&view, &move);
}

QPointF hovered(const QSignalSpy& spy) {
    return spy.last().at(0).toPointF();
}

TEST(ImageViewTest, MapsTheMouseToTheImagePixelUnderItInAWideView) {
    ImageView view;
    view.resize(800, 400);
    view.setImage(QImage(640, 480, QImage::Format_RGB32));
    QSignalSpy spy(&view, &ImageView::imagePointHovered);
    // Height limits: scale 400 / 480, the image is 533.3 px wide, centred at x offset 133.3.
    const double scale = 400.0 / 480.0;
    const double offset = (800 - 640 * scale) / 2.0;

    hover(view, {offset + (100 + 0.5) * scale, (200 + 0.5) * scale});  // centre of (100, 200)
    ASSERT_EQ(spy.count(), 1);
    EXPECT_NEAR(hovered(spy).x(), 100.0, 1e-9);
    EXPECT_NEAR(hovered(spy).y(), 200.0, 1e-9);

    hover(view, {offset + 0.01, 0.01});  // top-left corner of pixel (0, 0)
    ASSERT_EQ(spy.count(), 2);
    EXPECT_NEAR(hovered(spy).x(), -0.5, 0.02);
    EXPECT_NEAR(hovered(spy).y(), -0.5, 0.02);

    hover(view, {offset - 1.0, 200});  // in the letterbox left of the image
    hover(view, {800 - offset + 1.0, 200});
    EXPECT_EQ(spy.count(), 2);
}

TEST(ImageViewTest, MapsTheMouseInATallView) {
    ImageView view;
    view.resize(320, 600);
    view.setImage(QImage(640, 480, QImage::Format_RGB32));
    QSignalSpy spy(&view, &ImageView::imagePointHovered);
    // Width limits: scale 0.5, the image is 240 px high, centred at y offset 180.
    hover(view, {(639 + 0.5) * 0.5, 180 + (479 + 0.5) * 0.5});  // centre of the last pixel
    ASSERT_EQ(spy.count(), 1);
    EXPECT_NEAR(hovered(spy).x(), 639.0, 1e-9);
    EXPECT_NEAR(hovered(spy).y(), 479.0, 1e-9);
    hover(view, {160, 179});
    EXPECT_EQ(spy.count(), 1);
}

TEST(ImageViewTest, ReportsNothingWithoutAnImage) {
    ImageView view;
    view.resize(640, 480);
    QSignalSpy spy(&view, &ImageView::imagePointHovered);
    hover(view, {320, 240});
    EXPECT_EQ(spy.count(), 0);
    EXPECT_FALSE(view.widgetToImage({320, 240}).has_value());
}

TEST(ImageViewTest, DrawsTheImageScaledAndTheMessageWithoutIt) {
    ImageView view;
    view.resize(400, 300);
    QImage red(40, 30, QImage::Format_RGB32);
    red.fill(Qt::red);
    view.setImage(red);
    const QImage drawn = view.grab().toImage();
    EXPECT_EQ(drawn.pixelColor(200, 150), QColor(Qt::red));
    EXPECT_EQ(drawn.pixelColor(5, 295), QColor(Qt::red));  // scaled 10x: fills the view

    ImageView empty;
    empty.resize(400, 300);
    const QImage blank = empty.grab().toImage();
    empty.setMessage("Waiting for the camera");
    const QImage withText = empty.grab().toImage();
    EXPECT_NE(blank, withText);
}

}  // namespace
}  // namespace lasergrasp::ui
