#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "runtime/LockstepGate.h"
#include "runtime/Worker.h"
#include "support/SyntheticSource.h"

namespace lasergrasp::core {
namespace {

/// A pipeline far slower than the unpaced source: without the gate the worker drops frames.
class SlowProcessor : public core::FrameProcessor {
public:
    core::FrameResult process(const core::FramePtr& frame) override {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (frame->sequence == kThrowingFrame) throw std::runtime_error("stage failed");
        core::FrameResult result;
        result.frame = frame;
        return result;
    }
    static constexpr std::uint64_t kThrowingFrame = 7;
};

core::WorkerStats run(std::unique_ptr<core::FrameSource> source,
                      std::unique_ptr<core::FrameProcessor> processor) {
    core::Worker worker(std::move(source), std::move(processor), {});
    worker.start();
    EXPECT_TRUE(worker.waitUntilDrained(std::chrono::seconds(30)));
    worker.stop();
    return worker.stats();
}

constexpr std::uint64_t kFrames = 20;

TEST(LockstepGateTest, WithoutTheGateASlowPipelineMissesFrames) {
    const core::WorkerStats stats =
        run(std::make_unique<lasergrasp::test::SyntheticSource>(kFrames),
            std::make_unique<SlowProcessor>());
    EXPECT_GT(stats.dropped, 0u);  // else the test below would prove nothing
}

TEST(LockstepGateTest, ThroughTheGateEveryFrameIsProcessedEvenWhenAStageThrows) {
    auto gate = std::make_shared<LockstepGate>();
    const core::WorkerStats stats =
        run(gate->wrap(std::make_unique<lasergrasp::test::SyntheticSource>(kFrames)),
            gate->wrap(std::make_unique<SlowProcessor>()));
    EXPECT_EQ(stats.grabbed, kFrames);
    EXPECT_EQ(stats.dropped, 0u);
    EXPECT_EQ(stats.processed, kFrames);
    EXPECT_EQ(stats.errors, 1u);
}

TEST(LockstepGateTest, OpeningTheGateReleasesASourceWaitingForAFrameNobodyWillProcess) {
    // As when the worker stops between handing a frame out and processing it.
    auto gate = std::make_shared<LockstepGate>();
    auto source = gate->wrap(std::make_unique<lasergrasp::test::SyntheticSource>(3));
    ASSERT_TRUE(source->grab().has_value());
    std::thread opener([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        gate->open();
    });
    const auto start = std::chrono::steady_clock::now();
    EXPECT_TRUE(source->grab().has_value());
    const auto waited = std::chrono::steady_clock::now() - start;
    opener.join();
    EXPECT_GE(waited, std::chrono::milliseconds(40));  // it did wait for the pipeline
    EXPECT_LT(waited, LockstepGate::kStallTimeout / 2);
}

TEST(LockstepGateTest, TheEmergencyStopPassesThroughTheGate) {
    struct Stoppable : core::FrameProcessor {
        core::FrameResult process(const core::FramePtr&) override { return {}; }
        void emergencyStop(core::StopCause) override { ++stops; }
        int stops = 0;
    };
    auto inner = std::make_unique<Stoppable>();
    const Stoppable* stoppable = inner.get();
    auto gate = std::make_shared<LockstepGate>();
    const auto gated = gate->wrap(std::move(inner));
    gated->emergencyStop(core::StopCause::User);
    EXPECT_EQ(stoppable->stops, 1);
}

}  // namespace
}  // namespace lasergrasp::core
