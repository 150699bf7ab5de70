#include "runtime/Worker.h"

#include <chrono>
#include <exception>

namespace lasergrasp::core {

namespace {
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
}  // namespace

Worker::Worker(std::unique_ptr<FrameSource> source, std::unique_ptr<FrameProcessor> processor,
               Callbacks callbacks)
    : source_(std::move(source)),
      processor_(std::move(processor)),
      callbacks_(std::move(callbacks)),
      sourceName_(source_ ? source_->name() : std::string("no source")),
      watchdog_(WatchdogOptions{}, {[this] { return processor_ && processor_->armMoving(); },
                                    [this](const WatchdogTrip& trip) {
                                        emergencyStop(trip.cause);
                                        message(MessageLevel::Warning, trip.message);
                                    }}) {
    const double rateHz = source_ ? source_->info().rateHz : 0.0;
    framePeriodMs_ = rateHz > 0.0 ? 1000.0 / rateHz : 0.0;
}

Worker::~Worker() {
    stop();
}

void Worker::start() {
    if (running_.exchange(true)) return;
    stopRequested_ = false;
    sourceEnded_ = !source_;
    if (source_) captureThread_ = std::thread(&Worker::captureLoop, this);
    processThread_ = std::thread(&Worker::processLoop, this);
    watchdog_.start();
}

void Worker::emergencyStop(StopCause cause) {
    if (processor_) processor_->emergencyStop(cause);
}

void Worker::stop() {
    emergencyStop();
    if (!running_) return;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopRequested_ = true;
    }
    wake_.notify_all();
    if (source_) source_->interrupt();  // a paused recording or a silent camera must not hold us
    if (captureThread_.joinable()) captureThread_.join();
    if (processThread_.joinable()) processThread_.join();
    watchdog_.stop();
    running_ = false;
}

void Worker::post(WorkerCommand command) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        commands_.push_back(std::move(command));
    }
    wake_.notify_all();
}

void Worker::setParameters(const ParameterSet& params) {
    if (source_) source_->setParameters(params);
    post({"set parameters", [params](FrameProcessor& p) { p.setParameters(params); }});
}

bool Worker::aimLaserAt(const cv::Point2f& pixel) {
    return source_ && source_->aimLaserAt(pixel);
}

WorkerStats Worker::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
}

void Worker::captureLoop() {
    while (!stopRequested_) {
        std::optional<Frame> frame;
        std::string failure;
        try {
            frame = source_->grab();
        } catch (const std::exception& e) {
            failure = std::string("camera failed: ") + e.what();
            message(MessageLevel::Error, failure);
        }
        if (!frame) {
            const std::string why = source_->lastError();
            if (!why.empty()) failure = "the source stopped: " + why;
            message(failure.empty() ? MessageLevel::Info : MessageLevel::Warning,
                    failure.empty() ? "the source has no more frames" : failure);
            std::lock_guard<std::mutex> lock(mutex_);
            stats_.sourceError = failure;
            break;
        }
        auto shared = std::make_shared<const Frame>(std::move(*frame));
        const auto arrived = Clock::now();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            ++stats_.grabbed;
            if (mailbox_) ++stats_.dropped;  // the pipeline never saw the older frame
            mailbox_ = std::move(shared);
            mailboxTime_ = arrived;
        }
        watchdog_.frameArrived(arrived);
        wake_.notify_all();
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        sourceEnded_ = true;
    }
    wake_.notify_all();
    idle_.notify_all();
}

void Worker::processLoop() {
    for (;;) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopRequested_ || !commands_.empty() || mailbox_; });
        if (stopRequested_) return;
        busy_ = true;
        if (!commands_.empty()) {  // commands go ahead of frames
            WorkerCommand command = std::move(commands_.front());
            commands_.pop_front();
            lock.unlock();
            runCommand(command);
        } else {
            FramePtr frame = std::move(mailbox_);
            mailbox_.reset();
            const auto grabbedAt = mailboxTime_;
            lock.unlock();
            processFrame(frame, grabbedAt);
        }
        lock.lock();
        busy_ = false;
        lock.unlock();
        idle_.notify_all();
    }
}

bool Worker::waitUntilDrained(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return idle_.wait_for(lock, timeout,
                          [&] { return sourceEnded_ && !mailbox_ && !busy_ && commands_.empty(); });
}

void Worker::runCommand(const WorkerCommand& command) {
    try {
        command.run(*processor_);
    } catch (const std::exception& e) {
        message(MessageLevel::Error, "command '" + command.name + "' failed: " + e.what());
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.commands;
}

void Worker::processFrame(const FramePtr& frame, Clock::time_point grabbedAt) {
    auto result = std::make_shared<FrameResult>();
    const auto start = Clock::now();
    try {
        *result = processor_->process(frame);
    } catch (const std::exception& e) {
        result = std::make_shared<FrameResult>();
        result->error = std::string("pipeline failed: ") + e.what();
    }
    result->frame = frame;
    result->pipelineMs = msSince(start);
    result->latencyMs = msSince(grabbedAt);
    result->late = framePeriodMs_ > 0.0 && result->pipelineMs > framePeriodMs_;
    watchdog_.frameProcessed(grabbedAt);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        ++stats_.processed;
        if (!result->ok()) ++stats_.errors;
        if (result->late) ++stats_.late;
    }
    if (callbacks_.onResult) callbacks_.onResult(std::move(result));
}

void Worker::message(MessageLevel level, const std::string& text) {
    if (callbacks_.onMessage) callbacks_.onMessage(level, text);
}

}  // namespace lasergrasp::core
