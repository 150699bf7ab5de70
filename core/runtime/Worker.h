#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "runtime/FrameProcessor.h"
#include "runtime/SafetyWatchdog.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// Severity of a worker message shown in the log.
enum class MessageLevel { Info, Warning, Error };

/// Counters of a running worker, readable from any thread.
struct WorkerStats {
    std::uint64_t grabbed = 0;    ///< frames delivered by the source
    std::uint64_t processed = 0;  ///< frames the pipeline ran on
    std::uint64_t dropped = 0;    ///< frames replaced by a newer one before processing
    std::uint64_t errors = 0;     ///< frames whose pipeline threw
    /// Frames that took the pipeline longer than the source's frame period (FrameResult::late).
    std::uint64_t late = 0;
    std::uint64_t commands = 0;  ///< commands run
    /// Why the source stopped, when it stopped on an error (empty at its end or while it runs).
    std::string sourceError;
};

/// A command for the worker thread (capture templates, teach grasp, set parameters, ...).
struct WorkerCommand {
    std::string name;
    std::function<void(FrameProcessor&)> run;
};

/// Runs a FrameSource and a FrameProcessor off the caller's thread.
///
/// A capture thread grabs frames into a mailbox of one: a frame not yet taken is replaced
/// by the newer one and counted as dropped, so the pipeline always works on the newest frame.
/// The processing thread runs queued commands ahead of frames; the E-stop (emergencyStop())
/// waits for neither. A throwing stage or command becomes an error result
/// or message; the worker keeps running. Results leave through the callbacks, on the
/// processing thread, as immutable values. A SafetyWatchdog, off until setWatchdog() turns it
/// on, halts a moving arm when the camera, the pipeline or the screen goes silent.
class Worker {
public:
    /// Where results and messages go: on the processing thread, a watchdog's message on the
    /// watchdog's thread.
    struct Callbacks {
        std::function<void(FrameResultPtr)> onResult;
        std::function<void(MessageLevel, const std::string&)> onMessage;
    };

    Worker(std::unique_ptr<FrameSource> source, std::unique_ptr<FrameProcessor> processor,
           Callbacks callbacks);
    ~Worker();
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

    /// Starts both threads; no effect when running.
    void start();
    /// Halts the arm first (emergencyStop()), then stops and joins both threads; returns within
    /// one grab() and one pipeline run.
    void stop();
    bool isRunning() const { return running_; }

    /// Queues a command behind the ones already queued.
    void post(WorkerCommand command);
    /// The E-stop: the processor's arm halts at once, from any thread, however long the frame
    /// or command in progress takes (FrameProcessor::emergencyStop()).
    void emergencyStop(StopCause cause = StopCause::User);
    /// The watchdog's thresholds, and whether it watches at all (off by default: a run in
    /// simulated time, or frames at a test's pace, has no wall-clock deadlines). Any thread.
    void setWatchdog(const WatchdogOptions& options) { watchdog_.setOptions(options); }
    /// The screen's heartbeat (see SafetyWatchdog::screenAnswered). Any thread.
    void screenAnswered() { watchdog_.screenAnswered(); }
    /// Applies parameters to the source at once and to the pipeline as a queued command.
    void setParameters(const ParameterSet& params);
    /// Forwards a laser aim to the source (see FrameSource::aimLaserAt).
    bool aimLaserAt(const cv::Point2f& pixel);

    WorkerStats stats() const;
    /// Name of the source, for the status bar.
    std::string sourceName() const { return sourceName_; }
    /// Whether the source has ended (no more frames will come).
    bool sourceEnded() const { return sourceEnded_; }
    /// Waits until the source has ended and every frame and command is done; false on timeout.
    bool waitUntilDrained(std::chrono::milliseconds timeout);

private:
    void captureLoop();
    void processLoop();
    void runCommand(const WorkerCommand& command);
    void processFrame(const FramePtr& frame, std::chrono::steady_clock::time_point grabbedAt);
    void message(MessageLevel level, const std::string& text);

    std::unique_ptr<FrameSource> source_;
    std::unique_ptr<FrameProcessor> processor_;
    Callbacks callbacks_;
    std::string sourceName_;
    double framePeriodMs_ = 0.0;  ///< the source's nominal frame period; 0 when unknown

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable idle_;  ///< signalled when the processing thread finishes an item
    bool busy_ = false;             ///< the processing thread is running a frame or command
    FramePtr mailbox_;
    std::chrono::steady_clock::time_point mailboxTime_;
    std::deque<WorkerCommand> commands_;
    WorkerStats stats_;

    std::atomic<bool> running_{false};
    std::atomic<bool> stopRequested_{false};
    std::atomic<bool> sourceEnded_{false};
    std::thread captureThread_;
    std::thread processThread_;
    SafetyWatchdog watchdog_;  ///< last: its thread stops before the members it uses go
};

}  // namespace lasergrasp::core
