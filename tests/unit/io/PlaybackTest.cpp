#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "io/Playback.h"
#include "io/SourceError.h"

using namespace lasergrasp::core;
using Clock = std::chrono::steady_clock;

namespace {

/// Frames of one grey level each (the level tells the index), `periodS` apart.
class CountingSequence : public FrameSequence {
public:
    CountingSequence(std::size_t frames, double periodS, std::size_t brokenAt = SIZE_MAX)
        : frames_(frames), periodS_(periodS), brokenAt_(brokenAt) {}
    std::string name() const override { return "counting"; }
    std::size_t size() const override { return frames_; }
    double timestampS(std::size_t index) const override { return double(index) * periodS_; }
    bool hasDepth() const override { return false; }
    std::optional<Frame> read(std::size_t index) override {
        if (index == brokenAt_) throw SourceError("frame " + std::to_string(index) + ": broken");
        Frame f;
        f.color = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(double(index)));
        f.intrinsics = CameraIntrinsics::nominal(4, 4);
        return f;
    }

private:
    std::size_t frames_;
    double periodS_;
    std::size_t brokenAt_;
};

int indexOf(const std::optional<Frame>& f) {
    return f ? f->color.at<cv::Vec3b>(0, 0)[0] : -1;
}

}  // namespace

TEST(Playback, HandsOutEveryFrameInOrderThenEnds) {
    Playback playback(std::make_unique<CountingSequence>(3, 0.1));
    for (int i = 0; i < 3; ++i) {
        const auto f = playback.grab();
        EXPECT_EQ(indexOf(f), i);
        EXPECT_EQ(f->sequence, std::uint64_t(i));
        EXPECT_DOUBLE_EQ(f->timestampS, 0.1 * i);
    }
    EXPECT_FALSE(playback.grab());
    EXPECT_EQ(playback.lastError(), "");
    const SourceInfo info = playback.info();
    EXPECT_FALSE(info.live);
    EXPECT_EQ(info.frameCount, 3u);
    EXPECT_EQ(info.position, 3u);
    EXPECT_NEAR(info.rateHz, 10.0, 1e-9);
}

TEST(Playback, SeeksAndLoops) {
    Playback playback(std::make_unique<CountingSequence>(4, 0.1));
    playback.seek(2);
    EXPECT_EQ(indexOf(playback.grab()), 2);
    playback.setLoop(true);
    EXPECT_EQ(indexOf(playback.grab()), 3);
    EXPECT_EQ(indexOf(playback.grab()), 0) << "loops to the start";
    playback.seek(99);
    EXPECT_EQ(indexOf(playback.grab()), 3) << "a seek past the end goes to the last frame";
}

TEST(Playback, RealTimeKeepsTheRecordingsPace) {
    Playback playback(std::make_unique<CountingSequence>(4, 0.05), 1.0);
    const auto start = Clock::now();
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(playback.grab());
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_GE(s, 0.14) << "three gaps of 50 ms";
    EXPECT_LT(s, 1.0);
    playback.seek(0);
    playback.setSpeed(0.0);
    const auto fast = Clock::now();
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(playback.grab());
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - fast).count(), 0.1);
}

TEST(Playback, PauseWaitsStepLetsOneFrameThroughAndInterruptEndsTheWait) {
    Playback playback(std::make_unique<CountingSequence>(5, 0.0));
    playback.setPaused(true);
    EXPECT_TRUE(playback.paused());
    playback.step();
    EXPECT_EQ(indexOf(playback.grab()), 0);
    std::optional<Frame> waited = Frame{};
    std::thread grabber([&] { waited = playback.grab(); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    playback.interrupt();  // as the worker does when it stops
    grabber.join();
    EXPECT_FALSE(waited) << "a paused grab returns once interrupted";
    EXPECT_FALSE(playback.grab()) << "and every later one";
}

TEST(Playback, ResumingAPauseHandsOutTheNextFrame) {
    Playback playback(std::make_unique<CountingSequence>(5, 0.0));
    playback.setPaused(true);
    int got = -1;
    std::thread grabber([&] { got = indexOf(playback.grab()); });
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    EXPECT_EQ(got, -1) << "still paused";
    playback.setPaused(false);
    grabber.join();
    EXPECT_EQ(got, 0);
}

TEST(Playback, AFrameThatCannotBeReadEndsWithItsMessage) {
    Playback playback(std::make_unique<CountingSequence>(3, 0.1, 1));
    EXPECT_TRUE(playback.grab());
    EXPECT_FALSE(playback.grab());
    EXPECT_EQ(playback.lastError(), "frame 1: broken");
}
