#include "eval/HeadlessRun.h"

#include <chrono>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/Percentiles.h"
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

/// What the processed frames measured, gathered on the processing thread.
struct RunTally {
    std::vector<double> pipelineMs, latencyMs;
    std::map<std::string, std::vector<double>> stageMs;
    std::uint64_t locked = 0, determined = 0;

    void add(const FrameResult& r) {
        pipelineMs.push_back(r.pipelineMs);
        latencyMs.push_back(r.latencyMs);
        for (const auto& t : r.timings) stageMs[t.stage].push_back(t.ms);
        // The segmentation's own steps, so that a slow frame shows where its time went.
        if (r.segmentation) {
            for (const auto& t : r.segmentation->timings)
                stageMs["segmentation/" + t.stage].push_back(t.ms);
        }
        locked += r.lock.locked ? 1 : 0;
        determined += r.determination.found() ? 1 : 0;
    }
};

nlohmann::json stagesJson(const std::map<std::string, std::pair<double, double>>& stages) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [stage, ms] : stages) j[stage] = {{"p50", ms.first}, {"p95", ms.second}};
    return j;
}

}  // namespace

std::string HeadlessRunReport::toJson() const {
    const nlohmann::json j = {{"source", source},
                              {"frames", frames},
                              {"grabbed", grabbed},
                              {"dropped", dropped},
                              {"errors", errors},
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
                              {"locked_frames", lockedFrames},
                              {"determined_frames", determinedFrames},
                              {"last_status", lastStatus},
                              {"last_error", lastError}};
    return j.dump(2);
}

HeadlessRunReport runHeadless(std::unique_ptr<FrameSource> source,
                              std::unique_ptr<FrameProcessor> processor, std::uint64_t frames,
                              bool lockstep) {
    HeadlessRunReport report;
    report.source = source->name();
    std::vector<double> grabMs;
    RunTally tally;
    std::mutex mutex;
    Worker::Callbacks callbacks{[&](FrameResultPtr r) {
                                    std::lock_guard<std::mutex> lock(mutex);
                                    tally.add(*r);
                                    report.lastStatus = r->status;
                                    if (!r->ok()) report.lastError = r->error;
                                },
                                [&](MessageLevel level, const std::string& text) {
                                    std::lock_guard<std::mutex> lock(mutex);
                                    if (level != MessageLevel::Info) report.lastError = text;
                                }};
    std::unique_ptr<FrameSource> timed = std::make_unique<TimedSource>(std::move(source), grabMs);
    const auto gate = std::make_shared<LockstepGate>();  // outlives the worker
    if (lockstep) {
        timed = gate->wrap(std::move(timed));
        processor = gate->wrap(std::move(processor));
    }
    Worker worker(std::make_unique<FrameLimitSource>(std::move(timed), frames),
                  std::move(processor), std::move(callbacks));
    const auto start = Clock::now();
    worker.start();
    while (!worker.waitUntilDrained(std::chrono::milliseconds(200))) {
    }
    report.wallS = std::chrono::duration<double>(Clock::now() - start).count();
    const WorkerStats stats = worker.stats();
    gate->open();
    worker.stop();

    report.frames = stats.processed;
    report.grabbed = stats.grabbed;
    report.dropped = stats.dropped;
    report.errors = stats.errors;
    report.fps = report.wallS > 0 ? stats.processed / report.wallS : 0.0;
    report.sourceFps = report.wallS > 0 ? stats.grabbed / report.wallS : 0.0;
    report.msPerFrameP50 = percentile(tally.pipelineMs, 50);
    report.msPerFrameP95 = percentile(tally.pipelineMs, 95);
    report.sourceMsP50 = percentile(grabMs, 50);
    report.sourceMsP95 = percentile(grabMs, 95);
    report.latencyMsP50 = percentile(tally.latencyMs, 50);
    report.latencyMsP95 = percentile(tally.latencyMs, 95);
    for (const auto& [stage, ms] : tally.stageMs)
        report.stageMs[stage] = {percentile(ms, 50), percentile(ms, 95)};
    report.lockedFrames = tally.locked;
    report.determinedFrames = tally.determined;
    return report;
}

}  // namespace lasergrasp::core
