#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTest>
#include <opencv2/core.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include "support/TestData.h"

#include "DemoGrasps.h"
#include "DemoResults.h"
#include "lasergrasp/Version.h"
#include "pose/TemplateLibrary.h"
#include "support/ImageCompare.h"
#include "ui/CaptureRing.h"
#include "ui/CloudView.h"
#include "ui/DetectionOverlay.h"
#include "ui/GraspPanel.h"
#include "ui/PosePanel.h"
#include "ui/WorkerBridge.h"

namespace lasergrasp::test {
namespace {

namespace fs = std::filesystem;

// Metric: SSIM (grey, Gaussian 11x11, sigma 1.5) of the whole 1280x800 window >= 0.97, and of
// every 80x80 tile >= 0.90. Two runs on this machine give 1.0 for both: the simulation is seeded,
// every frame is processed in screenshot mode (so the lock's history and the log do not depend
// on the load: measured 1.0 at a load average of 7 on 2 cores), run-dependent text is hidden in
// screenshot mode, anti-aliasing is off. The thresholds leave
// room for another Mesa or FreeType build drawing points and glyphs slightly differently, and
// were checked against real regressions (measured against the baseline: SSIM / worst tile):
//   another seed 0.953 / 0.34     another frame (laser elsewhere) 0.954 / 0.35
//   blank 3D view 0.873 / 0.06    blank image view 0.886 / 0.18    shifted 4 px 0.822 / 0.23
//   empty right panels 0.911 / 0.41   empty log 0.976 / 0.56   image overlay gone 0.985 / 0.53
//   status bar text gone 0.994 / 0.81   detection overlay gone (issue 2's window) 0.947 / 0.32
//   yellow scene against the locked one (detection_yellow vs detection_locked) 0.980 / 0.63
// The whole-window mean alone misses a lost log, overlay or status text; the tile check
// catches them. The detection tests also count the overlay's exact colours, which say what the
// SSIM cannot: blue means locked.
constexpr double kMinSsim = 0.97;
constexpr double kMinTileSsim = 0.90;
constexpr int kTimeoutMs = 240000;  // llvmpipe on two cores shared with a build can be slow

struct GuiRun {
    int exitCode = -1;
    QString out;
    QString err;
};

/// Runs the real `lasergrasp` executable; without `display` it runs with DISPLAY unset.
GuiRun runGui(const QStringList& arguments, bool display = true) {
    QProcess process;
    if (!display) {
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.remove("DISPLAY");
        env.remove("WAYLAND_DISPLAY");
        process.setProcessEnvironment(env);
    }
    process.start(LASERGRASP_GUI_EXE, arguments);
    GuiRun run;
    if (!process.waitForStarted(10000)) {
        run.err = "could not start " LASERGRASP_GUI_EXE;
        return run;
    }
    if (!process.waitForFinished(kTimeoutMs)) {
        process.kill();
        process.waitForFinished();
        run.err = "timed out";
        return run;
    }
    run.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
    run.out = QString::fromLocal8Bit(process.readAllStandardOutput());
    run.err = QString::fromLocal8Bit(process.readAllStandardError());
    return run;
}

std::string outputPath(const std::string& name) {
    fs::create_directories(LASERGRASP_GUI_TEST_OUTPUT);
    const fs::path path = fs::path(LASERGRASP_GUI_TEST_OUTPUT) / name;
    fs::remove(path);
    return path.string();
}

/// Checks `actual` against tests/baselines/<name>.png with the metric above.
void expectBaseline(const cv::Mat& actual, const std::string& name) {
    const auto result =
        compareWithBaseline(actual, LASERGRASP_SOURCE_DIR "/tests/baselines/" + name + ".png",
                            LASERGRASP_GUI_TEST_OUTPUT, kMinSsim, kMinTileSsim);
    EXPECT_TRUE(result);
    std::cout << name << " against its baseline: " << result.message() << "\n";
}

/// Screenshots the real window (1280 x 800, seed 1) on the demo scene with `arguments` added,
/// checks it against tests/baselines/<name>.png and returns it (empty when the run failed).
cv::Mat screenshotMatchingBaseline(const std::string& name, const QStringList& arguments) {
    const std::string path = outputPath(name + ".png");
    const GuiRun run = runGui(QStringList{"--screenshot", QString::fromStdString(path), "--seed",
                                          "1", "--size", "1280x800"} +
                              arguments);
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.out.contains(QString::fromStdString(path))) << run.out.toStdString();
    const cv::Mat actual = cv::imread(path, cv::IMREAD_COLOR);
    EXPECT_FALSE(actual.empty()) << path;
    if (actual.empty()) return actual;
    EXPECT_EQ(actual.cols, 1280);
    EXPECT_EQ(actual.rows, 800);
    expectBaseline(actual, name);
    return actual;
}

/// Pixels of exactly `colour` (the overlay draws without anti-aliasing, so its frames keep
/// their colour exactly, where rendered objects almost never hit it).
int countColour(const cv::Mat& bgr, const QColor& colour) {
    cv::Mat mask;
    cv::inRange(bgr, cv::Scalar(colour.blue(), colour.green(), colour.red()),
                cv::Scalar(colour.blue(), colour.green(), colour.red()), mask);
    return cv::countNonZero(mask);
}

// Enough frames for the lock (vision.lock.dwell_frames, 3 by default) even when the worker
// drops some, on a machine busy with a build.
const QString kDetectionFrames = "20";
// Image pixels of the demo scene: the table between the banana and the mouse, inside no
// object's box; and the cup's body.
const QString kAimAtTable = "330,290";
const QString kAimAtCup = "175,165";
// A frame of the overlay is some hundreds of pixels; a few exact hits of the rendered scene
// (the blue cup, the yellow banana) stay far below.
constexpr int kFramePixels = 300;
// The baselines that show the cloud view draw the arm with kinova-ros's meshes from
// ../shared/data; without them the app draws generated link shapes (tested in unit_arm), which
// those baselines cannot match, so those tests skip.
const std::string kArmMesh = "jaco/kinova-ros/meshes/hand_3finger.STL";
constexpr int kStrayPixels = 60;
// Pixels of the warnings' exact colour in the log panel: measured 136 for the one line "the
// source delivered no frame; ..." (with its tag), about 300 with the source's reason above it.
constexpr int kWarningPixels = 200;

TEST(ScreenshotTest, MainWindowMatchesTheBaseline) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmMesh);
    screenshotMatchingBaseline("main_window", {"--frames", "30"});
}

TEST(ScreenshotTest, TheLaserOnTheTableShowsYellowFramesOnly) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmMesh);
    const cv::Mat shot = screenshotMatchingBaseline(
        "detection_yellow", {"--frames", kDetectionFrames, "--aim", kAimAtTable});
    ASSERT_FALSE(shot.empty());
    EXPECT_GT(countColour(shot, ui::DetectionOverlay::kDetected), kFramePixels);
    EXPECT_LT(countColour(shot, ui::DetectionOverlay::kLocked), kStrayPixels);
    EXPECT_GT(countColour(shot, ui::DetectionOverlay::kLaser), 20) << "no laser marker";
}

TEST(ScreenshotTest, TheLaserOnTheCupLocksItInBlue) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmMesh);
    const cv::Mat shot = screenshotMatchingBaseline(
        "detection_locked", {"--frames", kDetectionFrames, "--aim", kAimAtCup});
    ASSERT_FALSE(shot.empty());
    EXPECT_GT(countColour(shot, ui::DetectionOverlay::kDetected), kFramePixels);
    // The locked frame and the status bar under the image.
    EXPECT_GT(countColour(shot, ui::DetectionOverlay::kLocked), 10 * kFramePixels);
    EXPECT_GT(countColour(shot, ui::DetectionOverlay::kLaser), 20) << "no laser marker";
}

/// Pixels in the hue of the lock blue, saturated and bright: the locked object's points in the
/// cloud view (shaded by the camera's brightness, so not of one exact colour). The demo's blue
/// cup in the camera's own colours is less saturated and does not count.
int countLockBlue(const cv::Mat& bgr) {
    cv::Mat hsv, mask;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    const int hue = ui::DetectionOverlay::kLocked.hsvHue() / 2;  // OpenCV's hue is 0..179
    cv::inRange(hsv, cv::Scalar(hue - 5, 204, 128), cv::Scalar(hue + 5, 255, 255), mask);
    return cv::countNonZero(mask);
}

/// A widget's image as an OpenCV BGR image.
cv::Mat toBgr(const QImage& widgetImage) {
    const QImage image = widgetImage.convertToFormat(QImage::Format_RGB888);
    const cv::Mat rgb(image.height(), image.width(), CV_8UC3, const_cast<uchar*>(image.bits()),
                      std::size_t(image.bytesPerLine()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

cv::Mat grabView(ui::CloudView& view) {
    return toBgr(view.grabFramebuffer());
}

/// Shows the cloud view at the screenshots' 640 x 480; false when it never got exposed.
bool showAt640x480(ui::CloudView& view) {
    view.resize(640, 480);
    view.show();
    return QTest::qWaitForWindowExposed(&view);
}

// The cloud view alone (640 x 480) on the real pipeline's result for the demo scene with the
// laser on the cup: the table faded, the clusters in palette colours, the cup's cluster in the
// lock blue with its centroid, raw and filtered. With the laser on the table nothing is blue.
TEST(ScreenshotTest, TheCloudViewShowsTheSegmentationAndTheLockedCluster) {
    ui::CloudView view;
    ASSERT_TRUE(showAt640x480(view));
    const auto locked = test::demoResult(test::kDemoCup);
    ASSERT_TRUE(locked && locked->determination.found()) << locked->determination.status;
    view.setResult(locked);
    const cv::Mat raw = grabView(view);
    expectBaseline(raw, "cloud_view_locked");
    // Each selected point is a square of several pixels and nothing stands in front of the cup,
    // so the blue pixels outnumber the selected points (measured: 2048 pixels for 1133 points
    // raw, 2168 for 647 filtered).
    const auto selectedPoints = [&view] {
        const auto& roles = view.pointRoles();
        return int(std::count(roles.begin(), roles.end(), ui::PointRole::Selected));
    };
    std::cout << "lock blue pixels " << countLockBlue(raw) << ", selected points "
              << selectedPoints() << "\n";
    EXPECT_GT(countLockBlue(raw), std::max(kFramePixels, selectedPoints()));
    view.setShowFiltered(true);
    const cv::Mat filtered = grabView(view);
    expectBaseline(filtered, "cloud_view_filtered");
    std::cout << "lock blue pixels " << countLockBlue(filtered) << ", selected points "
              << selectedPoints() << "\n";
    EXPECT_GT(countLockBlue(filtered), std::max(kFramePixels, selectedPoints()));

    view.setResult(test::demoResult(test::kDemoTable));
    EXPECT_LT(countLockBlue(grabView(view)), kStrayPixels);
    view.setShowFiltered(false);
    EXPECT_LT(countLockBlue(grabView(view)), kStrayPixels);
}

// The cup's 6-view library captured in the test, loaded by the real window from
// pose.library_dir, the laser on the cup: the cloud view draws the matched template over the cup
// in the template colour (good fit) with the pose line.
TEST(ScreenshotTest, TheMatchedTemplateIsDrawnOverTheLockedObject) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmMesh);
    // The log shows the parameter file's path: one that is the same on every machine (not in the
    // build tree), so the screenshot does not depend on where the project was cloned.
    const fs::path root = fs::temp_directory_path() / "lasergrasp-pose-window";
    const fs::path dir = root / "templates";
    fs::remove_all(root);
    core::saveTemplateLibrary(*test::demoCupLibrary(), (dir / "cup").string());
    core::ParameterSet params;
    params.set(core::param::pose_library_dir, dir.string());
    const std::string paramsFile = (root / "params.json").string();
    params.save(paramsFile);
    const cv::Mat shot =
        screenshotMatchingBaseline("pose_window", {"--frames", kDetectionFrames, "--aim", kAimAtCup,
                                                   "--params", QString::fromStdString(paramsFile)});
    ASSERT_FALSE(shot.empty());
    EXPECT_GT(countColour(shot, ui::CloudView::kTemplateGood), kFramePixels);
}

// The cloud view alone on the pose result of the demo cup: the template's points in the
// template colour over the cup, and the pose line.
TEST(ScreenshotTest, TheCloudViewShowsTheTemplateAtTheEstimatedPose) {
    ui::CloudView view;
    ASSERT_TRUE(showAt640x480(view));
    const auto result = test::demoPoseResult();
    ASSERT_TRUE(result && result->pose && result->pose->estimate.found);
    view.setResult(result);
    EXPECT_GT(view.templatePointCount(), 1000u);
    EXPECT_TRUE(view.statusText().contains("pose: cup template 1 of 6, RMSE"))
        << view.statusText().toStdString();
    EXPECT_TRUE(
        view.statusText().contains(result->pose->estimate.good ? "(good fit)" : "(poor fit)"));
    const cv::Mat shot = grabView(view);
    expectBaseline(shot, "cloud_view_pose");
    EXPECT_GT(countColour(shot, result->pose->estimate.good ? ui::CloudView::kTemplateGood
                                                            : ui::CloudView::kTemplatePoor),
              kFramePixels);
    view.setResult(test::demoResult(test::kDemoCup));  // no library, no overlay
    EXPECT_EQ(view.templatePointCount(), 0u);
    EXPECT_LT(countColour(grabView(view), ui::CloudView::kTemplateGood), kStrayPixels);
}

// The guided capture's ring, two views in, the object turned on past the second.
TEST(ScreenshotTest, TheGuidedCaptureRingShowsTheTurnsCoveredAndTheHint) {
    ui::CaptureRing ring;
    ring.resize(220, 260);
    ring.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&ring));
    core::GuidedCaptureState state;
    state.k = 6;
    state.direction = 1;
    state.capturedYawsRad = {0.0, 57.0 * M_PI / 180.0, 118.0 * M_PI / 180.0};
    state.currentYawRad = 150.0 * M_PI / 180.0;
    state.hint = "turn about 30\u00b0 more";
    ring.setState(state);
    expectBaseline(toBgr(ring.grab().toImage()), "capture_ring");
}

// The inspector on the same pose (stage times hidden, as in screenshot mode).
TEST(ScreenshotTest, TheInspectorShowsThePoseStages) {
    ui::PosePanel panel(/*hideTimes=*/true);
    panel.resize(340, 760);
    panel.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
    panel.setResult(test::demoPoseResult());
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    expectBaseline(toBgr(panel.grab().toImage()), "pose_panel");
}

/// Pixels within 6 of `colour`'s hue (OpenCV's 0..179 scale, wrapping), saturated and not dark:
/// a lit mesh of that colour, whose shading changes value more than hue.
int countHue(const cv::Mat& bgr, const QColor& colour) {
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    const int hue = colour.hsvHue() / 2;
    int n = 0;
    for (int y = 0; y < hsv.rows; ++y) {
        for (int x = 0; x < hsv.cols; ++x) {
            const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
            const int d = std::abs(int(p[0]) - hue);
            n += std::min(d, 180 - d) <= 6 && p[1] >= 150 && p[2] >= 60;
        }
    }
    return n;
}

/// Pixels of the arm's grey, lit: unsaturated, neither the dark background nor white text.
int countArmGrey(const cv::Mat& bgr) {
    cv::Mat hsv, mask;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, 0, 70), cv::Scalar(179, 40, 230), mask);
    return cv::countNonZero(mask);
}

// The cloud view (640 x 480) on the real pipeline's result for the demo scene with the laser on
// the cup, plus the arm and grasp state the core publishes, made here: the arm at the pre-grasp
// joints of the real planner's top-down plan for the cup (demo mount), and the planned gripper
// at the grasp in the feasible green, with the line from the pre-grasp. "Show arm" off hides the
// arm and keeps the gripper.
TEST(ScreenshotTest, TheCloudViewShowsTheArmAndAFeasiblePlannedGripperInGreen) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmMesh);
    ui::CloudView view;
    ASSERT_TRUE(showAt640x480(view));
    const auto locked = test::demoResult(test::kDemoCup);
    ASSERT_TRUE(locked && locked->lock.locked);
    view.setResult(locked);
    const cv::Mat without = grabView(view);
    const core::GraspPlan plan = test::demoCupTopDownPlan();
    ASSERT_TRUE(plan.feasible) << plan.reason << ": " << plan.detail;
    view.setResult(test::withGrasp(
        locked, test::demoGraspResult(plan, core::ArmState{plan.pregraspJoints, {}})));
    EXPECT_TRUE(view.armShown());
    EXPECT_TRUE(view.plannedGripperShown());
    EXPECT_EQ(view.planLabelText(), "feasible grasp");
    EXPECT_FALSE(view.armGeometryStatus().isEmpty());
    EXPECT_TRUE(view.statusText().contains("grasp: feasible: clear of the table by"))
        << view.statusText().toStdString();
    const cv::Mat shot = grabView(view);
    expectBaseline(shot, "cloud_view_arm_feasible");
    const int green =
        countHue(shot, ui::GraspPanel::kFeasible) - countHue(without, ui::GraspPanel::kFeasible);
    const int grey = countArmGrey(shot) - countArmGrey(without);
    std::cout << "planned gripper green pixels " << green << ", arm grey pixels " << grey << "\n";
    EXPECT_GT(green, 1000);
    EXPECT_GT(grey, 5000);

    view.setShowArm(false);
    EXPECT_FALSE(view.armShown());
    EXPECT_TRUE(view.plannedGripperShown());
    const cv::Mat hidden = grabView(view);
    EXPECT_LT(countArmGrey(hidden) - countArmGrey(without), grey / 4);
    EXPECT_GT(countHue(hidden, ui::GraspPanel::kFeasible), green / 2);
    view.setShowArm(true);
    view.setResult(locked);  // no arm in the result: nothing of it drawn
    EXPECT_FALSE(view.armShown());
    EXPECT_FALSE(view.plannedGripperShown());
}

// The real planner's side grasp of the flat demo fork, which brings the wrist down onto the
// table: the gripper in the infeasible red with the reason beside it; the arm at home.
TEST(ScreenshotTest, AnInfeasiblePlanIsDrawnInRedWithItsReason) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmMesh);
    ui::CloudView view;
    ASSERT_TRUE(showAt640x480(view));
    const auto locked = test::demoResult(test::kDemoCup);
    view.setResult(locked);
    const cv::Mat without = grabView(view);
    const core::GraspPlan plan = test::demoForkSidePlan();
    ASSERT_FALSE(plan.feasible);
    ASSERT_EQ(plan.reason, "collides with the table") << plan.detail;
    view.setResult(
        test::withGrasp(locked, test::demoGraspResult(plan, core::ArmState{core::homePose(), {}})));
    EXPECT_EQ(view.planLabelText(), "not feasible: collides with the table");
    const cv::Mat shot = grabView(view);
    expectBaseline(shot, "cloud_view_arm_infeasible");
    const int red = countHue(shot, ui::GraspPanel::kInfeasible) -
                    countHue(without, ui::GraspPanel::kInfeasible);
    const int green =
        countHue(shot, ui::GraspPanel::kFeasible) - countHue(without, ui::GraspPanel::kFeasible);
    std::cout << "planned gripper red pixels " << red << ", green " << green << "\n";
    EXPECT_GT(red, 1000);
    EXPECT_LT(green, 100);
}

/// A pipeline that does nothing: the grasp panel's screenshot needs a bridge, not commands.
class IdleProcessor : public core::FrameProcessor {
    core::FrameResult process(const core::FramePtr&) override { return {}; }
};

// The grasp panel on the feasible plan of the demo cup, the arm at home.
TEST(ScreenshotTest, TheGraspPanelShowsTheControlsAndThePlan) {
    ui::WorkerBridge bridge(nullptr, std::make_unique<IdleProcessor>());
    ui::GraspPanel panel(&bridge);
    panel.resize(340, 330);
    panel.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
    panel.setResult(test::withGrasp(
        test::demoResult(test::kDemoCup),
        test::demoGraspResult(test::demoCupTopDownPlan(), core::ArmState{core::homePose(), {}})));
    ASSERT_TRUE(panel.executeButton()->isEnabled());
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    expectBaseline(toBgr(panel.grab().toImage()), "grasp_panel");
}

TEST(ScreenshotTest, AnAimOutsideTheImageIsABadArgument) {
    const GuiRun run = runGui(
        {"--aim", "5000,10", "--screenshot", QString::fromStdString(outputPath("never.png"))});
    EXPECT_EQ(run.exitCode, 2) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("--aim 5000,10 is outside the camera image"))
        << run.err.toStdString();
}

TEST(ScreenshotTest, AMissingSceneFallsBackToTheDemoWithAWarning) {
    const std::string path = outputPath("missing_scene.png");
    const GuiRun run = runGui({"--screenshot", QString::fromStdString(path), "--frames", "2",
                               "--scene", "/nonexistent/scene.json"});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("/nonexistent/scene.json")) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("demo")) << run.err.toStdString();
    EXPECT_FALSE(cv::imread(path).empty());
}

TEST(ScreenshotTest, ASourceThatCannotBeOpenedFallsBackToTheDemoWithItsReason) {
    const std::string path = outputPath("bad_source.png");
    const GuiRun run = runGui({"--screenshot", QString::fromStdString(path), "--frames", "2",
                               "--source", "video:/nonexistent/clip.avi"});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("/nonexistent/clip.avi: no such video file"))
        << run.err.toStdString();
    EXPECT_TRUE(run.err.contains("using the demo scene")) << run.err.toStdString();
    EXPECT_FALSE(cv::imread(path).empty());
}

TEST(ScreenshotTest, ARecordingThatFailsOnItsFirstFrameSaysWhyInTheLogPanelToo) {
    const fs::path folder = fs::path(LASERGRASP_GUI_TEST_OUTPUT) / "corrupt-images";
    fs::remove_all(folder);
    fs::create_directories(folder);
    std::ofstream(folder / "0.png", std::ios::binary) << "\x89PNG\r\n\x1a\n not a PNG body";
    const std::string path = outputPath("corrupt_recording.png");
    const GuiRun run =
        runGui({"--screenshot", QString::fromStdString(path), "--size", "1280x800", "--frames", "1",
                "--source", "images:" + QString::fromStdString(folder.string())});
    EXPECT_EQ(run.exitCode, 1) << run.err.toStdString();  // no frame: no picture of a result
    const std::string err = run.err.toStdString();
    EXPECT_NE(err.find("warning: the source stopped: " + (folder / "0.png").string() +
                       ": not an image OpenCV can read"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("warning: the source delivered no frame"), std::string::npos) << err;
    // What stderr says, the log panel of the screenshot shows: both warnings, drawn whole in
    // the warnings' colour (info lines only their tag, in blue).
    const cv::Mat shot = cv::imread(path);
    ASSERT_FALSE(shot.empty());
    const cv::Rect logPanel(0, 650, 840, 120);
    EXPECT_GT(countColour(shot(logPanel), QColor("#c77700")), kWarningPixels);
}

TEST(ScreenshotTest, TheExecutableReplaysARecordingGivenAsSource) {
    // A recording the CLI's format describes: 4 real Kinect colour frames as images (colour
    // only, so the window says the 3D stages are off).
    LASERGRASP_REQUIRE_SHARED_DATA("kinect-frame/rgb.tiff");
    const fs::path folder = fs::path(LASERGRASP_GUI_TEST_OUTPUT) / "kinect-images";
    fs::remove_all(folder);
    fs::create_directories(folder);
    const cv::Mat kinect = cv::imread(sharedDataPath("kinect-frame/rgb.tiff"));
    for (int i = 0; i < 4; ++i)
        cv::imwrite((folder / (std::to_string(i) + ".png")).string(), kinect);
    const std::string path = outputPath("replayed_images.png");
    const GuiRun run = runGui({"--screenshot", QString::fromStdString(path), "--size", "1280x800",
                               "--source", "images:" + QString::fromStdString(folder.string())});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const cv::Mat shot = cv::imread(path);
    ASSERT_FALSE(shot.empty());
    EXPECT_FALSE(run.err.contains("warning")) << run.err.toStdString();
}

TEST(ArgumentsTest, HelpAndVersionWorkWithoutADisplay) {
    const GuiRun version = runGui({"--version"}, /*display=*/false);
    EXPECT_EQ(version.exitCode, 0) << version.err.toStdString();
    EXPECT_TRUE(version.out.startsWith(QStringLiteral("lasergrasp ") + kVersion))
        << version.out.toStdString();
    const GuiRun help = runGui({"--help"}, false);
    EXPECT_EQ(help.exitCode, 0);
    for (const char* option : {"--scene", "--params", "--screenshot", "--frames", "--size",
                               "--seed", "--aim", "--version"}) {
        EXPECT_TRUE(help.out.contains(option)) << option;
    }
}

TEST(ArgumentsTest, BadArgumentsExitWithCode2AndAMessage) {
    const QList<QStringList> bad = {{"--frames", "many"},
                                    {"--frames", "0"},
                                    {"--size", "big"},
                                    {"--seed", "x"},
                                    {"--aim", "x"},
                                    {"--aim", "12"},
                                    {"--aim", "-3,4"},
                                    {"--bogus"},
                                    {"stray"},
                                    {"--screenshot", "out.bmpx"},
                                    {"--params", "/nonexistent/params.json"}};
    for (const QStringList& arguments : bad) {
        SCOPED_TRACE(arguments.join(' ').toStdString());
        const GuiRun run = runGui(arguments, /*display=*/false);
        EXPECT_EQ(run.exitCode, 2) << run.err.toStdString();
        EXPECT_TRUE(run.err.startsWith("lasergrasp: ")) << run.err.toStdString();
    }
    EXPECT_TRUE(runGui({"--params", "/nonexistent/params.json"}, false)
                    .err.contains("/nonexistent/params.json"));
}

}  // namespace
}  // namespace lasergrasp::test
