#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>

#include <QImage>
#include <QObject>
#include <QPointF>
#include <QString>
#include <QTimer>

#include "io/RecordingTee.h"
#include "runtime/LockstepGate.h"
#include "runtime/SessionEvents.h"
#include "runtime/Worker.h"
#include "ui/DisplayResult.h"
#include "ui/MetaTypes.h"

namespace lasergrasp::ui {

/// Result rate and latency measured on the GUI side, for the status bar and the overlay.
struct BridgeStats {
    core::WorkerStats worker;
    double fps = 0.0;          ///< pipeline results per second over about the last second
    double latencyMs = 0.0;    ///< latency of the newest result (grab to publication)
    bool sourceEnded = false;  ///< no more frames will come
};

/// The one QObject that talks to the core Worker.
///
/// Owns the Worker, and around its source a recording tee (Record) and a lockstep gate (a
/// recording played frame by frame, screenshots). Its callbacks run on the worker's processing
/// thread; the bridge turns them into queued signals on the GUI thread. Results are coalesced: the
/// worker thread only replaces a "newest result" slot and posts at most one wake-up at a time, and
/// the GUI side waits a short single-shot timer before emitting resultReady, so however fast the
/// worker runs, the GUI draws at most one result per interval and always the newest.
class WorkerBridge : public QObject {
    Q_OBJECT
public:
    /// Redraws are at most this often (about 66 Hz): faster than any camera we drive.
    static constexpr int kCoalesceMs = 15;
    /// The screen's heartbeat period: a fifth of the watchdog's default 500 ms.
    static constexpr int kHeartbeatMs = 100;

    WorkerBridge(std::unique_ptr<core::FrameSource> source,
                 std::unique_ptr<core::FrameProcessor> processor, QObject* parent = nullptr);
    /// Stops the worker (joins its threads) before anything it calls back into is destroyed.
    ~WorkerBridge() override;

    /// Starts the worker threads.
    void start();
    /// Stops the worker; returns within one grab and one pipeline run. Safe to call twice.
    void stop();

    /// Name of the source for the status bar.
    QString sourceName() const;
    /// Name, length and position of the source. GUI thread.
    core::SourceInfo sourceInfo() const;
    /// The transport controls of a recording; null for a camera or the simulation.
    core::PlaybackControl* playback() const { return playback_; }
    /// Every frame processed, the source waiting for the pipeline (on), or frames dropped when
    /// the pipeline is slower than the source (off, as for a live camera; the default).
    void setLockstep(bool on);
    bool lockstep() const { return !gate_->isOpen(); }
    /// Stops the session and starts a new one on `source` and `processor` (File > Open
    /// recording): queued commands of the old one are dropped, recording stops.
    void replaceSession(std::unique_ptr<core::FrameSource> source,
                        std::unique_ptr<core::FrameProcessor> processor);

    /// Records every frame the source delivers into `folder` (a TUM folder that `tum:` plays,
    /// with session.json and events.jsonl); `parametersJson` goes into session.json. Throws
    /// core::SourceError when the folder cannot be made.
    void startRecording(const std::string& folder, const std::string& parametersJson);
    /// Stops recording and writes what is queued; the stats of the recording (none: empty).
    std::optional<core::RecordingStats> stopRecording();
    /// The recording in progress, if any.
    std::optional<core::RecordingStats> recordingStats() const;
    /// Counters of the worker plus the GUI-side rate; call from the GUI thread.
    BridgeStats stats() const;
    /// Whether the source has ended, every frame has been processed and the newest result has
    /// already been emitted: nothing more will arrive.
    bool drained() const;
    /// The newest result emitted by resultReady (null before the first).
    const DisplayResult& latest() const { return latest_; }
    /// The newest result without an error, up to latest() (null before the first): what the
    /// views show while frames fail, though it may never have been the newest of a redraw.
    const DisplayResult& latestGood() const { return latestGood_; }

    /// Converts a BGR cv::Mat into an RGB32 QImage that owns its pixels (deep copy).
    static QImage toQImage(const cv::Mat& bgr);
    /// The log line of a lock event of `result` ("lock: locked cup 0.93").
    static QString describeLockEvent(core::LockEvent event, const core::FrameResult& result);

    /// What a worker job hands back to the GUI thread.
    using GuiContinuation = std::function<void()>;
    /// Queues `job` as a worker command (it runs on the worker thread between frames, with the
    /// pipeline); the continuation it returns then runs on the GUI thread. `job` must not throw
    /// (it reports failures through its continuation; a throw is only logged by the worker).
    /// Continuations run in the bridge's context, so none runs once the bridge is gone: capture
    /// a QPointer to a receiver that may go earlier.
    void post(const QString& name, std::function<GuiContinuation(core::FrameProcessor&)> job);
    /// The E-stop: the arm halts at once, without waiting for the frame or command in progress
    /// (core::Worker::emergencyStop()). GUI thread.
    void emergencyStop();
    /// How many times emergencyStop() was called: an arm motion asked for before the last one
    /// must not run. Any thread; it lives as long as the bridge, and so outlives every job.
    const std::atomic<std::uint64_t>& emergencyStops() const { return emergencyStops_; }

public slots:
    /// Applies new parameters to the source at once and to the pipeline between frames.
    void setParameters(const core::ParameterSet& params);
    /// Aims the simulated laser at an image pixel (OpenCV convention, pixel centres at
    /// integers); does nothing for sources without a laser.
    void aimLaserAt(const QPointF& pixel);

signals:
    /// The newest result, at most once per kCoalesceMs.
    void resultReady(const lasergrasp::ui::DisplayResult& result);
    /// A message of the worker (errors of stages, end of the source, lock events) for the log.
    void message(lasergrasp::core::MessageLevel level, const QString& text);
    /// The error of a frame a stage threw on, once per run of frames failing alike: said where
    /// every result passes, since resultReady carries only the newest of each redraw interval.
    void frameFailed(const QString& error);

private:
    /// The worker command that runs `job` and queues its continuation to the GUI thread.
    core::WorkerCommand command(const QString& name,
                                std::function<GuiContinuation(core::FrameProcessor&)> job);
    void onWorkerResult(core::FrameResultPtr result);  // processing thread
    void takePending();                                // GUI thread
    /// Gives the worker the watchdog's options, off in lockstep mode.
    void applyWatchdog();
    /// Builds the worker around `source` (tee, gate) and `processor`.
    void makeWorker(std::unique_ptr<core::FrameSource> source,
                    std::unique_ptr<core::FrameProcessor> processor);

    std::shared_ptr<core::LockstepGate> gate_;  ///< outlives every worker
    std::unique_ptr<core::Worker> worker_;
    core::RecordingTee* tee_ = nullptr;          ///< inside worker_'s source
    core::PlaybackControl* playback_ = nullptr;  ///< inside worker_'s source, or null
    std::shared_ptr<core::TumRecorder> recorder_;
    std::mutex eventsMutex_;
    std::shared_ptr<core::EventLog> events_;  ///< the recording's events.jsonl, or null

    std::mutex pendingMutex_;
    DisplayResult pending_;                ///< newest result not yet taken by the GUI thread
    DisplayResult pendingGood_;            ///< newest good one of those, if any
    std::string lastFrameError_;           ///< of the previous result; worker thread only
    std::atomic<bool> wakePosted_{false};  ///< a takePending() call is queued

    QTimer coalesceTimer_;
    /// The screen's heartbeat to the worker's watchdog: it fires only while the GUI thread's
    /// event loop runs, which is what the watchdog wants to know.
    QTimer heartbeatTimer_;
    /// From the parameters; the lockstep mode turns the watchdog off (frames at a test's pace).
    core::WatchdogOptions watchdog_;
    DisplayResult latest_;
    DisplayResult latestGood_;
    std::atomic<std::uint64_t> results_{0};  ///< results published by the worker
    std::atomic<std::uint64_t> emergencyStops_{0};
    /// (time, results_) samples of about the last second, for the fps estimate.
    std::deque<std::pair<std::chrono::steady_clock::time_point, std::uint64_t>> rateSamples_;
};

}  // namespace lasergrasp::ui
