#include "ui/WorkerBridge.h"

#include "io/SourceError.h"

namespace lasergrasp::ui {

namespace {
using Clock = std::chrono::steady_clock;
constexpr auto kRateWindow = std::chrono::seconds(1);
}  // namespace

WorkerBridge::WorkerBridge(std::unique_ptr<core::FrameSource> source,
                           std::unique_ptr<core::FrameProcessor> processor, QObject* parent)
    : QObject(parent), gate_(std::make_shared<core::LockstepGate>()) {
    registerMetaTypes();
    coalesceTimer_.setSingleShot(true);
    coalesceTimer_.setInterval(kCoalesceMs);
    connect(&coalesceTimer_, &QTimer::timeout, this, [this] { emit resultReady(latest_); });
    heartbeatTimer_.setInterval(kHeartbeatMs);
    connect(&heartbeatTimer_, &QTimer::timeout, this, [this] { worker_->screenAnswered(); });
    heartbeatTimer_.start();
    gate_->open();
    makeWorker(std::move(source), std::move(processor));
}

void WorkerBridge::makeWorker(std::unique_ptr<core::FrameSource> source,
                              std::unique_ptr<core::FrameProcessor> processor) {
    core::Worker::Callbacks callbacks;
    callbacks.onResult = [this](core::FrameResultPtr result) { onWorkerResult(std::move(result)); };
    // Emitted on the processing thread: receivers living on the GUI thread get it queued.
    callbacks.onMessage = [this](core::MessageLevel level, const std::string& text) {
        emit message(level, QString::fromStdString(text));
    };
    std::unique_ptr<core::FrameSource> wrapped;  // none: a worker for commands only
    tee_ = nullptr;
    playback_ = nullptr;
    lastFrameError_.clear();
    if (source) {
        auto tee = std::make_unique<core::RecordingTee>(std::move(source));
        tee_ = tee.get();
        playback_ = tee->playback();
        wrapped = gate_->wrap(std::move(tee));
    }
    worker_ = std::make_unique<core::Worker>(std::move(wrapped), gate_->wrap(std::move(processor)),
                                             std::move(callbacks));
    applyWatchdog();
}

void WorkerBridge::applyWatchdog() {
    core::WatchdogOptions options = watchdog_;
    options.enabled = options.enabled && !lockstep();
    worker_->setWatchdog(options);
}

WorkerBridge::~WorkerBridge() {
    stop();
    stopRecording();
}

void WorkerBridge::start() {
    worker_->start();
}

void WorkerBridge::stop() {
    const bool wasLockstep = lockstep();
    gate_->open();  // a source waiting for the pipeline must not hold up the stop
    worker_->stop();
    if (wasLockstep) gate_->close();
}

void WorkerBridge::setLockstep(bool on) {
    if (on) {
        gate_->close();
    } else {
        gate_->open();
    }
    applyWatchdog();
}

void WorkerBridge::replaceSession(std::unique_ptr<core::FrameSource> source,
                                  std::unique_ptr<core::FrameProcessor> processor) {
    stopRecording();
    stop();
    makeWorker(std::move(source), std::move(processor));
    start();
}

core::SourceInfo WorkerBridge::sourceInfo() const {
    return tee_ ? tee_->info() : core::SourceInfo{};
}

void WorkerBridge::startRecording(const std::string& folder, const std::string& parametersJson) {
    stopRecording();
    if (!tee_) throw core::SourceError("there is no source to record");
    auto recorder = std::make_shared<core::TumRecorder>(folder);
    core::writeSessionFile(folder, tee_->name(), parametersJson);
    auto events = std::make_shared<core::EventLog>(std::filesystem::path(folder) / "events.jsonl");
    {
        std::lock_guard<std::mutex> lock(eventsMutex_);
        events_ = std::move(events);
    }
    recorder_ = recorder;
    tee_->setRecorder(std::move(recorder));
}

std::optional<core::RecordingStats> WorkerBridge::stopRecording() {
    if (!recorder_) return std::nullopt;
    tee_->setRecorder(nullptr);
    {
        std::lock_guard<std::mutex> lock(eventsMutex_);
        events_.reset();
    }
    const core::RecordingStats stats = recorder_->finish();
    recorder_.reset();
    return stats;
}

std::optional<core::RecordingStats> WorkerBridge::recordingStats() const {
    if (!recorder_) return std::nullopt;
    return recorder_->stats();
}

QString WorkerBridge::sourceName() const {
    return QString::fromStdString(worker_->sourceName());
}

BridgeStats WorkerBridge::stats() const {
    BridgeStats s;
    s.worker = worker_->stats();
    s.sourceEnded = worker_->sourceEnded();
    if (rateSamples_.size() >= 2) {
        const auto& [t0, n0] = rateSamples_.front();
        const auto& [t1, n1] = rateSamples_.back();
        const double seconds = std::chrono::duration<double>(t1 - t0).count();
        if (seconds > 0.0) s.fps = double(n1 - n0) / seconds;
    }
    if (latest_.result) s.latencyMs = latest_.result->latencyMs;
    return s;
}

bool WorkerBridge::drained() const {
    // The worker calls onResult before it reports itself idle, so once it is drained the last
    // result is either waiting for takePending(), waiting in the coalesce timer, or emitted.
    return worker_->waitUntilDrained(std::chrono::milliseconds(0)) && !wakePosted_ &&
           !coalesceTimer_.isActive();
}

QImage WorkerBridge::toQImage(const cv::Mat& bgr) {
    if (bgr.empty() || bgr.type() != CV_8UC3) return {};
    const QImage view(bgr.data, bgr.cols, bgr.rows, static_cast<int>(bgr.step),
                      QImage::Format_BGR888);
    // convertToFormat allocates and copies: the QImage no longer refers to the cv::Mat, and RGB32
    // is the format QPainter draws fastest.
    return view.convertToFormat(QImage::Format_RGB32);
}

QString WorkerBridge::describeLockEvent(core::LockEvent event, const core::FrameResult& result) {
    QString text = QStringLiteral("lock: ") + QString::fromStdString(core::lockEventName(event));
    const core::LockState& lock = result.lock;
    if (event == core::LockEvent::Locked && lock.target) {
        text += QStringLiteral(" %1 %2")
                    .arg(QString::fromStdString(lock.target->label()))
                    .arg(double(lock.target->score), 0, 'f', 2);
    } else if (event == core::LockEvent::Unlocked) {
        text += result.detections.laser ? QStringLiteral(" (the laser is elsewhere)")
                                        : QStringLiteral(" (no laser)");
    }
    return text;
}

core::WorkerCommand WorkerBridge::command(
    const QString& name, std::function<GuiContinuation(core::FrameProcessor&)> job) {
    return {name.toStdString(), [this, job = std::move(job)](core::FrameProcessor& p) {
                GuiContinuation done = job(p);
                // The bridge outlives the worker's threads (its destructor joins them), so it is
                // a safe context to queue the continuation to.
                if (done) QMetaObject::invokeMethod(this, std::move(done), Qt::QueuedConnection);
            }};
}

void WorkerBridge::post(const QString& name,
                        std::function<GuiContinuation(core::FrameProcessor&)> job) {
    worker_->post(command(name, std::move(job)));
}

void WorkerBridge::emergencyStop() {
    ++emergencyStops_;
    worker_->emergencyStop();
}

void WorkerBridge::setParameters(const core::ParameterSet& params) {
    worker_->setParameters(params);
    watchdog_ = core::watchdogOptionsFrom(params);
    applyWatchdog();
}

void WorkerBridge::aimLaserAt(const QPointF& pixel) {
    worker_->aimLaserAt(cv::Point2f(float(pixel.x()), float(pixel.y())));
}

void WorkerBridge::onWorkerResult(core::FrameResultPtr result) {
    // Lock events are reported here, where every result passes: the GUI sees only the newest
    // result of each redraw interval and could miss the frame an event happened in.
    for (const core::LockEvent event : result->lock.events) {
        emit message(core::MessageLevel::Info, describeLockEvent(event, *result));
    }
    if (result->error != lastFrameError_) {
        lastFrameError_ = result->error;
        if (!result->ok()) emit frameFailed(QString::fromStdString(result->error));
    }
    {
        std::lock_guard<std::mutex> lock(eventsMutex_);
        if (events_) events_->frame(*result);
    }
    DisplayResult display;
    if (result->frame) display.image = toQImage(result->frame->color);
    display.preprocessed = toQImage(result->preprocessed);
    display.result = std::move(result);
    {
        std::lock_guard<std::mutex> lock(pendingMutex_);
        if (display.result->ok()) pendingGood_ = display;  // shares the images, copies none
        pending_ = std::move(display);
    }
    ++results_;
    // At most one wake-up is queued at a time, so a fast worker cannot fill the event queue.
    if (!wakePosted_.exchange(true)) {
        QMetaObject::invokeMethod(
            this, [this] { takePending(); }, Qt::QueuedConnection);
    }
}

void WorkerBridge::takePending() {
    // Cleared before taking: a result published from here on posts a new wake-up instead of
    // waiting unseen in pending_ (which would lose the last frame of a finite source).
    wakePosted_ = false;
    {
        std::lock_guard<std::mutex> lock(pendingMutex_);
        if (!pending_.result) return;  // an earlier wake-up already took it
        latest_ = std::move(pending_);
        pending_ = {};
        if (pendingGood_.result) latestGood_ = std::move(pendingGood_);
        pendingGood_ = {};
    }
    if (!coalesceTimer_.isActive()) coalesceTimer_.start();

    const auto now = Clock::now();
    rateSamples_.emplace_back(now, results_.load());
    while (rateSamples_.size() > 2 && now - rateSamples_.front().first > kRateWindow) {
        rateSamples_.pop_front();
    }
}

}  // namespace lasergrasp::ui
