#include "eval/RecordSession.h"

#include <chrono>
#include <fstream>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/RecordingTee.h"
#include "io/SourceError.h"
#include "runtime/SessionEvents.h"
#include "runtime/Worker.h"
#include "sensor/FrameLimitSource.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

namespace {

constexpr int kPipelineNice = 10;

/// The simulation's frames, with each one's ground truth written under truth/ as it is made.
class TruthWriter : public ForwardingSource {
public:
    TruthWriter(std::unique_ptr<FrameSource> source, SimulatedSource& simulation,
                const fs::path& folder)
        : ForwardingSource(std::move(source)), simulation_(simulation), folder_(folder) {
        fs::create_directories(folder / "labels");
        lines_.open(folder / "truth.jsonl");
        if (!lines_) throw SourceError((folder / "truth.jsonl").string() + ": cannot write");
    }

    std::optional<Frame> grab() override {
        std::optional<SimulatedFrame> simulated = simulation_.grabWithTruth();
        if (!simulated) return std::nullopt;
        write(simulated->frame, simulated->truth);
        return std::move(simulated->frame);
    }

private:
    void write(const Frame& frame, const GroundTruth& truth) {
        const LaserTruth& laser = truth.laser;
        nlohmann::json objects = nlohmann::json::array();
        for (const ObjectTruth& o : truth.objects) {
            objects.push_back({{"id", o.id},
                               {"kind", kindName(o.kind)},
                               {"box", {o.box.x, o.box.y, o.box.width, o.box.height}},
                               {"visible_pixels", o.visiblePixels}});
        }
        const nlohmann::json line = {{"frame", frame.sequence},
                                     {"laser",
                                      {{"on", laser.on},
                                       {"visible", laser.visible},
                                       {"x", laser.pixel.x},
                                       {"y", laser.pixel.y},
                                       {"object", laser.hitObjectId},
                                       {"table", laser.hitsTable}}},
                                     {"objects", objects}};
        lines_ << line.dump() << '\n';
        const std::string labels = "labels/" + std::to_string(frame.sequence) + ".png";
        cv::imwrite((folder_ / labels).string(), truth.labels, {cv::IMWRITE_PNG_COMPRESSION, 1});
    }

    SimulatedSource& simulation_;
    fs::path folder_;
    std::ofstream lines_;
};

/// Makes the calling thread yield the CPU to the others (Linux applies nice per thread): the
/// pipeline beside a recording is best effort (it drops frames by design), the recording is
/// not, and on two cores the PNG writer and the pipeline compete for the same time.
void yieldToTheRecording() {
    setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), kPipelineNice);
}

}  // namespace

std::string RecordReport::toJson() const {
    return nlohmann::json{{"source", source},   {"folder", folder}, {"frames", frames},
                          {"dropped", dropped}, {"failed", failed}, {"processed", processed},
                          {"wall_s", wallS},    {"fps", fps},       {"error", error}}
        .dump(2);
}

RecordReport recordSession(std::unique_ptr<FrameSource> source, SimulatedSource* simulation,
                           std::unique_ptr<FrameProcessor> processor, const ParameterSet& params,
                           const fs::path& folder, std::uint64_t frames) {
    RecordReport report;
    report.source = source->name();
    report.folder = folder.string();
    auto recorder = std::make_shared<TumRecorder>(folder);
    writeSessionFile(folder, report.source, params.toJson());
    EventLog events(folder / "events.jsonl");
    if (simulation) {
        source = std::make_unique<TruthWriter>(std::move(source), *simulation, folder / "truth");
    }
    auto tee = std::make_unique<RecordingTee>(std::move(source));
    tee->setRecorder(recorder);
    Worker::Callbacks callbacks{[&](FrameResultPtr r) { events.frame(*r); },
                                [&](MessageLevel level, const std::string& text) {
                                    if (level != MessageLevel::Info) report.error = text;
                                }};
    Worker worker(std::make_unique<FrameLimitSource>(std::move(tee), frames), std::move(processor),
                  std::move(callbacks));
    worker.post({"yield to the recording", [](FrameProcessor&) { yieldToTheRecording(); }});
    const auto start = std::chrono::steady_clock::now();
    worker.start();
    while (!worker.waitUntilDrained(std::chrono::milliseconds(200))) {
    }
    report.wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const WorkerStats stats = worker.stats();
    worker.stop();
    const RecordingStats written = recorder->finish();
    report.frames = written.frames;
    report.dropped = written.dropped;
    report.failed = written.failed;
    if (report.error.empty()) report.error = written.error;
    report.processed = stats.processed;
    report.fps = report.wallS > 0 ? double(stats.grabbed) / report.wallS : 0.0;
    return report;
}

}  // namespace lasergrasp::core
