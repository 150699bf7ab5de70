#include "eval/HeadlessRun.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>
#include <random>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/Percentiles.h"
#include "eval/DetectionEvaluation.h"
#include "runtime/LockstepGate.h"
#include "runtime/Worker.h"
#include "sensor/ForwardingSource.h"
#include "sensor/FrameLimitSource.h"

namespace lasergrasp::core {

namespace {

using Clock = std::chrono::steady_clock;

/// Measures the time of every grab() of the source it wraps.
class TimedSource : public ForwardingSource {
public:
    TimedSource(std::unique_ptr<FrameSource> inner, std::vector<double>& grabMs)
        : ForwardingSource(std::move(inner)), grabMs_(grabMs) {}
    std::optional<Frame> grab() override {
        const auto start = Clock::now();
        auto frame = inner().grab();
        if (frame) {
            grabMs_.push_back(
                std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        }
        return frame;
    }

private:
    std::vector<double>& grabMs_;  ///< written on the capture thread, read after it joined
};

/// The simulation's truth of the frames grabbed and not yet scored, by sensor time: written by
/// the capture thread, taken by the processing thread's results (in order, so everything
/// before a result's frame is dropped with it and the log stays a few frames long).
class AimTruthLog {
public:
    /// What the truth expects of a frame's lock.
    struct Aim {
        GroundTruth truth;     ///< the objects' boxes and the dot (no label image)
        bool resting = false;  ///< the dot has been on truth.laser.hitObjectId for kLockSettleS
    };

    void add(double timestampS, GroundTruth truth) {
        const int on = truth.laser.on && truth.laser.visible ? truth.laser.hitObjectId : 0;
        if (on != restingOn_) restingOn_ = on, restingSinceS_ = timestampS;
        truth.labels.release();
        const bool resting = on != 0 && timestampS - restingSinceS_ >= kLockSettleS;
        const std::lock_guard<std::mutex> lock(mutex_);
        aims_.emplace(timestampS, Aim{std::move(truth), resting});
    }

    /// The aim of the frame taken at `timestampS`, if it was logged; forgets it and older ones.
    std::optional<Aim> take(double timestampS) {
        const std::lock_guard<std::mutex> lock(mutex_);
        const auto it = aims_.find(timestampS);
        std::optional<Aim> aim;
        if (it != aims_.end()) aim = std::move(it->second);
        aims_.erase(aims_.begin(), aims_.upper_bound(timestampS));
        return aim;
    }

private:
    int restingOn_ = 0;  // capture thread only
    double restingSinceS_ = 0.0;
    std::mutex mutex_;
    std::map<double, Aim> aims_;
};

/// Grabs from the simulation with its truth, logs the truth, and passes the frame on.
class TruthLoggingSource : public ForwardingSource {
public:
    TruthLoggingSource(std::unique_ptr<FrameSource> inner, SimulatedSource& simulation,
                       AimTruthLog& log)
        : ForwardingSource(std::move(inner)), simulation_(simulation), log_(log) {}
    std::optional<Frame> grab() override {
        auto simulated = simulation_.grabWithTruth();
        if (!simulated) return std::nullopt;
        log_.add(simulated->frame.timestampS, std::move(simulated->truth));
        return std::move(simulated->frame);
    }

private:
    SimulatedSource& simulation_;  ///< the same object as inner()
    AimTruthLog& log_;
};

/// Up to kTimingSamples values drawn uniformly from all offered (reservoir sampling, Vitter's
/// algorithm R, by hand: the standard library has no bounded sample of a stream).
class TimingSample {
public:
    void offer(double value, std::mt19937_64& random) {
        ++offered_;
        if (values_.size() < kTimingSamples) {
            values_.push_back(value);
            return;
        }
        const std::uint64_t slot =
            std::uniform_int_distribution<std::uint64_t>(0, offered_ - 1)(random);
        if (slot < kTimingSamples) values_[std::size_t(slot)] = value;
    }
    const std::vector<double>& values() const { return values_; }

private:
    std::vector<double> values_;
    std::uint64_t offered_ = 0;
};

/// What the processed frames measured, gathered on the processing thread.
struct RunTally {
    TimingSample pipelineMs, latencyMs;
    std::map<std::string, TimingSample> stageMs;
    std::uint64_t processed = 0, locked = 0, determined = 0;
    std::int64_t firstLock = -1;
    double firstLockS = 0.0;
    std::uint64_t resting = 0, lockedWhileResting = 0;
    std::mt19937_64 random{1};

    /// The lock against the truth: on a frame whose dot rests on an object, the lock must hold
    /// that object and Eq. (1) its cluster.
    void score(const FrameResult& r, const AimTruthLog::Aim& aim) {
        if (!aim.resting) return;
        ++resting;
        const bool right = lockedId(r.lock, aim.truth) == aim.truth.laser.hitObjectId;
        lockedWhileResting += right && r.determination.found() ? 1 : 0;
    }

    void add(const FrameResult& r, double elapsedS) {
        pipelineMs.offer(r.pipelineMs, random);
        latencyMs.offer(r.latencyMs, random);
        for (const auto& t : r.timings) stageMs[t.stage].offer(t.ms, random);
        // The segmentation's own steps, so that a slow frame shows where its time went.
        if (r.segmentation) {
            for (const auto& t : r.segmentation->timings)
                stageMs["segmentation/" + t.stage].offer(t.ms, random);
        }
        locked += r.lock.locked ? 1 : 0;
        determined += r.determination.found() ? 1 : 0;
        if (firstLock < 0 && r.lock.locked)
            firstLock = std::int64_t(processed), firstLockS = elapsedS;
        ++processed;
    }
};

/// The resident memory at a minute into the run, at its end and at its largest.
struct MemoryWatch {
    void sample(double elapsedS) {
        const double mb = residentMemoryMb();
        if (elapsedS >= 60.0 && atMinute == 0.0) atMinute = mb;
        end = mb;
        largest = std::max(largest, mb);
    }
    double atMinute = 0.0, end = 0.0, largest = 0.0;
};

nlohmann::json stagesJson(const std::map<std::string, std::pair<double, double>>& stages) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [stage, ms] : stages) j[stage] = {{"p50", ms.first}, {"p95", ms.second}};
    return j;
}

}  // namespace

double residentMemoryMb() {
    std::ifstream statm("/proc/self/statm");
    long pages = 0, resident = 0;
    if (!(statm >> pages >> resident)) return 0.0;
    return double(resident) * double(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

std::string HeadlessRunReport::toJson() const {
    const nlohmann::json j = {{"source", source},
                              {"frames", frames},
                              {"grabbed", grabbed},
                              {"dropped", dropped},
                              {"errors", errors},
                              {"late_frames", late},
                              {"wall_s", wallS},
                              {"fps", fps},
                              {"source_fps", sourceFps},
                              {"ms_per_frame_p50", msPerFrameP50},
                              {"ms_per_frame_p95", msPerFrameP95},
                              {"source_ms_p50", sourceMsP50},
                              {"source_ms_p95", sourceMsP95},
                              {"latency_ms_p50", latencyMsP50},
                              {"latency_ms_p95", latencyMsP95},
                              {"stages_ms", stagesJson(stageMs)},
                              {"rss_mb_at_minute", rssMbAtMinute},
                              {"rss_mb_end", rssMbEnd},
                              {"rss_mb_max", rssMbMax},
                              {"locked_frames", lockedFrames},
                              {"determined_frames", determinedFrames},
                              {"first_lock_frame", firstLockFrame},
                              {"first_lock_s", firstLockS},
                              {"resting_frames", restingFrames},
                              {"locked_while_resting", lockedWhileResting},
                              {"last_status", lastStatus},
                              {"last_error", lastError},
                              {"source_error", sourceError}};
    return j.dump(2);
}

HeadlessRunReport runHeadless(std::unique_ptr<FrameSource> source,
                              std::unique_ptr<FrameProcessor> processor, std::uint64_t frames,
                              bool lockstep, SimulatedSource* simulation) {
    HeadlessRunReport report;
    report.source = source->name();
    std::vector<double> grabMs;
    RunTally tally;
    AimTruthLog truthLog;  // outlives the worker
    std::mutex mutex;
    auto start = Clock::now();
    const auto elapsedS = [&] {
        return std::chrono::duration<double>(Clock::now() - start).count();
    };
    Worker::Callbacks callbacks{[&](FrameResultPtr r) {
                                    std::lock_guard<std::mutex> lock(mutex);
                                    tally.add(*r, elapsedS());
                                    if (!simulation || !r->frame) return;
                                    if (auto aim = truthLog.take(r->frame->timestampS))
                                        tally.score(*r, *aim);
                                    report.lastStatus = r->status;
                                    if (!r->ok()) report.lastError = r->error;
                                },
                                [&](MessageLevel level, const std::string& text) {
                                    std::lock_guard<std::mutex> lock(mutex);
                                    if (level != MessageLevel::Info) report.lastError = text;
                                }};
    if (simulation)
        source = std::make_unique<TruthLoggingSource>(std::move(source), *simulation, truthLog);
    std::unique_ptr<FrameSource> timed = std::make_unique<TimedSource>(std::move(source), grabMs);
    const auto gate = std::make_shared<LockstepGate>();  // outlives the worker
    if (lockstep) {
        timed = gate->wrap(std::move(timed));
        processor = gate->wrap(std::move(processor));
    }
    Worker worker(std::make_unique<FrameLimitSource>(std::move(timed), frames),
                  std::move(processor), std::move(callbacks));
    MemoryWatch memory;
    start = Clock::now();
    worker.start();
    for (double next = 0.0; !worker.waitUntilDrained(std::chrono::milliseconds(200));) {
        if (elapsedS() >= next) memory.sample(elapsedS()), next += 1.0;
    }
    report.wallS = elapsedS();
    memory.sample(report.wallS);
    const WorkerStats stats = worker.stats();
    gate->open();
    worker.stop();

    report.frames = stats.processed;
    report.grabbed = stats.grabbed;
    report.dropped = stats.dropped;
    report.errors = stats.errors;
    report.sourceError = stats.sourceError;
    report.late = stats.late;
    report.fps = report.wallS > 0 ? stats.processed / report.wallS : 0.0;
    report.sourceFps = report.wallS > 0 ? stats.grabbed / report.wallS : 0.0;
    report.msPerFrameP50 = percentile(tally.pipelineMs.values(), 50);
    report.msPerFrameP95 = percentile(tally.pipelineMs.values(), 95);
    report.sourceMsP50 = percentile(grabMs, 50);
    report.sourceMsP95 = percentile(grabMs, 95);
    report.latencyMsP50 = percentile(tally.latencyMs.values(), 50);
    report.latencyMsP95 = percentile(tally.latencyMs.values(), 95);
    for (const auto& [stage, ms] : tally.stageMs)
        report.stageMs[stage] = {percentile(ms.values(), 50), percentile(ms.values(), 95)};
    report.rssMbAtMinute = memory.atMinute;
    report.rssMbEnd = memory.end;
    report.rssMbMax = memory.largest;
    report.lockedFrames = tally.locked;
    report.determinedFrames = tally.determined;
    report.firstLockFrame = tally.firstLock;
    report.firstLockS = tally.firstLockS;
    report.restingFrames = tally.resting;
    report.lockedWhileResting = tally.lockedWhileResting;
    return report;
}

}  // namespace lasergrasp::core
