#include <array>
#include <atomic>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <QDir>
#include <QMouseEvent>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTest>

#include "DemoGrasps.h"
#include "lasergrasp/Version.h"
#include "runtime/Pipeline.h"
#include "support/SyntheticSource.h"
#include "ui/CloudView.h"
#include "ui/DetectionOverlay.h"
#include "ui/GraspPanel.h"
#include "ui/ImageView.h"
#include "ui/LogPanel.h"
#include "ui/MainWindow.h"
#include "ui/ParameterPanel.h"
#include "vision/LockTracker.h"

namespace lasergrasp::ui {
namespace {

namespace fs = std::filesystem;
using test::SyntheticSource;

/// Each test gets its own settings folder, so that no test reads or writes the user's.
class MainWindowTest : public ::testing::Test {
protected:
    void SetUp() override {
        settingsDir_ = fs::path(::testing::TempDir()) / "lasergrasp_settings" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(settingsDir_);
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope,
                           QString::fromStdString(settingsDir_.string()));
    }

    bool settingsWritten() const {
        return QSettings(MainWindow::kOrganization, MainWindow::kApplication)
            .contains("window/geometry");
    }

    static std::unique_ptr<WorkerBridge> makeBridge(std::uint64_t frames) {
        return std::make_unique<WorkerBridge>(std::make_unique<SyntheticSource>(frames),
                                              std::make_unique<core::Pipeline>());
    }

    fs::path settingsDir_;
};

/// A pipeline whose lock events the test knows: the real LockTracker on scripted detections
/// (one cup, with the laser dot in it on the frames `laserOn` says), and a white pre-processed
/// image. Counts the events it produced.
class ScriptedLockProcessor : public core::FrameProcessor {
public:
    ScriptedLockProcessor(std::function<bool(std::uint64_t)> laserOn,
                          const core::ParameterSet& params)
        : laserOn_(std::move(laserOn)), tracker_(params) {}

    core::FrameResult process(const core::FramePtr& frame) override {
        core::FrameResult result;
        result.frame = frame;
        result.preprocessed = cv::Mat(frame->color.size(), CV_8UC3, cv::Scalar::all(255));
        core::Detection cup;
        cup.box = cv::Rect2f(30, 40, 30, 30);
        cup.kind = core::ObjectKind::Cup;
        cup.score = 0.93f;
        result.detections.objects = {cup};
        if (laserOn_(frame->sequence)) {
            core::Detection laser;
            laser.box = cv::Rect2f(44, 54, 3, 3);
            laser.laser = true;
            result.detections.laser = laser;
        }
        result.lock = tracker_.update(result.detections);
        result.status = result.lock.status;
        for (const core::LockEvent event : result.lock.events) ++events_[int(event)];
        return result;
    }

    /// How often the tracker reported `event` so far.
    int events(core::LockEvent event) const { return events_[int(event)]; }

private:
    std::function<bool(std::uint64_t)> laserOn_;
    core::LockTracker tracker_;
    std::array<std::atomic<int>, 4> events_{};
};

/// ScriptedLockProcessor with the laser on the cup throughout, whose stage throws a
/// std::runtime_error on the frames `throwsOn` says.
class ThrowingLockProcessor : public ScriptedLockProcessor {
public:
    ThrowingLockProcessor(std::function<bool(std::uint64_t)> throwsOn,
                          const core::ParameterSet& params)
        : ScriptedLockProcessor([](std::uint64_t) { return true; }, params),
          throwsOn_(std::move(throwsOn)) {}

    core::FrameResult process(const core::FramePtr& frame) override {
        if (throwsOn_(frame->sequence)) throw std::runtime_error("the test's stage threw");
        return ScriptedLockProcessor::process(frame);
    }

private:
    std::function<bool(std::uint64_t)> throwsOn_;
};

/// Colours in a region of an image: a blank 3D view has one or two, a drawn cloud many.
int distinctColours(const QImage& image, const QRect& region) {
    QSet<QRgb> colours;
    for (int y = region.top(); y <= region.bottom(); y += 2) {
        for (int x = region.left(); x <= region.right(); x += 2) colours.insert(image.pixel(x, y));
    }
    return colours.size();
}

TEST_F(MainWindowTest, ShowsTheLastFrameAndItsCloudAndGrabsTheWholeWindow) {
    auto bridge = makeBridge(12);
    MainWindow window(*bridge, core::ParameterSet(), {/*screenshotMode=*/true});
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    EXPECT_TRUE(window.imageView()->message().contains("Waiting for the camera"));
    bridge->start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge->drained(); }, 30000));

    EXPECT_EQ(window.imageView()->image().size(), QSize(160, 120));
    EXPECT_GT(window.cloudView()->pointCount(), 0u);
    EXPECT_TRUE(window.windowTitle().contains(kVersion));
    EXPECT_TRUE(window.imageView()->message().isEmpty());  // a normal end is no problem

    const QImage grabbed = window.grabWindow();
    ASSERT_EQ(grabbed.size(), window.size());
    const QRect cloudArea(window.cloudView()->mapTo(&window, QPoint(0, 0)),
                          window.cloudView()->size());
    EXPECT_GT(distinctColours(grabbed, cloudArea), 50) << "the 3D view is missing in the grab";
    const QRect imageArea(window.imageView()->mapTo(&window, QPoint(0, 0)),
                          window.imageView()->size());
    EXPECT_GT(distinctColours(grabbed, imageArea), 50) << "the image is missing in the grab";
    window.close();
}

TEST_F(MainWindowTest, TheUnavailableButtonsAreInTheWindowDisabled) {
    auto bridge = makeBridge(1);
    MainWindow window(*bridge, core::ParameterSet(), {true});
    for (const char* name : {"captureTemplates", "executeGrasp", "stopArm"}) {
        SCOPED_TRACE(name);
        auto* button = window.findChild<QPushButton*>(name);
        ASSERT_NE(button, nullptr);
        EXPECT_FALSE(button->isEnabled());
        EXPECT_FALSE(button->toolTip().isEmpty());
    }
}

TEST_F(MainWindowTest, TheMouseAimsTheLaserAndEditedParametersReachTheSource) {
    auto source = std::make_unique<SyntheticSource>(3);
    SyntheticSource* raw = source.get();  // owned by the worker
    WorkerBridge bridge(std::move(source), std::make_unique<core::Pipeline>());
    MainWindow window(bridge, core::ParameterSet(), {/*screenshotMode=*/false});
    window.show();
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 10000));
    ASSERT_TRUE(QTest::qWaitFor([&] { return !window.imageView()->image().isNull(); }, 5000));

    ImageView* view = window.imageView();
    const QPointF centreOfPixel = view->imageToWidget().map(QPointF(40.5, 60.5));
    QMouseEvent move(QEvent::MouseMove, centreOfPixel, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
    QCoreApplication::sendEvent(view, &move);
    ASSERT_TRUE(raw->lastAim().has_value());
    EXPECT_NEAR(raw->lastAim()->x, 40.0, 1e-3);
    EXPECT_NEAR(raw->lastAim()->y, 60.0, 1e-3);

    const core::ParameterSpec* intSpec = nullptr;
    for (const auto& spec : core::parameterTable()) {
        if (spec.type == core::ParameterType::Int && !intSpec) intSpec = &spec;
    }
    ASSERT_NE(intSpec, nullptr);
    auto* box = qobject_cast<QSpinBox*>(window.parameterPanel()->editor(intSpec->key));
    ASSERT_NE(box, nullptr);
    box->setValue(int(intSpec->max));
    ASSERT_TRUE(raw->lastParameters().has_value());
    EXPECT_EQ(raw->lastParameters()->getInt(intSpec->key), int(intSpec->max));
    window.close();
}

TEST_F(MainWindowTest, ASourceWithoutFramesSaysSo) {
    auto bridge = makeBridge(0);
    MainWindow window(*bridge, core::ParameterSet(), {true});
    window.show();
    bridge->start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge->drained(); }, 10000));
    ASSERT_TRUE(
        QTest::qWaitFor([&] { return window.imageView()->message().contains("ended"); }, 5000))
        << window.imageView()->message().toStdString();
}

TEST_F(MainWindowTest, EachLockEventIsLoggedOnceAndTheStatusFollowsTheLock) {
    core::ParameterSet params;
    params.set(core::param::vision_lock_release_frames, 2);
    // Laser on the cup, away for two frames (released), back on it until the end (locked again).
    auto processor = std::make_unique<ScriptedLockProcessor>(
        [](std::uint64_t frame) { return (frame >= 2 && frame <= 6) || frame >= 9; }, params);
    ScriptedLockProcessor* script = processor.get();  // owned by the worker
    // Paced, so that the worker drops no frame and the lock sees the whole script.
    WorkerBridge bridge(std::make_unique<SyntheticSource>(16, std::chrono::milliseconds(10)),
                        std::move(processor));
    MainWindow window(bridge, params, {/*screenshotMode=*/true});
    window.show();
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 30000));

    ASSERT_EQ(script->events(core::LockEvent::Locked), 2);
    ASSERT_EQ(script->events(core::LockEvent::Unlocked), 1);
    const QString log = window.logPanel()->text();
    // Once per event, although the lock held for many frames.
    EXPECT_EQ(log.count("lock: locked cup 0.93"), 2) << log.toStdString();
    EXPECT_EQ(log.count("lock: unlocked (no laser)"), 1) << log.toStdString();
    EXPECT_EQ(log.count("lock: laser lost"), script->events(core::LockEvent::LaserLost));
    EXPECT_EQ(log.count("lock: laser found"), script->events(core::LockEvent::LaserFound));
    int events = 0;
    for (const auto event : {core::LockEvent::Locked, core::LockEvent::Unlocked,
                             core::LockEvent::LaserLost, core::LockEvent::LaserFound}) {
        events += script->events(event);
    }
    EXPECT_EQ(log.count("lock: "), events);  // and never one line per frame

    EXPECT_EQ(window.imageView()->lockStatus(), "locked: cup 0.93");
    auto* status = window.findChild<QLabel*>("resultStatus");
    ASSERT_NE(status, nullptr);
    EXPECT_EQ(status->text(), "locked: cup 0.93");
    EXPECT_TRUE(status->styleSheet().contains(DetectionOverlay::kLocked.name()));
    window.close();
}

TEST_F(MainWindowTest, AStageThatThrowsIsReportedAndTheLastGoodResultStaysShown) {
    core::ParameterSet params;
    // Once in the middle, then on the last two frames: the cup is locked before either.
    WorkerBridge bridge(std::make_unique<SyntheticSource>(16),
                        std::make_unique<ThrowingLockProcessor>(
                            [](std::uint64_t frame) { return frame == 6 || frame >= 14; }, params));
    bridge.setLockstep(true);  // every frame processed, the throwing ones too
    MainWindow window(bridge, params, {/*screenshotMode=*/true});
    window.show();
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 30000));

    // It kept running past the throw.
    EXPECT_EQ(bridge.stats().worker.processed, 16u);
    EXPECT_EQ(bridge.stats().worker.errors, 3u);
    // Said in the log (once per run of failing frames), the status bar and over the image.
    const QString log = window.logPanel()->text();
    EXPECT_EQ(log.count("pipeline failed: the test's stage threw"), 2) << log.toStdString();
    auto* status = window.findChild<QLabel*>("resultStatus");
    ASSERT_NE(status, nullptr);
    EXPECT_EQ(status->text(), "pipeline failed: the test's stage threw");
    EXPECT_EQ(window.imageView()->message(),
              "Pipeline error: pipeline failed: the test's stage threw");
    // The views keep frame 13's good result: its lock, not the empty one of a failed frame.
    EXPECT_EQ(window.imageView()->lockStatus(), "locked: cup 0.93");
    EXPECT_FALSE(window.imageView()->image().isNull());
    window.close();
}

TEST_F(MainWindowTest, ThePreprocessedImageCanBeShownAndTheChoicePersistsOutsideScreenshots) {
    const auto never = [](std::uint64_t) { return false; };
    const auto bridgeWithScript = [&] {
        return std::make_unique<WorkerBridge>(
            std::make_unique<SyntheticSource>(2),
            std::make_unique<ScriptedLockProcessor>(never, core::ParameterSet()));
    };
    const QColor white(Qt::white);
    {
        auto bridge = bridgeWithScript();
        MainWindow window(*bridge, core::ParameterSet(), {/*screenshotMode=*/true});
        window.show();
        bridge->start();
        ASSERT_TRUE(QTest::qWaitFor([&] { return bridge->drained(); }, 10000));
        ASSERT_FALSE(window.showPreprocessedAction()->isChecked());
        EXPECT_NE(window.imageView()->image().pixelColor(0, 0), white);  // the camera's ramp
        window.showPreprocessedAction()->trigger();
        const QImage& shown = window.imageView()->image();
        EXPECT_EQ(shown.pixelColor(0, 0), white);
        EXPECT_EQ(shown.pixelColor(shown.width() - 1, shown.height() - 1), white);
        window.close();
    }
    EXPECT_FALSE(QSettings(MainWindow::kOrganization, MainWindow::kApplication)
                     .contains("view/showPreprocessed"));
    {
        auto bridge = bridgeWithScript();
        MainWindow window(*bridge, core::ParameterSet(), {false});
        window.show();
        window.showPreprocessedAction()->trigger();
        window.close();
    }
    auto bridge = bridgeWithScript();
    MainWindow restored(*bridge, core::ParameterSet(), {false});
    EXPECT_TRUE(restored.showPreprocessedAction()->isChecked());
    MainWindow screenshot(*bridge, core::ParameterSet(), {true});
    EXPECT_FALSE(screenshot.showPreprocessedAction()->isChecked());
}

TEST_F(MainWindowTest, TheFilteredCloudCanBeShownAndTheChoicePersistsOutsideScreenshots) {
    {
        auto bridge = makeBridge(2);
        MainWindow window(*bridge, core::ParameterSet(), {/*screenshotMode=*/false});
        window.show();
        bridge->start();
        ASSERT_TRUE(QTest::qWaitFor([&] { return bridge->drained(); }, 30000));
        const core::FrameResultPtr result = bridge->latest().result;
        ASSERT_TRUE(result && result->segmentation && result->segmentation->filtered);
        QAction* action = window.findChild<QAction*>("showFilteredCloud");
        ASSERT_EQ(action, window.showFilteredCloudAction());
        EXPECT_TRUE(window.cloudView()->statusText().startsWith("Raw cloud"));
        EXPECT_EQ(window.cloudView()->pointCount(), result->cloud->size());
        action->trigger();
        EXPECT_TRUE(window.cloudView()->showsFiltered());
        EXPECT_TRUE(window.cloudView()->statusText().startsWith("Filtered cloud"));
        EXPECT_EQ(window.cloudView()->pointCount(), result->segmentation->filtered->size());
        window.close();
    }
    auto bridge = makeBridge(1);
    MainWindow restored(*bridge, core::ParameterSet(), {false});
    EXPECT_TRUE(restored.cloudView()->showsFiltered());
    MainWindow screenshot(*bridge, core::ParameterSet(), {true});
    EXPECT_FALSE(screenshot.cloudView()->showsFiltered());
}

/// The real pipeline, its results carrying the feasible grasp of the demo cup with the arm at
/// home, as a pipeline with an arm publishes them.
class GraspPublishingProcessor : public core::FrameProcessor {
public:
    core::FrameResult process(const core::FramePtr& frame) override {
        core::FrameResult result = pipeline_.process(frame);
        result.grasp = grasp_;
        return result;
    }

private:
    core::Pipeline pipeline_;
    std::shared_ptr<const core::GraspResult> grasp_ = std::make_shared<const core::GraspResult>(
        test::demoGraspResult(test::demoCupTopDownPlan(), core::ArmState{core::homePose(), {}}));
};

TEST_F(MainWindowTest, TheGraspPanelAndTheArmFollowTheResultsAndShowArmPersists) {
    {
        WorkerBridge bridge(std::make_unique<SyntheticSource>(2),
                            std::make_unique<GraspPublishingProcessor>());
        MainWindow window(bridge, core::ParameterSet(), {/*screenshotMode=*/false});
        window.show();
        EXPECT_FALSE(window.graspPanel()->executeButton()->isEnabled());
        bridge.start();
        ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 30000));
        ASSERT_TRUE(QTest::qWaitFor([&] { return window.cloudView()->armShown(); }, 5000));
        EXPECT_TRUE(window.graspPanel()->executeButton()->isEnabled());
        EXPECT_TRUE(window.cloudView()->plannedGripperShown());
        // The arm's look was loaded once and said where from, in the log.
        EXPECT_TRUE(window.logPanel()->text().contains("Arm look: " +
                                                       window.cloudView()->armGeometryStatus()))
            << window.logPanel()->text().toStdString();
        QAction* action = window.findChild<QAction*>("showArm");
        ASSERT_EQ(action, window.showArmAction());
        EXPECT_TRUE(action->isChecked());
        action->trigger();
        EXPECT_FALSE(window.cloudView()->armShown());
        EXPECT_TRUE(window.cloudView()->plannedGripperShown());
        window.close();
    }
    auto bridge = makeBridge(1);
    MainWindow restored(*bridge, core::ParameterSet(), {false});
    EXPECT_FALSE(restored.cloudView()->showsArm());
    MainWindow screenshot(*bridge, core::ParameterSet(), {true});
    EXPECT_TRUE(screenshot.cloudView()->showsArm());
}

TEST_F(MainWindowTest, LayoutPersistsExceptInScreenshotMode) {
    {
        auto bridge = makeBridge(1);
        MainWindow window(*bridge, core::ParameterSet(), {/*screenshotMode=*/true});
        window.show();
        window.close();
    }
    EXPECT_FALSE(settingsWritten());
    {
        auto bridge = makeBridge(1);
        MainWindow window(*bridge, core::ParameterSet(), {false});
        window.show();
        window.resize(1000, 700);
        ASSERT_TRUE(QTest::qWaitFor([&] { return window.size() == QSize(1000, 700); }, 5000));
        window.close();
    }
    EXPECT_TRUE(settingsWritten());
    auto bridge = makeBridge(1);
    MainWindow restored(*bridge, core::ParameterSet(), {false});
    EXPECT_EQ(restored.size(), QSize(1000, 700));
    MainWindow screenshot(*bridge, core::ParameterSet(), {true});
    EXPECT_EQ(screenshot.size(), QSize(1280, 800));  // the fixed default, not the user's
}

}  // namespace
}  // namespace lasergrasp::ui
