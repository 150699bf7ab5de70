#include <gtest/gtest.h>
#include <QImage>

#include "ui/DetectionOverlay.h"
#include "ui/ImageView.h"

namespace lasergrasp::ui {
namespace {

// The view is 640 x 560 and the image 320 x 240: scale 2, the image fills x 0..640 and
// y 40..520, and the status bar fits in the 40 px under it.
constexpr int kScale = 2;
constexpr int kTop = 40;
const QRect kImageArea(0, kTop, 640, 480);
const QRect kStatusArea(0, 520, 640, 40);

core::Detection object(float x, float y, float w, float h,
                       std::optional<core::ObjectKind> kind = std::nullopt, float score = 1.0f) {
    core::Detection d;
    d.box = cv::Rect2f(x, y, w, h);
    d.kind = kind;
    d.score = score;
    d.source = kind ? "cnn" : "depth";
    return d;
}

/// A: an object of unknown kind; B: a cup with the laser dot in it.
struct Scene {
    core::Detection a = object(20, 30, 60, 40);
    core::Detection b = object(150, 100, 50, 50, core::ObjectKind::Cup, 0.93f);
    core::Detections detections;

    Scene() {
        detections.objects = {a, b};
        // Low in B, so that the marker's tag, right of the dot, crosses none of B's edges.
        core::Detection laser = object(160, 135, 6, 6, std::nullopt, 0.97f);
        laser.laser = true;
        detections.laser = laser;
    }
};

/// Widget pixel of image point (x, y) (image coordinates, pixel i spans [i, i+1)).
QPoint widgetPoint(double x, double y) {
    return QPoint(int(x * kScale), int(kTop + y * kScale));
}

QImage render(ImageView& view) {
    return view.grab().toImage();
}

ImageView* makeView() {
    auto* view = new ImageView;
    view->resize(640, 560);
    QImage grey(320, 240, QImage::Format_RGB32);
    grey.fill(QColor(128, 128, 128));
    view->setImage(grey);
    return view;
}

int countColour(const QImage& image, const QRect& region, const QColor& colour) {
    int n = 0;
    const QRect r = region.intersected(image.rect());
    for (int y = r.top(); y <= r.bottom(); ++y) {
        for (int x = r.left(); x <= r.right(); ++x) n += image.pixelColor(x, y) == colour;
    }
    return n;
}

/// Length of the longest run of `colour` along `step` from `from` over `length` pixels: the
/// width of a frame's edge when the scan crosses it.
int longestRun(const QImage& image, QPoint from, QPoint step, int length, const QColor& colour) {
    int best = 0;
    int run = 0;
    for (int i = 0; i < length; ++i, from += step) {
        run = image.valid(from) && image.pixelColor(from) == colour ? run + 1 : 0;
        best = std::max(best, run);
    }
    return best;
}

/// Width of the frame of `colour` at the middles of the left, right and bottom edges of `box`
/// (the top edge carries the tag); 0 where there is none.
std::vector<int> edgeWidths(const QImage& image, const core::Detection& box, const QColor& colour) {
    const cv::Rect2f& b = box.box;
    const QPoint left = widgetPoint(b.x, b.y + b.height / 2);
    const QPoint right = widgetPoint(b.x + b.width, b.y + b.height / 2);
    const QPoint bottom = widgetPoint(b.x + b.width / 2, b.y + b.height);
    return {longestRun(image, left - QPoint(6, 0), {1, 0}, 12, colour),
            longestRun(image, right - QPoint(6, 0), {1, 0}, 12, colour),
            longestRun(image, bottom - QPoint(0, 6), {0, 1}, 12, colour)};
}

std::vector<int> widths(int w) {
    return {w, w, w};
}

core::LockState lockedOn(const core::Detection& target) {
    core::LockState lock;
    lock.locked = true;
    lock.target = target;
    lock.candidate = target;
    lock.dwell = 5;
    lock.status = "locked: cup 0.93";
    return lock;
}

TEST(DetectionOverlayTest, TheLockedTargetIsFramedInThickBlueAndTheOthersInYellow) {
    std::unique_ptr<ImageView> view(makeView());
    Scene scene;
    view->setDetections(scene.detections, lockedOn(scene.b));
    const QImage image = render(*view);

    EXPECT_EQ(edgeWidths(image, scene.b, DetectionOverlay::kLocked),
              widths(DetectionOverlay::kLockedPenPx));
    EXPECT_EQ(edgeWidths(image, scene.b, DetectionOverlay::kDetected), widths(0));
    EXPECT_EQ(edgeWidths(image, scene.a, DetectionOverlay::kDetected),
              widths(DetectionOverlay::kDetectedPenPx));
    EXPECT_EQ(edgeWidths(image, scene.a, DetectionOverlay::kLocked), widths(0));
    // Each box has its tag on its top edge, in its frame's colour (probed in its padding).
    EXPECT_EQ(image.pixelColor(widgetPoint(20, 30) + QPoint(0, -6)), DetectionOverlay::kDetected);
    EXPECT_EQ(image.pixelColor(widgetPoint(150, 100) + QPoint(0, -6)), DetectionOverlay::kLocked);
    // The laser marker rings the dot.
    const QPoint dot = widgetPoint(163, 138);
    EXPECT_GT(
        countColour(image, QRect(dot - QPoint(20, 20), QSize(40, 40)), DetectionOverlay::kLaser),
        30);
    // Locked: the status bar under the image is blue.
    EXPECT_GT(countColour(image, kStatusArea, DetectionOverlay::kLocked),
              kStatusArea.width() * kStatusArea.height() / 2);
    EXPECT_EQ(view->lockStatus(), "locked: cup 0.93");
}

TEST(DetectionOverlayTest, WithoutDetectionsNothingIsDrawnOverTheImage) {
    std::unique_ptr<ImageView> view(makeView());
    const QImage plain = render(*view);
    Scene scene;
    view->setDetections(scene.detections, lockedOn(scene.b));
    ASSERT_NE(render(*view), plain);

    view->setDetections({}, {});
    const QImage cleared = render(*view);
    EXPECT_EQ(cleared, plain);
    for (const QColor& colour :
         {DetectionOverlay::kDetected, DetectionOverlay::kLocked, DetectionOverlay::kLaser}) {
        EXPECT_EQ(countColour(cleared, cleared.rect(), colour), 0) << colour.name().toStdString();
    }
    EXPECT_TRUE(view->lockStatus().isEmpty());
}

TEST(DetectionOverlayTest, WhileDwellingTheCandidateStaysYellowWithAThinBlueProgressLine) {
    std::unique_ptr<ImageView> view(makeView());
    Scene scene;
    core::LockState lock;
    lock.candidate = scene.b;
    lock.dwell = 1;
    lock.dwellNeeded = 3;
    lock.status = "locking: cup 1/3";
    view->setDetections(scene.detections, lock);
    const QImage image = render(*view);

    EXPECT_EQ(edgeWidths(image, scene.b, DetectionOverlay::kDetected),
              widths(DetectionOverlay::kDetectedPenPx));
    // A third of the way round, clockwise from the top-right corner: down the right edge, not
    // yet up the left edge, and never as thick as a locked frame.
    const QPoint rightMiddle = widgetPoint(200, 125);
    EXPECT_EQ(longestRun(image, rightMiddle - QPoint(2, 0), {1, 0}, 12, DetectionOverlay::kLocked),
              DetectionOverlay::kDwellPenPx);
    const QPoint leftMiddle = widgetPoint(150, 125);
    EXPECT_EQ(longestRun(image, leftMiddle - QPoint(10, 0), {1, 0}, 12, DetectionOverlay::kLocked),
              0);
    EXPECT_EQ(countColour(image, kStatusArea, DetectionOverlay::kLocked), 0);
    EXPECT_GT(countColour(image, kStatusArea, DetectionOverlay::kNeutral),
              kStatusArea.width() * kStatusArea.height() / 2);

    lock.dwell = 3;  // all the way round
    view->setDetections(scene.detections, lock);
    const QImage full = render(*view);
    EXPECT_EQ(longestRun(full, leftMiddle - QPoint(10, 0), {1, 0}, 12, DetectionOverlay::kLocked),
              DetectionOverlay::kDwellPenPx);
}

TEST(DetectionOverlayTest, TheStatusBarShowsTheLockStatus) {
    std::unique_ptr<ImageView> view(makeView());
    Scene scene;
    QList<QImage> bars;
    for (const char* status :
         {"no laser", "laser on the table", "locking: cup 2/3", "locked: cup 0.93"}) {
        SCOPED_TRACE(status);
        core::LockState lock =
            QString(status).startsWith("locked") ? lockedOn(scene.b) : core::LockState();
        lock.status = status;
        view->setDetections(scene.detections, lock);
        EXPECT_EQ(view->lockStatus(), status);
        const QImage bar = render(*view).copy(kStatusArea);
        for (const QImage& other : bars) EXPECT_NE(bar, other);  // the text is drawn
        bars << bar;
    }
    // No status, no bar: the letterbox under the image keeps the view's background.
    view->setDetections(scene.detections, {});
    const QImage bar = render(*view).copy(kStatusArea);
    EXPECT_EQ(countColour(bar, bar.rect(), bar.pixelColor(0, 0)), bar.width() * bar.height());
    EXPECT_EQ(countColour(bar, bar.rect(), DetectionOverlay::kNeutral), 0);
}

TEST(DetectionOverlayTest, TheStatusBarMovesOverTheImageWhenThereIsNoRoomUnderIt) {
    std::unique_ptr<ImageView> view(makeView());
    view->resize(640, 480);  // the image fills the view
    Scene scene;
    view->setDetections(scene.detections, lockedOn(scene.b));
    const QImage image = render(*view);
    EXPECT_GT(countColour(image, QRect(0, 460, 640, 20), DetectionOverlay::kLocked), 640 * 20 / 2);
}

}  // namespace
}  // namespace lasergrasp::ui
