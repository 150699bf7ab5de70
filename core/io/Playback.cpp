#include "io/Playback.h"

#include <algorithm>

#include "io/SourceError.h"

namespace lasergrasp::core {

Playback::Playback(std::unique_ptr<FrameSequence> sequence, double speed)
    : sequence_(std::move(sequence)), speed_(std::max(0.0, speed)) {}

std::string Playback::name() const {
    return sequence_->name();
}

std::string Playback::lastError() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lastError_;
}

SourceInfo Playback::info() const {
    std::lock_guard<std::mutex> lock(mutex_);
    SourceInfo i;
    i.name = sequence_->name();
    i.live = false;
    i.hasDepth = sequence_->hasDepth();
    i.frameCount = sequence_->size();
    i.position = next_;
    const std::size_t n = sequence_->size();
    const double span = n > 1 ? sequence_->timestampS(n - 1) - sequence_->timestampS(0) : 0.0;
    i.rateHz = span > 0 ? double(n - 1) / span : 0.0;
    return i;
}

Playback::Clock::time_point Playback::dueTime(std::size_t index) const {
    const double ahead = (sequence_->timestampS(index) - anchorTimestampS_) / speed_;
    return anchorWall_ + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(std::max(0.0, ahead)));
}

bool Playback::waitForTurn(std::unique_lock<std::mutex>& lock) {
    for (;;) {
        if (interrupted_) return false;
        if (next_ >= sequence_->size()) {
            if (!loop_ || sequence_->size() == 0) return false;
            next_ = 0;
            reanchor();
        }
        if (paused_ && steps_ == 0) {
            changed_.wait(lock);
            continue;
        }
        if (paused_) {  // a step goes out at once and restarts the clock after it
            --steps_;
            reanchor();
            return true;
        }
        if (anchorPending_ || speed_ <= 0.0) return true;
        const Clock::time_point due = dueTime(next_);
        if (Clock::now() >= due) return true;
        changed_.wait_until(lock, due);  // a seek, pause or stop re-checks everything
    }
}

std::optional<Frame> Playback::grab() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!waitForTurn(lock)) return std::nullopt;
    const std::size_t index = next_++;
    const double timestamp = sequence_->timestampS(index);
    if (anchorPending_) {
        anchorPending_ = false;
        anchorWall_ = Clock::now();
        anchorTimestampS_ = timestamp;
    }
    lock.unlock();
    std::optional<Frame> frame;
    try {
        frame = sequence_->read(index);
    } catch (const SourceError& e) {
        std::lock_guard<std::mutex> relock(mutex_);
        lastError_ = e.what();
        return std::nullopt;
    }
    if (!frame) return std::nullopt;  // the recording was shorter than it said
    frame->sequence = index;
    frame->timestampS = timestamp;
    return frame;
}

void Playback::interrupt() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        interrupted_ = true;
    }
    changed_.notify_all();
}

void Playback::setPaused(bool paused) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        paused_ = paused;
        steps_ = 0;
        reanchor();
    }
    changed_.notify_all();
}

bool Playback::paused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return paused_;
}

void Playback::step() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (paused_) ++steps_;
    }
    changed_.notify_all();
}

void Playback::seek(std::uint64_t index) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const std::size_t n = sequence_->size();
        next_ = n == 0 ? 0 : std::min<std::size_t>(std::size_t(index), n - 1);
        reanchor();
    }
    changed_.notify_all();
}

void Playback::setLoop(bool loop) {
    std::lock_guard<std::mutex> lock(mutex_);
    loop_ = loop;
}

void Playback::setSpeed(double factor) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        speed_ = std::max(0.0, factor);
        reanchor();
    }
    changed_.notify_all();
}

}  // namespace lasergrasp::core
