#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "arm/ArmDriver.h"

namespace lasergrasp::core {

class ParameterSet;

/// How stale each signal may be while the arm moves (safety.watchdog.*), in ms. Default
/// constructed: off.
struct WatchdogOptions {
    bool enabled = false;
    double cameraMs{};     ///< since the camera's last frame
    double frameAgeMs{};   ///< of the newest frame the pipeline has finished
    double screenMs{};     ///< since the screen's last heartbeat (once it has sent one)
    double pollMs = 10.0;  ///< how often the watchdog thread looks
};

/// The options from the parameter table.
WatchdogOptions watchdogOptionsFrom(const ParameterSet& params);

/// One watchdog trip: which signal went stale, and for how long it had been silent.
struct WatchdogTrip {
    StopCause cause = StopCause::User;
    double silentMs = 0.0;
    /// "arm halted: no camera frame for 214 ms (limit 200 ms)".
    std::string message;
};

/// Halts a moving arm that is moving on stale information: no camera frame for cameraMs, the
/// pipeline's newest finished frame older than frameAgeMs, the screen silent for screenMs. The
/// lock lost and the object moved are judged per frame by GraspExecution; these three are about
/// time, which no frame can tell, so a thread of their own watches the clock. A trip calls the
/// halt hook once per stale spell; the watchdog re-arms when every signal is fresh again. Every
/// function is thread safe; the signal functions never block.
class SafetyWatchdog {
public:
    using Clock = std::chrono::steady_clock;

    /// What the watchdog watches and what it does: armMoving() must be thread safe and quick;
    /// halt() is called on the watchdog's thread (or check()'s caller).
    struct Hooks {
        std::function<bool()> armMoving;
        std::function<void(const WatchdogTrip&)> halt;
    };

    SafetyWatchdog(WatchdogOptions options, Hooks hooks);
    ~SafetyWatchdog();
    SafetyWatchdog(const SafetyWatchdog&) = delete;
    SafetyWatchdog& operator=(const SafetyWatchdog&) = delete;

    /// Starts or stops the polling thread (stop joins it; both idempotent).
    void start();
    void stop();

    /// New thresholds; the lockstep mode of the GUI tests turns it off (frames at a test's pace).
    void setOptions(const WatchdogOptions& options);
    void setEnabled(bool enabled);

    /// The camera delivered a frame (capture thread).
    void frameArrived(Clock::time_point when = Clock::now());
    /// The pipeline finished a frame the camera delivered at grabbedAt (processing thread).
    void frameProcessed(Clock::time_point grabbedAt);
    /// The screen is answering (GUI thread, a timer); the screen watchdog arms at the first one.
    void screenAnswered(Clock::time_point when = Clock::now());

    /// Looks once at `now` and halts on a trip; what the thread does every pollMs (tests call it
    /// with chosen times).
    std::optional<WatchdogTrip> check(Clock::time_point now);

private:
    std::optional<WatchdogTrip> staleSignal(Clock::time_point now) const;
    void loop();

    Hooks hooks_;
    std::atomic<bool> enabled_{true};
    std::atomic<double> cameraMs_{0.0};
    std::atomic<double> frameAgeMs_{0.0};
    std::atomic<double> screenMs_{0.0};
    std::atomic<double> pollMs_{10.0};
    /// Times as steady_clock ticks; 0: never.
    std::atomic<std::int64_t> lastFrame_{0};
    std::atomic<std::int64_t> lastProcessedGrab_{0};
    std::atomic<std::int64_t> lastScreen_{0};
    std::mutex checkMutex_;  ///< one check at a time, so that a trip halts once
    bool tripped_ = false;   ///< halted, and the signals not yet fresh again

    std::mutex threadMutex_;
    std::condition_variable wake_;
    bool stopRequested_ = false;
    std::thread thread_;
};

}  // namespace lasergrasp::core
