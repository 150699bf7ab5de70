#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "sensor/Frame.h"

namespace lasergrasp::core {

/// What a recording wrote.
struct RecordingStats {
    std::uint64_t frames = 0;   ///< frames written
    std::uint64_t dropped = 0;  ///< frames refused because the writer was too far behind
    std::uint64_t failed = 0;   ///< frames whose files could not be written
    std::string error;          ///< the first write error, empty when none
};

/// Writes frames as a TUM RGB-D folder that `tum:` reads back: rgb/T.png, depth/T.png (16-bit,
/// 1/5000 m, colour-only frames have none), rgb.txt, depth.txt, associations.txt and
/// intrinsics.json. The PNGs are encoded on the recorder's own thread, so that add() returns at
/// once and the capture keeps its rate; a frame that finds `queueFrames` frames still waiting is
/// dropped and counted.
class TumRecorder {
public:
    /// Creates `folder` (it must be absent or empty). Throws SourceError when it cannot.
    explicit TumRecorder(const std::filesystem::path& folder, std::size_t queueFrames = 90);
    /// Finishes (see finish()).
    ~TumRecorder();
    TumRecorder(const TumRecorder&) = delete;
    TumRecorder& operator=(const TumRecorder&) = delete;

    /// Queues a frame; false when it was dropped. Any thread.
    bool add(FramePtr frame);
    /// Queues a frame, waiting while the queue is full: for a writer that must keep every frame
    /// (a rendered recording), not for a camera that cannot wait. Any thread.
    void addWaiting(FramePtr frame);
    /// Writes every queued frame, closes the lists and stops the writer. Idempotent.
    RecordingStats finish();
    /// What has been written so far. Any thread.
    RecordingStats stats() const;
    const std::filesystem::path& folder() const { return folder_; }

private:
    void writeLoop();
    void write(const Frame& frame);

    std::filesystem::path folder_;
    std::size_t queueFrames_;
    std::ofstream rgbList_, depthList_, associations_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable written_;  ///< a frame left the queue
    std::deque<FramePtr> queue_;
    bool finishing_ = false;
    bool intrinsicsWritten_ = false;
    double lastTimestampS_ = -1.0;
    RecordingStats stats_;
    std::thread writer_;
};

}  // namespace lasergrasp::core
