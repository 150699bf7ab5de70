#pragma once

#include <memory>
#include <mutex>

#include "io/TumRecorder.h"
#include "sensor/ForwardingSource.h"

namespace lasergrasp::core {

/// Passes frames through and hands each one, as grabbed, to the recorder set (if any): every
/// frame the source delivers is recorded, whichever the pipeline later drops.
class RecordingTee : public ForwardingSource {
public:
    using ForwardingSource::ForwardingSource;

    std::optional<Frame> grab() override;
    /// Starts (a recorder) or stops (null) recording; the previous recorder is returned so that
    /// the caller can finish it off the capture thread. Any thread.
    std::shared_ptr<TumRecorder> setRecorder(std::shared_ptr<TumRecorder> recorder);

private:
    std::mutex mutex_;
    std::shared_ptr<TumRecorder> recorder_;
};

}  // namespace lasergrasp::core
