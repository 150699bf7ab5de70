#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>

#include "runtime/Pipeline.h"
#include "support/SyntheticSource.h"
#include "ui/WorkerBridge.h"

namespace lasergrasp::ui {
namespace {

using test::SyntheticSource;

/// Runs the event loop as the application does (waking at once for every posted event) until
/// `done` holds; false on timeout. QTest::qWaitFor would sleep between rounds and so coalesce
/// by itself.
template <typename Predicate>
bool runEventLoopUntil(Predicate done, int timeoutMs) {
    QEventLoop loop;
    QTimer check;
    check.setInterval(1);
    QObject::connect(&check, &QTimer::timeout, [&] {
        if (done()) loop.quit();
    });
    QTimer::singleShot(timeoutMs, &loop, &QEventLoop::quit);
    check.start();
    loop.exec();
    return done();
}

TEST(WorkerBridgeTest, DeliversTheLastFrameAndNeverFloodsTheGui) {
    constexpr std::uint64_t kFrames = 400;  // unpaced: far faster than the redraw interval
    WorkerBridge bridge(std::make_unique<SyntheticSource>(kFrames),
                        std::make_unique<core::Pipeline>());
    int emitted = 0;
    std::uint64_t lastSequence = 0;
    QObject::connect(&bridge, &WorkerBridge::resultReady, [&](const DisplayResult& display) {
        ++emitted;
        lastSequence = display.result->frame->sequence;
    });
    QElapsedTimer clock;
    clock.start();
    bridge.start();
    ASSERT_TRUE(runEventLoopUntil([&] { return bridge.drained(); }, 30000));
    const qint64 elapsedMs = clock.elapsed();

    EXPECT_EQ(lastSequence, kFrames - 1);  // the newest result is always drawn last
    EXPECT_GE(emitted, 1);
    EXPECT_LE(emitted, elapsedMs / WorkerBridge::kCoalesceMs + 2);
    const BridgeStats stats = bridge.stats();
    EXPECT_TRUE(stats.sourceEnded);
    EXPECT_EQ(stats.worker.grabbed, kFrames);
    EXPECT_EQ(stats.worker.processed + stats.worker.dropped, kFrames);
    EXPECT_LE(std::uint64_t(emitted), stats.worker.processed);
    EXPECT_EQ(bridge.latest().result->frame->sequence, kFrames - 1);
}

TEST(WorkerBridgeTest, ConvertsTheColourImageToAnIndependentRgbCopy) {
    cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));  // B, G, R
    bgr.at<cv::Vec3b>(1, 2) = cv::Vec3b(255, 0, 0);      // pure blue
    const QImage image = WorkerBridge::toQImage(bgr);
    bgr.setTo(cv::Scalar(0, 0, 0));  // the copy must not see this
    ASSERT_EQ(image.size(), QSize(3, 2));
    EXPECT_EQ(image.pixelColor(0, 0), QColor(30, 20, 10));
    EXPECT_EQ(image.pixelColor(2, 1), QColor(0, 0, 255));
    EXPECT_TRUE(WorkerBridge::toQImage(cv::Mat()).isNull());
    EXPECT_TRUE(WorkerBridge::toQImage(cv::Mat(2, 2, CV_32FC1)).isNull());
}

TEST(WorkerBridgeTest, ForwardsLaserAimAndWorkerMessages) {
    auto source = std::make_unique<SyntheticSource>(3);
    SyntheticSource* raw = source.get();  // owned by the worker, alive as long as the bridge
    WorkerBridge bridge(std::move(source), std::make_unique<core::Pipeline>());
    QSignalSpy messages(&bridge, &WorkerBridge::message);
    bridge.aimLaserAt(QPointF(12.5, 30.0));
    ASSERT_TRUE(raw->lastAim().has_value());
    EXPECT_FLOAT_EQ(raw->lastAim()->x, 12.5f);
    EXPECT_FLOAT_EQ(raw->lastAim()->y, 30.0f);

    bridge.start();
    // The end-of-source message comes from the capture thread and arrives queued.
    ASSERT_TRUE(QTest::qWaitFor([&] { return messages.count() >= 1; }, 10000));
    EXPECT_EQ(messages.first().at(0).value<core::MessageLevel>(), core::MessageLevel::Info);
    EXPECT_FALSE(messages.first().at(1).toString().isEmpty());
}

/// An arm said to be moving, whose halts are recorded.
class MovingArmProcessor : public core::FrameProcessor {
public:
    core::FrameResult process(const core::FramePtr&) override { return {}; }
    void emergencyStop(core::StopCause cause) override { causes.push_back(cause); }
    bool armMoving() const override { return moving; }
    std::atomic<bool> moving{true};
    std::vector<core::StopCause> causes;  ///< read only once the bridge is stopped
};

TEST(WorkerBridgeTest, AGuiThreadThatStopsAnsweringHaltsAMovingArmAndSaysWhy) {
    auto processor = std::make_unique<MovingArmProcessor>();
    MovingArmProcessor* arm = processor.get();
    WorkerBridge bridge(nullptr, std::move(processor));
    QSignalSpy messages(&bridge, &WorkerBridge::message);
    bridge.setParameters(core::ParameterSet());  // the watchdogs on, at their defaults
    bridge.start();
    QTest::qWait(300);  // heartbeats while the event loop runs: no halt
    ASSERT_TRUE(messages.isEmpty()) << messages.first().at(1).toString().toStdString();
    std::this_thread::sleep_for(std::chrono::milliseconds(700));  // the GUI thread hangs
    ASSERT_TRUE(QTest::qWaitFor([&] { return messages.count() >= 1; }, 2000));
    EXPECT_EQ(messages.first().at(0).value<core::MessageLevel>(), core::MessageLevel::Warning);
    EXPECT_TRUE(
        messages.first().at(1).toString().startsWith("arm halted: the screen did not answer for "))
        << messages.first().at(1).toString().toStdString();
    bridge.stop();
    // The halt, and Worker::stop()'s own E-stop.
    ASSERT_EQ(arm->causes.size(), 2u);
    EXPECT_EQ(arm->causes.front(), core::StopCause::ScreenSilent);
}

TEST(WorkerBridgeTest, InLockstepModeTheWatchdogsAreOff) {
    auto processor = std::make_unique<MovingArmProcessor>();
    WorkerBridge bridge(nullptr, std::move(processor));
    QSignalSpy messages(&bridge, &WorkerBridge::message);
    bridge.setParameters(core::ParameterSet());
    bridge.setLockstep(true);
    bridge.start();
    QTest::qWait(200);
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    QTest::qWait(100);
    EXPECT_TRUE(messages.isEmpty()) << messages.first().at(1).toString().toStdString();
}

TEST(WorkerBridgeTest, StopsAnEndlessSourcePromptly) {
    WorkerBridge bridge(std::make_unique<SyntheticSource>(UINT64_MAX, std::chrono::milliseconds(5)),
                        std::make_unique<core::Pipeline>());
    QSignalSpy results(&bridge, &WorkerBridge::resultReady);
    bridge.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return results.count() >= 2; }, 10000));
    QElapsedTimer clock;
    clock.start();
    bridge.stop();
    // Within one grab (5 ms) and one pipeline run on a 160x120 frame; the bound only catches
    // a stop that waits for the source to end or for a queue to empty.
    EXPECT_LT(clock.elapsed(), 2000);
}

}  // namespace
}  // namespace lasergrasp::ui
