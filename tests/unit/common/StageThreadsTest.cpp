#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "common/StageThreads.h"

namespace lasergrasp::core {
namespace {

TEST(StageThreads, EveryIndexRunsOnceAndTheResultsKeepTheirOrder) {
    std::atomic<int> calls{0};
    const auto squares = inParallel(50, [&](std::size_t i) {
        ++calls;
        return i * i;
    });
    ASSERT_EQ(squares.size(), 50u);
    EXPECT_EQ(calls.load(), 50);
    for (std::size_t i = 0; i < squares.size(); ++i) EXPECT_EQ(squares[i], i * i);
}

TEST(StageThreads, TheWorkIsSharedByTheThreads) {
    std::mutex mutex;
    std::set<std::thread::id> threads;
    inParallel(8, [&](std::size_t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));  // long enough to share
        const std::lock_guard<std::mutex> lock(mutex);
        threads.insert(std::this_thread::get_id());
        return 0;
    });
    EXPECT_EQ(threads.size(), std::size_t(kStageThreads));
}

TEST(StageThreads, NoWorkStartsNoThreadAndGivesNoResult) {
    int calls = 0;
    EXPECT_TRUE(inParallel(0, [&](std::size_t) { return ++calls; }).empty());
    EXPECT_EQ(calls, 0);
    const auto one = inParallel(1, [&](std::size_t) { return std::this_thread::get_id(); });
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0], std::this_thread::get_id());  // a single task runs on the caller's thread
}

TEST(StageThreads, AnExceptionComesBackToTheCallerAfterTheThreadsStop) {
    std::atomic<int> calls{0};
    EXPECT_THROW(inParallel(100,
                            [&](std::size_t i) {
                                ++calls;
                                if (i == 3) throw std::runtime_error("a degenerate cluster");
                                std::this_thread::sleep_for(std::chrono::milliseconds(1));
                                return i;
                            }),
                 std::runtime_error);
    EXPECT_LT(calls.load(), 100);  // the rest were not started
}

TEST(StageThreads, ConcurrentPartsRunOnTwoThreadsAndBothFinish) {
    std::thread::id first, second;
    std::atomic<bool> secondStarted{false};
    concurrently(
        [&] {
            first = std::this_thread::get_id();
            // Both run at once: the caller's part sees the helper's start before it returns.
            while (!secondStarted) std::this_thread::yield();
        },
        [&] {
            second = std::this_thread::get_id();
            secondStarted = true;
        });
    EXPECT_EQ(first, std::this_thread::get_id());
    EXPECT_NE(second, first);
}

TEST(StageThreads, AConcurrentPartsExceptionComesBackAfterBothStop) {
    std::atomic<bool> otherFinished{false};
    EXPECT_THROW(concurrently([] { throw std::runtime_error("no plane"); },
                              [&] {
                                  std::this_thread::sleep_for(std::chrono::milliseconds(10));
                                  otherFinished = true;
                              }),
                 std::runtime_error);
    EXPECT_TRUE(otherFinished);
    EXPECT_THROW(concurrently([] {}, [] { throw std::logic_error("helper"); }), std::logic_error);
}

}  // namespace
}  // namespace lasergrasp::core
