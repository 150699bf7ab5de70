#include "runtime/SafetyWatchdog.h"

#include <cstdio>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

namespace {

using Clock = SafetyWatchdog::Clock;

std::int64_t ticks(Clock::time_point t) {
    // Never 0, which means "never": a clock at its epoch is a tick later.
    const std::int64_t n = t.time_since_epoch().count();
    return n == 0 ? 1 : n;
}

double msBetween(std::int64_t earlier, Clock::time_point later) {
    return std::chrono::duration<double, std::milli>(later.time_since_epoch() -
                                                     Clock::duration(earlier))
        .count();
}

std::string tripMessage(const char* what, double silentMs, double limitMs) {
    char text[128];
    std::snprintf(text, sizeof text, "arm halted: %s for %.0f ms (limit %.0f ms)", what, silentMs,
                  limitMs);
    return text;
}

}  // namespace

WatchdogOptions watchdogOptionsFrom(const ParameterSet& params) {
    WatchdogOptions o;
    o.enabled = params.get(param::safety_watchdog_enabled);
    o.cameraMs = params.get(param::safety_watchdog_camera_ms);
    o.frameAgeMs = params.get(param::safety_watchdog_frame_age_ms);
    o.screenMs = params.get(param::safety_watchdog_screen_ms);
    o.pollMs = params.get(param::safety_watchdog_poll_ms);
    return o;
}

SafetyWatchdog::SafetyWatchdog(WatchdogOptions options, Hooks hooks) : hooks_(std::move(hooks)) {
    setOptions(options);
}

SafetyWatchdog::~SafetyWatchdog() {
    stop();
}

void SafetyWatchdog::setOptions(const WatchdogOptions& options) {
    enabled_ = options.enabled;
    cameraMs_ = options.cameraMs;
    frameAgeMs_ = options.frameAgeMs;
    screenMs_ = options.screenMs;
    pollMs_ = options.pollMs;
}

void SafetyWatchdog::setEnabled(bool enabled) {
    enabled_ = enabled;
}

void SafetyWatchdog::frameArrived(Clock::time_point when) {
    lastFrame_ = ticks(when);
}

void SafetyWatchdog::frameProcessed(Clock::time_point grabbedAt) {
    lastProcessedGrab_ = ticks(grabbedAt);
}

void SafetyWatchdog::screenAnswered(Clock::time_point when) {
    lastScreen_ = ticks(when);
}

std::optional<WatchdogTrip> SafetyWatchdog::staleSignal(Clock::time_point now) const {
    const auto stale = [&](const std::atomic<std::int64_t>& last, double limitMs) {
        const std::int64_t t = last.load();
        return t != 0 && msBetween(t, now) > limitMs ? std::optional<double>(msBetween(t, now))
                                                     : std::nullopt;
    };
    if (auto ms = stale(lastFrame_, cameraMs_)) {
        return WatchdogTrip{StopCause::CameraSilent, *ms,
                            tripMessage("no camera frame", *ms, cameraMs_)};
    }
    if (auto ms = stale(lastProcessedGrab_, frameAgeMs_)) {
        return WatchdogTrip{StopCause::FrameStale, *ms,
                            tripMessage("the pipeline's newest frame was old", *ms, frameAgeMs_)};
    }
    if (auto ms = stale(lastScreen_, screenMs_)) {
        return WatchdogTrip{StopCause::ScreenSilent, *ms,
                            tripMessage("the screen did not answer", *ms, screenMs_)};
    }
    return std::nullopt;
}

std::optional<WatchdogTrip> SafetyWatchdog::check(Clock::time_point now) {
    std::lock_guard<std::mutex> lock(checkMutex_);
    if (!enabled_ || !hooks_.armMoving || !hooks_.armMoving()) return std::nullopt;
    std::optional<WatchdogTrip> trip = staleSignal(now);
    // One halt per stale spell: re-armed once every signal is fresh again, however soon the
    // next motion starts.
    if (!trip) tripped_ = false;
    if (!trip || tripped_) return std::nullopt;
    tripped_ = true;
    if (hooks_.halt) hooks_.halt(*trip);
    return trip;
}

void SafetyWatchdog::start() {
    std::lock_guard<std::mutex> lock(threadMutex_);
    if (thread_.joinable()) return;
    stopRequested_ = false;
    thread_ = std::thread(&SafetyWatchdog::loop, this);
}

void SafetyWatchdog::stop() {
    {
        std::lock_guard<std::mutex> lock(threadMutex_);
        stopRequested_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void SafetyWatchdog::loop() {
    std::unique_lock<std::mutex> lock(threadMutex_);
    while (!stopRequested_) {
        const auto period = std::chrono::duration<double, std::milli>(pollMs_.load());
        wake_.wait_for(lock, period, [&] { return stopRequested_; });
        if (stopRequested_) return;
        lock.unlock();
        check(Clock::now());
        lock.lock();
    }
}

}  // namespace lasergrasp::core
