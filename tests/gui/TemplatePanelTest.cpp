#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <QSignalSpy>
#include <QTest>

#include "DemoResults.h"
#include "ShownTooltip.h"
#include "SimulatedTurntables.h"
#include "pose/TemplateLibrary.h"
#include "ui/CaptureRing.h"
#include "ui/PosePanel.h"
#include "ui/TemplatePanel.h"
#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {
namespace {

namespace fs = std::filesystem;
constexpr int kCaptureTimeoutMs = 60000;  // a view renders and segments in about 0.3 s

using test::shownTooltip;

/// A template panel on a running worker (no frame source: commands only) with the real
/// pipeline, the demo scene's simulated turntables and k = 3 views, saving into a fresh folder.
class TemplatePanelTest : public ::testing::Test {
protected:
    void SetUp() override {
        libraryDir_ = fs::path(::testing::TempDir()) / "lasergrasp_templates" /
                      ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(libraryDir_);
        params_ = test::demoParameters();
        params_.set(core::param::pose_capture_k, 3);
        params_.set(core::param::pose_library_dir, libraryDir_.string());
        bridge_ =
            std::make_unique<WorkerBridge>(nullptr, std::make_unique<core::Pipeline>(params_));
        bridge_->start();
        panel_ = std::make_unique<TemplatePanel>(bridge_.get(),
                                                 app::simulatedTurntables(core::demoScene()));
        QObject::connect(panel_.get(), &TemplatePanel::logMessage,
                         [this](core::MessageLevel level, const QString& text) {
                             log_ << QStringLiteral("%1: %2").arg(int(level)).arg(text);
                         });
        panel_->setParameters(params_);
        panel_->show();
    }

    void TearDown() override {
        panel_.reset();
        bridge_.reset();
    }

    /// Waits until every command posted so far has run and handed back its result.
    void waitForWorker() {
        bool done = false;
        bridge_->post("test marker",
                      [&done](core::FrameProcessor&) { return [&done] { done = true; }; });
        ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, kCaptureTimeoutMs));
    }

    /// Clicks Capture on the locked cup and waits for all k views.
    void captureAll() {
        panel_->setResult(test::demoResult(test::kDemoCup));
        ASSERT_TRUE(panel_->captureButton()->isEnabled())
            << panel_->captureButton()->toolTip().toStdString();
        QTest::mouseClick(panel_->captureButton(), Qt::LeftButton);
        ASSERT_TRUE(QTest::qWaitFor(
            [&] { return panel_->progressBar()->value() == 3 && !panel_->viewPending(); },
            kCaptureTimeoutMs))
            << panel_->statusLabel()->text().toStdString();
    }

    fs::path libraryDir_;
    core::ParameterSet params_;
    std::unique_ptr<WorkerBridge> bridge_;
    std::unique_ptr<TemplatePanel> panel_;
    QStringList log_;
};

TEST_F(TemplatePanelTest, CaptureIsEnabledByALockOnAKnownObjectAndOtherwiseSaysWhy) {
    QPushButton* capture = panel_->captureButton();
    EXPECT_EQ(capture->text(), "Capture templates");
    EXPECT_FALSE(capture->isEnabled());
    EXPECT_EQ(capture->toolTip(), TemplatePanel::kNeedsLock);

    panel_->setResult(test::demoResult(test::kDemoTable));
    EXPECT_FALSE(capture->isEnabled());
    EXPECT_EQ(capture->toolTip(), TemplatePanel::kNeedsLock);
    EXPECT_EQ(shownTooltip(*capture), capture->toolTip());  // shown although disabled

    const auto locked = test::demoResult(test::kDemoCup);
    ASSERT_TRUE(locked && locked->lock.locked);
    panel_->setResult(locked);
    EXPECT_TRUE(capture->isEnabled());
    EXPECT_TRUE(capture->toolTip().contains("3 views of cup")) << capture->toolTip().toStdString();

    // Locked, but no cluster is the locked object: nothing to put on the turntable.
    auto noCluster = std::make_shared<core::FrameResult>(*locked);
    noCluster->determination = core::ObjectDetermination{};
    noCluster->determination.status = "no object under the locked box";
    panel_->setResult(noCluster);
    EXPECT_FALSE(capture->isEnabled());
    EXPECT_TRUE(capture->toolTip().startsWith("The locked object has no cloud to capture"))
        << capture->toolTip().toStdString();
    EXPECT_TRUE(capture->toolTip().contains("no object under the locked box"))
        << capture->toolTip().toStdString();
    EXPECT_EQ(shownTooltip(*capture), capture->toolTip());

    // Locked on a cluster that stands on no scene object's axis (moved 1 m aside).
    ASSERT_TRUE(locked->segmentation && locked->determination.found());
    auto moved = std::make_shared<core::TabletopSegmentation>(*locked->segmentation);
    moved->clusters[std::size_t(locked->determination.cluster)].centroid.x() += 1.0f;
    auto nowhere = std::make_shared<core::FrameResult>(*locked);
    nowhere->segmentation = moved;
    panel_->setResult(nowhere);
    EXPECT_FALSE(capture->isEnabled());
    EXPECT_TRUE(
        capture->toolTip().startsWith("No object of the scene stands where the locked "
                                      "cluster is"))
        << capture->toolTip().toStdString();

    // The lock again: capture is back.
    panel_->setResult(locked);
    EXPECT_TRUE(capture->isEnabled()) << capture->toolTip().toStdString();

    // Without a turntable (a camera, a recording) the capture is guided, given depth.
    TemplatePanel withoutTurntable(bridge_.get());
    withoutTurntable.show();
    withoutTurntable.setResult(locked);
    EXPECT_TRUE(withoutTurntable.captureButton()->isEnabled());
    EXPECT_TRUE(withoutTurntable.captureButton()->toolTip().startsWith("Guided capture"))
        << withoutTurntable.captureButton()->toolTip().toStdString();
    EXPECT_TRUE(withoutTurntable.kindBox()->isVisible());
    auto colourOnly = std::make_shared<core::FrameResult>(*locked);
    auto frame = std::make_shared<core::Frame>(*locked->frame);
    frame->depth = cv::Mat();
    colourOnly->frame = frame;
    withoutTurntable.setResult(colourOnly);
    EXPECT_FALSE(withoutTurntable.captureButton()->isEnabled());
    EXPECT_EQ(withoutTurntable.captureButton()->toolTip(), TemplatePanel::kNeedsDepth);
    EXPECT_EQ(shownTooltip(*withoutTurntable.captureButton()), TemplatePanel::kNeedsDepth);
}

TEST_F(TemplatePanelTest, AGuidedCaptureTakesTheFirstViewOnceTheObjectIsStill) {
    TemplatePanel guided(bridge_.get());
    guided.setParameters(params_);
    guided.show();
    const auto locked = test::demoResult(test::kDemoCup);
    guided.setResult(locked);
    guided.kindBox()->setCurrentText("cup");
    QTest::mouseClick(guided.captureButton(), Qt::LeftButton);
    EXPECT_TRUE(guided.ring()->isVisible());
    EXPECT_FALSE(guided.captureButton()->isEnabled());  // capturing
    // The same still frame, shown again and again: after pose.guided.still_frames, view 1.
    for (int i = 0; i < 20 && guided.ring()->state().capturedYawsRad.empty(); ++i) {
        guided.setResult(locked);
        ASSERT_TRUE(QTest::qWaitFor([&] { return !guided.viewPending(); }, kCaptureTimeoutMs));
    }
    ASSERT_EQ(guided.ring()->state().capturedYawsRad.size(), 1u) << guided.ring()->state().hint;
    EXPECT_EQ(guided.progressBar()->value(), 1);
    EXPECT_TRUE(guided.views()[0].has_value());
    EXPECT_TRUE(guided.statusLabel()->text().startsWith("took view 1 of 3"))
        << guided.statusLabel()->text().toStdString();
    EXPECT_FALSE(guided.saveButton()->isEnabled());  // 2 views to go
    QTest::mouseClick(guided.cancelButton(), Qt::LeftButton);
    EXPECT_FALSE(guided.ring()->isVisible());
    EXPECT_TRUE(guided.views().empty());
}

TEST_F(TemplatePanelTest, CaptureReachesKRetakeReplacesOneViewAndSaveWritesALoadableLibrary) {
    waitForWorker();
    EXPECT_EQ(panel_->librariesLabel()->text(), "Loaded libraries: none yet");
    captureAll();
    ASSERT_EQ(panel_->views().size(), 3u);
    ASSERT_EQ(panel_->thumbnails()->count(), 3);
    for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(panel_->views()[std::size_t(i)]) << i;
        EXPECT_FALSE(panel_->thumbnails()->item(i)->icon().isNull()) << i;
    }
    EXPECT_TRUE(panel_->saveButton()->isEnabled());
    EXPECT_FALSE(panel_->retakeButton()->isEnabled()) << "no view selected";

    const auto before = panel_->views();
    panel_->thumbnails()->setCurrentRow(1);
    ASSERT_TRUE(panel_->retakeButton()->isEnabled());
    QTest::mouseClick(panel_->retakeButton(), Qt::LeftButton);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !panel_->viewPending(); }, kCaptureTimeoutMs));
    EXPECT_EQ(panel_->views()[0]->cloud, before[0]->cloud);
    EXPECT_EQ(panel_->views()[2]->cloud, before[2]->cloud);
    ASSERT_TRUE(panel_->views()[1]);
    EXPECT_NE(panel_->views()[1]->cloud, before[1]->cloud) << "view 2 was not replaced";
    EXPECT_EQ(panel_->views()[1]->index, 1);
    EXPECT_EQ(panel_->progressBar()->value(), 3);

    // A folder that cannot be created: the error is shown and logged, and the views stay.
    const fs::path blocker = libraryDir_.parent_path() / "a_file_not_a_folder";
    fs::create_directories(libraryDir_.parent_path());
    std::ofstream(blocker) << "x";
    core::ParameterSet bad = params_;
    bad.set(core::param::pose_library_dir, blocker.string());
    panel_->setParameters(bad);
    QTest::mouseClick(panel_->saveButton(), Qt::LeftButton);
    ASSERT_TRUE(
        QTest::qWaitFor([&] { return panel_->statusLabel()->text().contains("Could not save"); },
                        kCaptureTimeoutMs))
        << panel_->statusLabel()->text().toStdString();
    EXPECT_TRUE(log_.last().startsWith(QString::number(int(core::MessageLevel::Error))));
    EXPECT_EQ(panel_->views().size(), 3u);
    EXPECT_TRUE(panel_->saveButton()->isEnabled());

    panel_->setParameters(params_);
    QSignalSpy saved(panel_.get(), &TemplatePanel::librarySaved);
    QTest::mouseClick(panel_->saveButton(), Qt::LeftButton);
    ASSERT_TRUE(saved.wait(kCaptureTimeoutMs)) << panel_->statusLabel()->text().toStdString();
    const fs::path dir = libraryDir_ / "cup";
    EXPECT_EQ(saved.first().first().toString().toStdString(), dir.string());
    const core::TemplateLibrary loaded = core::loadTemplateLibrary(dir.string());
    EXPECT_EQ(loaded.name, "cup");
    EXPECT_EQ(loaded.kind, core::ObjectKind::Cup);
    EXPECT_EQ(loaded.k, 3);
    ASSERT_EQ(loaded.views.size(), 3u);
    EXPECT_EQ(loaded.views[1].cloud->size(), panel_->views()[1]->cloud->size());
    EXPECT_TRUE(panel_->librariesLabel()->text().contains("cup (3 views)"))
        << panel_->librariesLabel()->text().toStdString();
    EXPECT_FALSE(panel_->saveButton()->isEnabled()) << "saved already";
}

TEST_F(TemplatePanelTest, CancelStopsTheCaptureAndDropsTheViewOnTheWorker) {
    panel_->setResult(test::demoResult(test::kDemoCup));
    QTest::mouseClick(panel_->captureButton(), Qt::LeftButton);
    EXPECT_FALSE(panel_->captureButton()->isEnabled()) << "one capture at a time";
    ASSERT_TRUE(panel_->cancelButton()->isEnabled());
    ASSERT_TRUE(
        QTest::qWaitFor([&] { return panel_->progressBar()->value() == 1; }, kCaptureTimeoutMs));
    QTest::mouseClick(panel_->cancelButton(), Qt::LeftButton);  // view 2 is on the worker
    waitForWorker();
    EXPECT_TRUE(panel_->views().empty());
    EXPECT_EQ(panel_->thumbnails()->count(), 0);
    EXPECT_EQ(panel_->progressBar()->value(), 0);
    EXPECT_TRUE(panel_->statusLabel()->text().contains("cancelled after 1 of 3"))
        << panel_->statusLabel()->text().toStdString();
    EXPECT_FALSE(panel_->saveButton()->isEnabled());
    EXPECT_TRUE(panel_->captureButton()->isEnabled());
    EXPECT_FALSE(fs::exists(libraryDir_ / "cup"));
}

/// A turntable whose camera sees nothing: every view fails to segment.
class EmptyTurntable : public core::TurntableSource {
public:
    std::string name() const override { return "empty turntable"; }
    Eigen::Isometry3d cameraFromTurntable() const override { return Eigen::Isometry3d::Identity(); }
    core::Frame frame(const Eigen::Isometry3d&, int) override {
        core::Frame frame;
        frame.intrinsics.width = 64;
        frame.intrinsics.height = 48;
        frame.intrinsics.fx = frame.intrinsics.fy = 60.0;
        frame.intrinsics.cx = 31.5;
        frame.intrinsics.cy = 23.5;
        frame.color = cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0));
        frame.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.0f));
        return frame;
    }
};

TEST_F(TemplatePanelTest, AViewThatFailsIsReportedInThePanelAndTheLog) {
    TemplatePanel panel(bridge_.get(), [](const core::FrameResult&, const core::ParameterSet&) {
        return CaptureSetup{std::make_shared<EmptyTurntable>(), "cup", core::ObjectKind::Cup, {}};
    });
    QStringList log;
    QObject::connect(&panel, &TemplatePanel::logMessage,
                     [&log](core::MessageLevel level, const QString& text) {
                         if (level == core::MessageLevel::Warning) log << text;
                     });
    panel.setParameters(params_);
    panel.setResult(test::demoResult(test::kDemoCup));
    QTest::mouseClick(panel.captureButton(), Qt::LeftButton);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !log.isEmpty(); }, kCaptureTimeoutMs));
    EXPECT_TRUE(log.first().startsWith("view 1 of 3: no object")) << log.first().toStdString();
    EXPECT_EQ(panel.statusLabel()->text(), log.first());
    EXPECT_EQ(panel.thumbnails()->item(0)->text(), "1 failed");
    EXPECT_EQ(panel.views().size(), 3u);
    EXPECT_FALSE(panel.saveButton()->isEnabled());
    EXPECT_TRUE(panel.retakeButton()->isEnabled()) << "the failed view is selected for a retake";
}

TEST_F(TemplatePanelTest, ALibraryLeftOutIsLoggedAsAWarningOnce) {
    const fs::path metadata = libraryDir_ / "broken" / "metadata.json";
    fs::create_directories(metadata.parent_path());
    std::ofstream(metadata) << R"({"schema": "1"})";
    WorkerBridge bridge(nullptr, std::make_unique<core::Pipeline>(params_));
    bridge.start();
    TemplatePanel panel(&bridge, {});
    QStringList warnings;
    QObject::connect(&panel, &TemplatePanel::logMessage,
                     [&warnings](core::MessageLevel level, const QString& text) {
                         if (level == core::MessageLevel::Warning) warnings << text;
                     });
    panel.setParameters(params_);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !warnings.isEmpty(); }, kCaptureTimeoutMs));
    EXPECT_TRUE(warnings.first().startsWith(
        "Template library left out: " + QString::fromStdString(metadata.string()) + ": schema"))
        << warnings.first().toStdString();
    // Listed again (a new set of turntables): the panel shows it, the log does not repeat it.
    bool listed = false;
    panel.setTurntables({});
    bridge.post("test marker",
                [&listed](core::FrameProcessor&) { return [&listed] { listed = true; }; });
    ASSERT_TRUE(QTest::qWaitFor([&] { return listed; }, kCaptureTimeoutMs));
    EXPECT_EQ(warnings.size(), 1) << warnings.join('\n').toStdString();
    EXPECT_TRUE(panel.librariesLabel()->text().contains("Not loaded: "))
        << panel.librariesLabel()->text().toStdString();
}

TEST(PosePanelTest, ShowsTheDistanceToEveryTemplateAndTheBestHighlighted) {
    PosePanel panel;
    panel.show();
    EXPECT_EQ(panel.messageLabel()->text(), PosePanel::kNoPose);
    const auto result = test::demoPoseResult();
    ASSERT_TRUE(result && result->pose) << (result ? result->status : std::string("no result"));
    const core::PoseEstimate& e = result->pose->estimate;
    panel.setResult(result);
    ASSERT_EQ(panel.templateDistances()->rowCount(), 6);
    EXPECT_EQ(panel.highlightedTemplate(), e.coarse.best);
    EXPECT_TRUE(panel.templateDistances()->item(e.coarse.best, 1)->font().bold());
    EXPECT_EQ(panel.field("Library"), "cup");
    EXPECT_EQ(panel.field("Method"), QString::fromStdString(core::poseMethodName(e.method)));
    EXPECT_EQ(panel.field("Fit"), e.good ? "good" : "poor");
    EXPECT_EQ(panel.libraryDistances()->rowCount(), 1);
    EXPECT_EQ(panel.stageTimes()->rowCount(), int(e.timings.size() + e.precise.timings.size()));
    EXPECT_GT(panel.stageTimes()->rowCount(), 0);
    EXPECT_EQ(panel.messageLabel()->text(), QString::fromStdString(e.status));

    panel.setResult(test::demoResult(test::kDemoCup));  // no library: no pose
    EXPECT_EQ(panel.messageLabel()->text(), PosePanel::kNoPose);
}

}  // namespace
}  // namespace lasergrasp::ui
