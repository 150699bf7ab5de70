#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/Worker.h"
#include "sensor/FrameLimitSource.h"

using namespace lasergrasp::core;
using namespace std::chrono_literals;

namespace {

/// A source that makes small frames at a fixed pace.
class CountingSource : public FrameSource {
public:
    explicit CountingSource(std::chrono::milliseconds period) : period_(period) {}
    std::string name() const override { return "counting"; }
    SourceInfo info() const override {
        SourceInfo i;
        i.name = name();
        i.rateHz = 1000.0 / double(period_.count());
        return i;
    }
    std::optional<Frame> grab() override {
        std::this_thread::sleep_for(period_);
        Frame f;
        f.intrinsics.width = 8;
        f.intrinsics.height = 6;
        f.color = cv::Mat(6, 8, CV_8UC3, cv::Scalar(1, 2, 3));
        f.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(1.0f));
        f.sequence = next_++;
        return f;
    }

private:
    std::chrono::milliseconds period_;
    std::uint64_t next_ = 0;
};

/// A recording whose third frame cannot be read: it stops there, saying why.
class FailingSource : public CountingSource {
public:
    FailingSource() : CountingSource(std::chrono::milliseconds(1)) {}
    std::optional<Frame> grab() override {
        if (++grabs_ == 3) return std::nullopt;
        return CountingSource::grab();
    }
    std::string lastError() const override { return grabs_ >= 3 ? "frame 3: not a PNG" : ""; }

private:
    int grabs_ = 0;
};

/// A processor that takes a fixed time and can be told to throw on some frames.
class SlowProcessor : public FrameProcessor {
public:
    SlowProcessor(std::chrono::milliseconds cost, std::uint64_t throwEvery)
        : cost_(cost), throwEvery_(throwEvery) {}
    FrameResult process(const FramePtr& frame) override {
        std::this_thread::sleep_for(cost_);
        if (throwEvery_ && frame->sequence % throwEvery_ == 0) {
            throw std::runtime_error("stage exploded");
        }
        FrameResult r;
        r.status = "ok";
        return r;
    }

private:
    std::chrono::milliseconds cost_;
    std::uint64_t throwEvery_;
};

/// Collects what the worker publishes.
struct Collector {
    std::mutex mutex;
    std::vector<FrameResultPtr> results;
    std::vector<std::string> messages;
    Worker::Callbacks callbacks() {
        return {[this](FrameResultPtr r) {
                    std::lock_guard<std::mutex> l(mutex);
                    results.push_back(std::move(r));
                },
                [this](MessageLevel, const std::string& m) {
                    std::lock_guard<std::mutex> l(mutex);
                    messages.push_back(m);
                }};
    }
};

}  // namespace

TEST(Worker, DropsStaleFramesInsteadOfQueueingThem) {
    Collector out;
    Worker worker(std::make_unique<FrameLimitSource>(std::make_unique<CountingSource>(1ms), 60),
                  std::make_unique<SlowProcessor>(10ms, 0), out.callbacks());
    worker.start();
    ASSERT_TRUE(worker.waitUntilDrained(10s));
    const WorkerStats s = worker.stats();
    worker.stop();
    EXPECT_EQ(s.grabbed, 60u);
    EXPECT_GT(s.dropped, 20u) << "a 10x slower pipeline must drop most frames";
    EXPECT_EQ(s.processed + s.dropped, s.grabbed);
    ASSERT_FALSE(out.results.empty());
    EXPECT_EQ(out.results.back()->frame->sequence, 59u) << "the newest frame is always processed";
    for (std::size_t i = 1; i < out.results.size(); ++i) {
        EXPECT_GT(out.results[i]->frame->sequence, out.results[i - 1]->frame->sequence);
    }
}

TEST(Worker, MarksTheFramesThatOverranTheCamerasFramePeriodLate) {
    const auto run = [](std::chrono::milliseconds period, std::chrono::milliseconds cost) {
        Collector out;
        Worker worker(
            std::make_unique<FrameLimitSource>(std::make_unique<CountingSource>(period), 12),
            std::make_unique<SlowProcessor>(cost, 0), out.callbacks());
        worker.start();
        EXPECT_TRUE(worker.waitUntilDrained(10s));
        const WorkerStats s = worker.stats();
        worker.stop();
        std::uint64_t late = 0;
        for (const auto& r : out.results) late += r->late ? 1 : 0;
        EXPECT_EQ(late, s.late);
        return std::pair(s.late, s.processed);
    };
    const auto [lateFast, processedFast] = run(5ms, 15ms);  // 3 frame periods per frame
    EXPECT_EQ(lateFast, processedFast);
    const auto [lateSlow, processedSlow] = run(40ms, 2ms);  // a twentieth of one
    EXPECT_EQ(lateSlow, 0u);
    EXPECT_GT(processedSlow, 0u);
}

TEST(Worker, StopsPromptly) {
    Collector out;
    Worker worker(std::make_unique<CountingSource>(5ms), std::make_unique<SlowProcessor>(5ms, 0),
                  out.callbacks());
    worker.start();
    std::this_thread::sleep_for(50ms);
    const auto t0 = std::chrono::steady_clock::now();
    worker.stop();
    const auto ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0);
    EXPECT_LT(ms.count(), 200.0);
    EXPECT_FALSE(worker.isRunning());
}

TEST(Worker, ThrowingStageBecomesErrorResultAndWorkerGoesOn) {
    Collector out;
    Worker worker(std::make_unique<FrameLimitSource>(std::make_unique<CountingSource>(3ms), 20),
                  std::make_unique<SlowProcessor>(0ms, 2), out.callbacks());
    worker.start();
    ASSERT_TRUE(worker.waitUntilDrained(10s));
    worker.stop();
    int errors = 0, oks = 0;
    for (const auto& r : out.results) {
        if (r->ok()) {
            ++oks;
        } else {
            ++errors;
            EXPECT_NE(r->error.find("stage exploded"), std::string::npos);
            EXPECT_EQ(r->frame->sequence % 2, 0u);
        }
    }
    EXPECT_GT(errors, 0);
    EXPECT_GT(oks, 0) << "frames after a throwing one must still be processed";
    EXPECT_EQ(worker.stats().errors, static_cast<std::uint64_t>(errors));
}

TEST(Worker, RunsCommandsInOrderAndSurvivesThrowingCommands) {
    Collector out;
    Worker worker(nullptr, std::make_unique<SlowProcessor>(0ms, 0), out.callbacks());
    std::vector<std::string> order;
    std::mutex m;
    auto record = [&](std::string name) {
        return WorkerCommand{name, [&, name](FrameProcessor&) {
                                 std::lock_guard<std::mutex> l(m);
                                 order.push_back(name);
                             }};
    };
    worker.post(record("a"));
    worker.post({"bad", [](FrameProcessor&) { throw std::runtime_error("no arm"); }});
    worker.post(record("b"));
    worker.start();
    ASSERT_TRUE(worker.waitUntilDrained(5s));
    worker.stop();
    EXPECT_EQ(order, (std::vector<std::string>{"a", "b"}));
    ASSERT_EQ(out.messages.size(), 1u);
    EXPECT_NE(out.messages[0].find("no arm"), std::string::npos);
    EXPECT_EQ(worker.stats().commands, 3u);
}

/// A processor whose frames take `cost` and which counts its E-stops.
class EmergencyStopCounter : public SlowProcessor {
public:
    explicit EmergencyStopCounter(std::chrono::milliseconds cost) : SlowProcessor(cost, 0) {}
    void emergencyStop(StopCause) override { ++stops; }
    std::atomic<int> stops{0};
};

TEST(Worker, TheEmergencyStopWaitsForNoFrameAndStopHaltsTheArmFirst) {
    Collector out;
    auto processor = std::make_unique<EmergencyStopCounter>(1000ms);
    EmergencyStopCounter* counter = processor.get();
    Worker worker(std::make_unique<CountingSource>(1ms), std::move(processor), out.callbacks());
    worker.start();
    std::this_thread::sleep_for(50ms);  // inside the first one-second frame
    const auto before = std::chrono::steady_clock::now();
    worker.emergencyStop();
    EXPECT_EQ(counter->stops, 1);
    EXPECT_LT(std::chrono::steady_clock::now() - before, 10ms);
    EXPECT_EQ(worker.stats().processed, 0u);  // the frame is still running
    worker.stop();
    EXPECT_EQ(counter->stops, 2);
}

TEST(Worker, ReportsTheEndOfTheSource) {
    Collector out;
    Worker worker(std::make_unique<FrameLimitSource>(std::make_unique<CountingSource>(1ms), 3),
                  std::make_unique<SlowProcessor>(0ms, 0), out.callbacks());
    worker.start();
    ASSERT_TRUE(worker.waitUntilDrained(5s));
    EXPECT_TRUE(worker.sourceEnded());
    worker.stop();
    ASSERT_FALSE(out.messages.empty());
    EXPECT_NE(out.messages.back().find("no more frames"), std::string::npos);
}

TEST(Worker, SaysWhenTheSourceStoppedOnAnErrorRatherThanAtItsEnd) {
    Collector out;
    Worker worker(std::make_unique<FailingSource>(), std::make_unique<SlowProcessor>(0ms, 0),
                  out.callbacks());
    worker.start();
    ASSERT_TRUE(worker.waitUntilDrained(5s));
    worker.stop();
    EXPECT_EQ(worker.stats().sourceError, "the source stopped: frame 3: not a PNG");
    EXPECT_EQ(worker.stats().grabbed, 2u);
    ASSERT_FALSE(out.messages.empty());
    EXPECT_NE(out.messages.back().find("frame 3: not a PNG"), std::string::npos);

    Worker ended(std::make_unique<FrameLimitSource>(std::make_unique<CountingSource>(1ms), 2),
                 std::make_unique<SlowProcessor>(0ms, 0), out.callbacks());
    ended.start();
    ASSERT_TRUE(ended.waitUntilDrained(5s));
    ended.stop();
    EXPECT_EQ(ended.stats().sourceError, "");
}
