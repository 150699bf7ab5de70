#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "io/FrameSequence.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// Plays a FrameSequence as a FrameSource, with the transport controls of a recording: pause,
/// step, seek, loop, and a speed (the recording's own timing, faster, or as fast as grabbed).
class Playback : public FrameSource, public PlaybackControl {
public:
    /// `speed` as setSpeed(): 1 = real time, 0 = as fast as grab() is called.
    explicit Playback(std::unique_ptr<FrameSequence> sequence, double speed = 0.0);

    std::string name() const override;
    std::optional<Frame> grab() override;
    std::string lastError() const override;
    SourceInfo info() const override;
    PlaybackControl* playback() override { return this; }
    void interrupt() override;

    void setPaused(bool paused) override;
    bool paused() const override;
    void step() override;
    void seek(std::uint64_t index) override;
    void setLoop(bool loop) override;
    void setSpeed(double factor) override;

private:
    using Clock = std::chrono::steady_clock;

    /// Waits until frame `next_` may go out; false when interrupted or at the end.
    bool waitForTurn(std::unique_lock<std::mutex>& lock);
    /// When frame `index` is due at the current speed, from the last anchor.
    Clock::time_point dueTime(std::size_t index) const;
    void reanchor() { anchorPending_ = true; }

    std::unique_ptr<FrameSequence> sequence_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::size_t next_ = 0;
    bool paused_ = false;
    int steps_ = 0;  ///< frames step() let through a pause
    bool loop_ = false;
    double speed_;
    bool interrupted_ = false;
    bool anchorPending_ = true;  ///< the next frame restarts the pacing clock
    Clock::time_point anchorWall_;
    double anchorTimestampS_ = 0.0;
    std::string lastError_;
};

}  // namespace lasergrasp::core
