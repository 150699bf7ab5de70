#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "params/ParameterTable.h"
#include "runtime/SafetyWatchdog.h"

using namespace lasergrasp::core;
using namespace std::chrono_literals;
using Clock = SafetyWatchdog::Clock;

namespace {

/// A watchdog over a flag for "the arm moves" that records its halts.
struct Watched {
    std::atomic<bool> moving{true};
    std::vector<WatchdogTrip> halts;
    SafetyWatchdog watchdog{watchdogOptionsFrom(ParameterSet()),
                            {[this] { return moving.load(); },
                             [this](const WatchdogTrip& trip) { halts.push_back(trip); }}};
};

}  // namespace

TEST(SafetyWatchdog, ASilentCameraHaltsAMovingArmOnceAndSaysForHowLong) {
    Watched w;
    const Clock::time_point t0 = Clock::now();
    w.watchdog.frameArrived(t0);
    w.watchdog.frameProcessed(t0);
    EXPECT_FALSE(w.watchdog.check(t0 + 150ms));
    const auto trip = w.watchdog.check(t0 + 210ms);
    ASSERT_TRUE(trip);
    EXPECT_EQ(trip->cause, StopCause::CameraSilent);
    EXPECT_EQ(trip->message, "arm halted: no camera frame for 210 ms (limit 200 ms)");
    EXPECT_FALSE(w.watchdog.check(t0 + 400ms)) << "halted once, not every poll";
    EXPECT_EQ(w.halts.size(), 1u);
    // Frames again, then silence again: a new spell, a new halt.
    w.watchdog.frameArrived(t0 + 500ms);
    w.watchdog.frameProcessed(t0 + 500ms);
    EXPECT_FALSE(w.watchdog.check(t0 + 510ms));
    EXPECT_TRUE(w.watchdog.check(t0 + 720ms));
    EXPECT_EQ(w.halts.size(), 2u);
}

TEST(SafetyWatchdog, AnArmAtRestIsNeverHaltedWhateverIsSilent) {
    Watched w;
    w.moving = false;
    const Clock::time_point t0 = Clock::now();
    w.watchdog.frameArrived(t0);
    w.watchdog.screenAnswered(t0);
    EXPECT_FALSE(w.watchdog.check(t0 + 10s));
    EXPECT_TRUE(w.halts.empty());
}

TEST(SafetyWatchdog, AStalePipelineAndASilentScreenHaltToo) {
    Watched w;
    const Clock::time_point t0 = Clock::now();
    w.watchdog.frameProcessed(t0);  // the pipeline's newest finished frame
    w.watchdog.frameArrived(t0 + 290ms);
    const auto stale = w.watchdog.check(t0 + 310ms);
    ASSERT_TRUE(stale);
    EXPECT_EQ(stale->cause, StopCause::FrameStale);

    Watched screen;
    const Clock::time_point t1 = Clock::now();
    EXPECT_FALSE(screen.watchdog.check(t1 + 10s)) << "no heartbeat yet: no screen to watch";
    screen.watchdog.screenAnswered(t1);
    screen.watchdog.frameArrived(t1 + 490ms);
    screen.watchdog.frameProcessed(t1 + 490ms);
    const auto silent = screen.watchdog.check(t1 + 520ms);
    ASSERT_TRUE(silent);
    EXPECT_EQ(silent->cause, StopCause::ScreenSilent);
    EXPECT_EQ(silent->message, "arm halted: the screen did not answer for 520 ms (limit 500 ms)");
}

TEST(SafetyWatchdog, OffMeansOff) {
    Watched w;
    w.watchdog.setEnabled(false);
    const Clock::time_point t0 = Clock::now();
    w.watchdog.frameArrived(t0);
    EXPECT_FALSE(w.watchdog.check(t0 + 10s));
}

TEST(SafetyWatchdog, ItsThreadHaltsWithinAPollOfTheLimit) {
    std::atomic<int> halts{0};
    std::atomic<std::int64_t> haltedAtNs{0};
    SafetyWatchdog watchdog(watchdogOptionsFrom(ParameterSet()),
                            {[] { return true; },
                             [&](const WatchdogTrip&) {
                                 haltedAtNs = Clock::now().time_since_epoch().count();
                                 ++halts;
                             }});
    const Clock::time_point lastFrame = Clock::now();
    watchdog.frameArrived(lastFrame);
    watchdog.frameProcessed(lastFrame);
    watchdog.start();
    const auto deadline = Clock::now() + 2s;
    while (halts == 0 && Clock::now() < deadline) std::this_thread::sleep_for(1ms);
    watchdog.stop();
    ASSERT_EQ(halts, 1);
    const double ms = std::chrono::duration<double, std::milli>(Clock::duration(haltedAtNs.load()) -
                                                                lastFrame.time_since_epoch())
                          .count();
    EXPECT_GE(ms, 200.0);
    EXPECT_LT(ms, 200.0 + 200.0) << "the poll is 10 ms; the rest is slack for a loaded machine";
}
