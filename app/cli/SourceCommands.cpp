#include "SourceCommands.h"

#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "CliOutput.h"
#include "SourceOpening.h"
#include "eval/FootageEvaluation.h"
#include "eval/HeadlessRun.h"
#include "eval/RecordSession.h"
#include "io/OpenNI2Source.h"
#include "pose/GuidedCapture.h"
#include "runtime/Pipeline.h"

namespace lasergrasp::cli {

namespace {

/// The source the user named, announced on stderr.
app::OpenedSource open(const SourceArgs& args, const core::ParameterSet& params) {
    app::OpenedSource opened =
        app::openNamedSource(args.uri, params, {args.realtime ? 1.0 : 0.0, args.loop});
    if (!opened.warning.empty()) std::cerr << "warning: " << opened.warning << '\n';
    const core::SourceInfo info = opened.source->info();
    std::cerr << "source: " << info.name;
    if (info.frameCount > 0) std::cerr << ", " << info.frameCount << " frames";
    if (!info.hasDepth) std::cerr << ", no depth: 3D stages off";
    std::cerr << '\n';
    return opened;
}

/// Throws unless the source ends by itself: the commands that read to the end need one.
void requireEnding(const core::FrameSource& source) {
    if (source.info().live) {
        throw std::runtime_error(source.name() +
                                 " never ends: give a recording (video:, images:, tum:, pcd:, "
                                 "rosbag:) to read to its end");
    }
}

/// "0°, 62°, 118°": the turns of the views a guided capture took.
std::string turnsText(const std::vector<double>& turnsRad) {
    std::string text;
    for (const double turn : turnsRad) {
        if (!text.empty()) text += ", ";
        text += std::to_string(int(std::lround(turn * 180.0 / M_PI))) + "\u00b0";
    }
    return text;
}

/// The pipeline of `params`, each template library it could not load said on stderr: a library
/// left out is a kind the lock cannot name.
std::unique_ptr<core::Pipeline> pipelineSayingWhatDidNotLoad(const core::ParameterSet& params) {
    auto pipeline = std::make_unique<core::Pipeline>(params);
    for (const std::string& error : pipeline->templateLibraries().errors)
        std::cerr << "warning: template library left out: " << error << '\n';
    return pipeline;
}

}  // namespace

void addSourceOptions(CLI::App& cmd, SourceArgs& args) {
    std::string schemes;
    for (const auto& [scheme, description] : core::sourceSchemes()) {
        schemes += "\n  " + description;
    }
    cmd.add_option("--source", args.uri, "Where frames come from:" + schemes);
    cmd.add_flag("--realtime", args.realtime,
                 "Play at the source's own rate (default: as fast as the pipeline takes)");
    cmd.add_flag("--loop", args.loop, "Start a recording again at its end");
}

int runOnSource(const SourceArgs& args, const core::ParameterSet& params, std::uint64_t frames,
                const std::string& jsonPath) {
    app::OpenedSource opened = open(args, params);
    const bool lockstep = !opened.source->info().live && !args.realtime;
    const auto report =
        core::runHeadless(std::move(opened.source), pipelineSayingWhatDidNotLoad(params), frames,
                          lockstep, opened.simulation);
    writeJson(report.toJson(), jsonPath);
    std::cerr << report.frames << " frames processed at " << report.fps << " fps, "
              << report.dropped << " dropped, pipeline p50 " << report.msPerFrameP50
              << " ms, source p50 " << report.sourceMsP50 << " ms\n";
    if (report.restingFrames > 0) {
        std::cerr << "lock held on " << report.lockedWhileResting << " of " << report.restingFrames
                  << " frames with the dot resting on an object\n";
    }
    if (!report.lastError.empty()) std::cerr << "last error: " << report.lastError << '\n';
    // A source that stopped on an error lost the frames after it: not a good run.
    return report.errors == 0 && report.frames > 0 && report.sourceError.empty() ? 0 : 1;
}

int recordCommand(const SourceArgs& args, const core::ParameterSet& params, const std::string& out,
                  std::uint64_t frames, const std::string& jsonPath) {
    app::OpenedSource opened = open(args, params);
    const auto report =
        core::recordSession(std::move(opened.source), opened.simulation,
                            pipelineSayingWhatDidNotLoad(params), params, out, frames);
    writeJson(report.toJson(), jsonPath);
    std::cerr << report.frames << " frames recorded at " << report.fps << " fps, " << report.dropped
              << " dropped, " << report.processed << " processed\n";
    if (!report.error.empty()) std::cerr << "error: " << report.error << '\n';
    return report.dropped == 0 && report.failed == 0 && report.frames > 0 ? 0 : 1;
}

int devicesCommand(const std::string& jsonPath) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& device : core::listOpenNI2Devices()) {
        list.push_back({{"uri", "openni2:" + device.uri}, {"name", device.name}});
    }
    writeJson(nlohmann::json{{"openni2", list}}.dump(2), jsonPath);
    if (list.empty()) std::cerr << "no OpenNI2 camera connected\n";
    return 0;
}

int evalFootageCommand(const SourceArgs& args, const core::ParameterSet& params,
                       const std::string& labelsPath, const std::string& jsonPath) {
    const auto labels = core::readLaserLabels(labelsPath);
    app::OpenedSource opened = open(args, params);
    requireEnding(*opened.source);
    const core::FootageScore score = core::evaluateFootage(*opened.source, labels, params);
    writeJson(score.toJson(), jsonPath);
    if (!score.error.empty()) std::cerr << "the source stopped: " << score.error << '\n';
    return score.error.empty() ? 0 : 1;
}

int detectLaserOnSource(const SourceArgs& args, const core::ParameterSet& params,
                        const std::string& jsonPath) {
    app::OpenedSource opened = open(args, params);
    requireEnding(*opened.source);
    core::Pipeline pipeline(params);
    std::ofstream file;
    if (!jsonPath.empty() && jsonPath != "-") file.open(jsonPath);
    std::ostream& out = file.is_open() ? static_cast<std::ostream&>(file) : std::cout;
    while (const auto frame = opened.source->grab()) {
        const core::FrameResult r = pipeline.process(std::make_shared<const core::Frame>(*frame));
        nlohmann::json line = {{"frame", frame->sequence}, {"status", r.status}};
        if (const auto& laser = r.detections.laser) {
            line["laser"] = {{"centre", {laser->centre().x, laser->centre().y}},
                             {"confidence", laser->score}};
        }
        out << line.dump() << '\n';
    }
    const std::string error = opened.source->lastError();
    if (!error.empty()) std::cerr << "the source stopped: " << error << '\n';
    return error.empty() ? 0 : 1;
}

int guidedCaptureCommand(const SourceArgs& args, const core::ParameterSet& params,
                         const std::string& kind, int k, const std::vector<int>& at,
                         const std::string& out, const std::string& jsonPath) {
    const auto wanted = core::kindFromName(kind);
    if (!wanted) throw std::runtime_error("'" + kind + "' is not an object kind");
    if (!at.empty() && at.size() != 2) throw std::runtime_error("--at takes X,Y (pixels)");
    app::OpenedSource opened = open(args, params);
    std::optional<cv::Point> pixel;
    if (at.size() == 2) pixel = cv::Point(at[0], at[1]);
    core::GuidedCapture capture(kind, *wanted, k, params, pixel);
    int frames = 0;
    std::string shown;
    while (!capture.state().done) {
        const std::optional<core::Frame> frame = opened.source->grab();
        if (!frame) break;
        ++frames;
        const core::GuidedCaptureState& state = capture.update(*frame);
        if (state.hint != shown) std::cerr << "frame " << frames << ": " << state.hint << '\n';
        shown = state.hint;
    }
    const core::GuidedCaptureState& state = capture.state();
    if (!state.done) {
        const std::string why = opened.source->lastError();
        throw std::runtime_error(opened.source->name() + " ended after " + std::to_string(frames) +
                                 " frames with " + std::to_string(state.capturedYawsRad.size()) +
                                 " of " + std::to_string(state.k) + " views taken (at " +
                                 turnsText(state.capturedYawsRad) + ")" +
                                 (why.empty() ? "" : " (" + why + ")") + "; nothing saved");
    }
    const core::TemplateLibrary library = capture.library(opened.source->name());
    core::saveTemplateLibrary(library, out);
    nlohmann::json turns = nlohmann::json::array();
    for (const auto& view : library.views) turns.push_back(view.yawRad * 180.0 / M_PI);
    writeJson(nlohmann::json{{"library", out},
                             {"object", kind},
                             {"views", library.k},
                             {"frames", frames},
                             {"turns_deg", turns}}
                  .dump(2),
              jsonPath);
    std::cout << out << ": " << library.k << " views of " << kind << " from " << frames
              << " frames\n";
    return 0;
}

}  // namespace lasergrasp::cli
