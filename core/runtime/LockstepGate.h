#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "runtime/FrameProcessor.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// Every frame processed, in order: for reproducible screenshots and for recordings played as
/// fast as the pipeline takes them.
///
/// The worker drops a frame when the pipeline is still busy with the one before (right for a
/// live camera), so which frames a run processes depends on the machine's load, and with them
/// the lock's history and the log (a laser lost for one frame is logged or not). Wrapped by the
/// gate, the source hands out its next frame only once the pipeline has finished the previous
/// one. The wrappers share the gate, which must outlive the worker.
class LockstepGate : public std::enable_shared_from_this<LockstepGate> {
public:
    /// Longest wait for the pipeline: past it the source goes on (and the worker may drop), so
    /// that a worker stopped between a frame and its processing can never hang the source.
    static constexpr std::chrono::seconds kStallTimeout{10};

    /// The source, handing out a frame only when the pipeline has finished the previous one.
    std::unique_ptr<FrameSource> wrap(std::unique_ptr<FrameSource> source);
    /// The pipeline, telling the gate when it has finished a frame (also when it throws).
    std::unique_ptr<FrameProcessor> wrap(std::unique_ptr<FrameProcessor> processor);

    /// Lets every frame through from now on: call before stopping the worker.
    void open();
    /// Holds the source to the pipeline's pace again (a recording played frame by frame).
    void close();
    bool isOpen() const;

private:
    class Source;
    class Processor;

    void waitForPipeline();
    void frameHandedOut();
    void frameDone();

    mutable std::mutex mutex_;
    std::condition_variable done_;
    bool pending_ = false;  ///< a frame was handed out and the pipeline has not finished it
    bool open_ = false;
};

}  // namespace lasergrasp::core
