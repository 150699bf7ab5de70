// Recordings in the GUI: a real TUM frame replayed and drawn, the transport controls, and
// File > Record writing a folder that plays back.
#include <filesystem>

#include <gtest/gtest.h>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTest>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/OpenSource.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "support/ImageCompare.h"
#include "support/SourceFiles.h"
#include "support/SyntheticSource.h"
#include "support/TempFolder.h"
#include "support/TestData.h"
#include "ui/DetectionOverlay.h"
#include "ui/ImageView.h"
#include "ui/LaserLabelDialog.h"
#include "ui/LogPanel.h"
#include "ui/MainWindow.h"
#include "ui/TransportBar.h"

namespace lasergrasp::ui {
namespace {

namespace fs = std::filesystem;

class RecordingPlayback : public test::TempFolderTest {
protected:
    std::string tumFolder(int frames) {
        return test::writeRealTumFolder(path("tum"), frames,
                                        R"({"fx":525,"fy":525,"cx":319.5,"cy":239.5})");
    }

    static cv::Mat toMat(const QImage& image) {
        const QImage rgb = image.convertToFormat(QImage::Format_BGR888);
        return cv::Mat(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.bits()),
                       std::size_t(rgb.bytesPerLine()))
            .clone();
    }
};

TEST_F(RecordingPlayback, AReplayedRealTumFrameIsDrawnWithTheTransportBar) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    const std::string folder = tumFolder(3);
    WorkerBridge bridge(core::openSource(core::SourceUri::parse("tum:" + folder), {}),
                        std::make_unique<core::Pipeline>());
    bridge.setLockstep(true);
    MainWindow window(bridge, core::ParameterSet(), {/*screenshotMode=*/true});
    window.resize(1280, 800);
    window.show();
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 60000));
    QTest::qWait(50);
    const QImage shot = window.grabWindow();
    const std::string out = std::string(LASERGRASP_GUI_TEST_OUTPUT) + "/replayed_tum.png";
    fs::create_directories(LASERGRASP_GUI_TEST_OUTPUT);
    shot.save(QString::fromStdString(out));

    // The image view shows the real frame: its drawn area against the frame itself.
    const ImageView* view = window.imageView();
    const QRectF drawn = view->imageToWidget().mapRect(QRectF(0, 0, 640, 480));
    const QPoint origin = view->mapTo(&window, QPoint(0, 0));
    const cv::Rect area(origin.x() + int(drawn.x()), origin.y() + int(drawn.y()),
                        int(drawn.width()), int(drawn.height()));
    ASSERT_GT(area.width, 200) << out;
    const cv::Mat frame = cv::imread(test::sharedDataPath("tum-frame/color.png"));
    cv::Mat expected;
    cv::resize(frame, expected, area.size(), 0, 0, cv::INTER_AREA);
    const double similarity = test::ssim(toMat(shot)(area), expected);
    EXPECT_GT(similarity, 0.6) << "the image view does not show the TUM frame; see " << out;

    TransportBar* transport = window.transportBar();
    EXPECT_TRUE(transport->isVisible());
    EXPECT_EQ(transport->positionLabel()->text(), "frame 3 / 3 at 30.0 Hz");
    EXPECT_EQ(transport->speedBox()->currentIndex(), int(TransportBar::Speed::EveryFrame));
}

TEST_F(RecordingPlayback, PauseStepAndSeekDriveThePlayback) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    WorkerBridge bridge(core::openSource(core::SourceUri::parse("tum:" + tumFolder(5)), {}),
                        std::make_unique<core::Pipeline>());
    MainWindow window(bridge, core::ParameterSet(), {/*screenshotMode=*/true});
    TransportBar* transport = window.transportBar();
    transport->playPauseButton()->click();  // pause before the first frame
    EXPECT_EQ(transport->playPauseButton()->text(), "Play");
    EXPECT_TRUE(transport->stepButton()->isEnabled());
    window.show();
    bridge.start();
    QTest::qWait(200);
    EXPECT_EQ(bridge.stats().worker.grabbed, 0u) << "paused";
    transport->stepButton()->click();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.stats().worker.processed == 1; }, 30000));
    transport->positionSlider()->setValue(3);
    emit transport->positionSlider()->sliderReleased();
    transport->stepButton()->click();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.stats().worker.processed == 2; }, 30000));
    ASSERT_TRUE(QTest::qWaitFor([&] { return bool(bridge.latest().result); }, 5000));
    EXPECT_TRUE(QTest::qWaitFor([&] { return bridge.latest().result->frame->sequence == 3; }, 5000))
        << "the step after the seek shows frame 3, not " << bridge.latest().result->frame->sequence;
    transport->playPauseButton()->click();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 30000));
    EXPECT_EQ(bridge.stats().worker.grabbed, 3u) << "frames 0, 3 and 4";
}

TEST_F(RecordingPlayback, RecordWritesAFolderThatPlaysBack) {
    WorkerBridge bridge(std::make_unique<test::SyntheticSource>(20, std::chrono::milliseconds(5)),
                        std::make_unique<core::Pipeline>());
    MainWindow window(bridge, core::ParameterSet(), {/*screenshotMode=*/true});
    window.setRecordingsDir(QString::fromStdString(path("recordings")));
    EXPECT_FALSE(window.transportBar()->isVisible()) << "not for a live source";
    window.recordAction()->setChecked(true);
    window.show();
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 30000));
    const QLabel* label = window.findChild<QLabel*>("recordingLabel");
    ASSERT_NE(label, nullptr);
    EXPECT_TRUE(QTest::qWaitFor([&] { return label->text().contains("20 frames"); }, 5000))
        << label->text().toStdString();
    EXPECT_TRUE(label->text().startsWith("REC 0:0")) << "elapsed m:ss";
    EXPECT_TRUE(label->isVisible());
    window.recordAction()->setChecked(false);
    const auto folders = std::vector<fs::path>(fs::directory_iterator(path("recordings")), {});
    ASSERT_EQ(folders.size(), 1u);
    EXPECT_TRUE(fs::exists(folders[0] / "session.json"));
    EXPECT_TRUE(fs::exists(folders[0] / "events.jsonl"));
    const auto replay = core::openSource(core::SourceUri::parse("tum:" + folders[0].string()), {});
    EXPECT_EQ(replay->info().frameCount, 20u) << "every frame the source delivered";
}

TEST_F(RecordingPlayback, TheLabellingAidPrefillsCorrectsAndSavesLabels) {
    // Three simulated frames with the laser on, written as an image folder.
    core::SimulatedSource simulation(core::demoScene(), core::ParameterSet(), false);
    fs::create_directories(path("frames"));
    std::vector<cv::Point2f> truth;
    for (int i = 0; i < 3; ++i) {
        const auto frame = simulation.grabWithTruth();
        cv::imwrite(path("frames/" + std::to_string(i) + ".png"), frame->frame.color);
        truth.push_back(frame->truth.laser.pixel);
    }
    const QString labels = QString::fromStdString(path("frames/labels.csv"));
    LaserLabelDialog dialog(
        core::openSource(core::SourceUri::parse("images:" + path("frames")), {}),
        core::ParameterSet(), labels);
    dialog.show();
    const core::LaserLabel& prefilled = dialog.labels().at(0);
    ASSERT_TRUE(prefilled.visible) << "prefilled from the detector";
    EXPECT_LT(cv::norm(prefilled.pixel - truth[0]), 4.0);
    EXPECT_TRUE(dialog.statusLabel()->text().contains("detector, not checked"));
    dialog.showFrame(1);
    dialog.markDot({100.0, 50.0});
    EXPECT_TRUE(dialog.statusLabel()->text().contains("by you"));
    dialog.showFrame(2);
    dialog.markNoDot();
    ASSERT_TRUE(dialog.save());
    dialog.showFrame(0);
    fs::create_directories(LASERGRASP_GUI_TEST_OUTPUT);
    const QImage shot = dialog.grab().toImage();
    shot.save(QString(LASERGRASP_GUI_TEST_OUTPUT) + "/label_dialog.png");
    // The mark at the prefilled dot is drawn in the laser's colour.
    const cv::Mat pixels = toMat(shot);
    cv::Mat mask;
    const QColor laser = DetectionOverlay::kLaser;
    const cv::Scalar colour(laser.blue(), laser.green(), laser.red());
    cv::inRange(pixels, colour, colour, mask);
    EXPECT_GT(cv::countNonZero(mask), 10) << "no mark drawn; see label_dialog.png";
    const auto saved = core::readLaserLabels(labels.toStdString());
    ASSERT_EQ(saved.size(), 3u);
    EXPECT_FLOAT_EQ(saved.at(1).pixel.x, 100.0f);
    EXPECT_FALSE(saved.at(2).visible);
    LaserLabelDialog again(core::openSource(core::SourceUri::parse("images:" + path("frames")), {}),
                           core::ParameterSet(), labels);
    EXPECT_FLOAT_EQ(again.labels().at(1).pixel.y, 50.0f) << "saved labels are loaded again";
    EXPECT_THROW(
        LaserLabelDialog(std::make_unique<test::SyntheticSource>(2), core::ParameterSet(), labels),
        std::invalid_argument)
        << "a live source cannot be labelled";
}

TEST_F(RecordingPlayback, OpenRecordingMovesTheSessionOrKeepsTheSourceAndSaysWhy) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    WorkerBridge bridge(std::make_unique<test::SyntheticSource>(1000, std::chrono::milliseconds(5)),
                        std::make_unique<core::Pipeline>());
    MainWindowOptions options{/*screenshotMode=*/true};
    options.openSession = [](const std::string& uri, const core::ParameterSet& params) {
        return Session{core::openSource(core::SourceUri::parse(uri), {}),
                       std::make_unique<core::Pipeline>(params),
                       {}};
    };
    MainWindow window(bridge, core::ParameterSet(), options);
    window.show();
    bridge.start();
    window.openRecording("video:/nonexistent/clip.avi");
    EXPECT_EQ(bridge.sourceName(), "synthetic") << "the source goes on";
    EXPECT_TRUE(window.logPanel()->text().contains(
        "Cannot open video:/nonexistent/clip.avi: /nonexistent/clip.avi: no such video file"))
        << window.logPanel()->text().toStdString();
    EXPECT_FALSE(window.transportBar()->isVisible());
    window.openRecording(QString::fromStdString("tum:" + tumFolder(3)));
    EXPECT_EQ(bridge.sourceName().left(4), "tum:");
    ASSERT_TRUE(QTest::qWaitFor([&] { return bridge.drained(); }, 30000));
    EXPECT_EQ(bridge.stats().worker.grabbed, 3u);
    window.transportBar()->refresh();
    EXPECT_TRUE(window.transportBar()->isVisible());
}

}  // namespace
}  // namespace lasergrasp::ui
