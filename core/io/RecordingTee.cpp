#include "io/RecordingTee.h"

namespace lasergrasp::core {

std::optional<Frame> RecordingTee::grab() {
    std::optional<Frame> frame = inner().grab();
    if (!frame) return frame;
    std::shared_ptr<TumRecorder> recorder;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        recorder = recorder_;
    }
    // The copy shares the pixels, which no one changes once grabbed (Frame is immutable).
    if (recorder) recorder->add(std::make_shared<const Frame>(*frame));
    return frame;
}

std::shared_ptr<TumRecorder> RecordingTee::setRecorder(std::shared_ptr<TumRecorder> recorder) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(recorder, recorder_);
    return recorder;
}

}  // namespace lasergrasp::core
