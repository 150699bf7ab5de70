#include "eval/ResultsReport.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "eval/DetectionEvaluation.h"
#include "eval/GraspTrials.h"
#include "eval/HandTurnedRecording.h"
#include "eval/HeadlessRun.h"
#include "eval/LaserPhotoEvaluation.h"
#include "eval/PoseBenchmark.h"
#include "eval/RealLockEvaluation.h"
#include "eval/RecordSession.h"
#include "eval/SegmentationEvaluation.h"
#include "io/OpenSource.h"
#include "pose/GuidedCapture.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

namespace {

// Seeds the report runs on. None of them was used while tuning (docs/benchmarks.md lists the
// tuned ones: detection 1-8, pose 1-6, grasp 1), so these figures are held out.
constexpr std::uint64_t kDetectionSeed = 9;
constexpr std::uint64_t kSegmentationSeed = 9;
constexpr std::uint64_t kPosePaperSeed = 10;  // the paper's fixed motion; the seed is the noise
constexpr std::uint64_t kPoseRandomSeed = 7;
constexpr std::uint64_t kGraspSeed = 2;
constexpr std::uint64_t kRealLockSeed = 7;  ///< eval-lock was looked at on seeds 1-6
/// Hand-turned recordings of the guided capture: 1-3 were used while tuning it, 4-14 looked at
/// while fixing its turn measurement.
constexpr std::uint64_t kHandTurnedSeeds[] = {15, 16};
constexpr ObjectKind kGuidedObject = ObjectKind::Banana;

/// The sizes of one report.
struct Sizes {
    int detectionFrames, segmentationScenes, paperRepeats, randomRepeats, graspTrials, runFrames,
        recordFrames;
    int handTurnedRecordings, guidedRepeats;  ///< of the guided capture's figures
    int realLockFramesPerAim;
};

Sizes sizesFor(bool quick) {
    return quick ? Sizes{300, 3, 1, 2, 1, 100, 150, 1, 2, 4}
                 : Sizes{2000, 20, 10, 10, 30, 300, 300, 2, 50, 15};
}

std::string number(double value, int decimals) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

std::string percent(const nlohmann::json& value, int decimals = 1) {
    return value.is_null() ? "n/a" : number(100.0 * value.get<double>(), decimals) + " %";
}

std::string ms(const nlohmann::json& value) {
    return value.is_null() ? "n/a" : number(value.get<double>(), 1) + " ms";
}

/// One row of a headline table: the figure, its value, where it comes from.
struct Row {
    std::string figure, value, data;
};

std::string table(const std::vector<Row>& rows) {
    std::ostringstream out;
    out << "| figure | value | measured on |\n|---|---|---|\n";
    for (const auto& r : rows)
        out << "| " << r.figure << " | " << r.value << " | " << r.data << " |\n";
    return out.str();
}

/// The other laser detector than the parameters' own (vision.laser.detector).
std::string otherDetector(const ParameterSet& params) {
    return params.get(param::vision_laser_detector) == "classic" ? "learned" : "classic";
}

/// The detection benchmark's figures of the parameters' laser detector ("own") and of the other
/// one ("other"), on the same frames.
struct DetectionFigures {
    nlohmann::json own, other;
};

DetectionFigures detection(const Sizes& sizes, const ParameterSet& params, bool randomCamera) {
    DetectionEvalOptions options;
    options.frames = sizes.detectionFrames;
    options.seed = kDetectionSeed;
    options.randomCamera = randomCamera;
    ParameterSet other = params;
    other.set(param::vision_laser_detector, otherDetector(params));
    options.variants = {{"own", params}, {"other", other}};
    options.defaultVariant = "own";
    const nlohmann::json r =
        nlohmann::json::parse(runDetectionEvaluation(demoScene(), params, options));
    return {r["detectors"]["own"], r["detectors"]["other"]};
}

/// The camera move of the report's jittered pose figures: a wheelchair's camera between sessions.
constexpr double kCameraJitterDeg = 10.0;
constexpr double kCameraJitterM = 0.05;

nlohmann::json poseBench(int repeats, bool random, const ParameterSet& params,
                         bool cameraJitter = false) {
    PoseBenchOptions options;
    options.repeats = repeats;
    options.randomPoses = random;
    if (cameraJitter) {
        options.cameraJitterDeg = kCameraJitterDeg;
        options.cameraJitterM = kCameraJitterM;
    }
    options.seed = random ? kPoseRandomSeed : kPosePaperSeed;
    options.methods = {*poseMethodFromName(params.get(param::pose_method))};
    return nlohmann::json::parse(runPoseBenchmark(options, params).json);
}

/// One guided capture from a simulated hand-turned recording, and the pose benchmark (random
/// poses) of its library.
struct GuidedFigures {
    std::uint64_t recordingSeed = 0;
    bool complete = false;           ///< all k views were taken before the recording ended
    double worstTurnErrorDeg = 0.0;  ///< of the views' measured turns against the rests'
    double guidedSuccess = 0.0;      ///< 0 when the capture is incomplete: nothing to use
};

/// The turn of the rest nearest `yawRad`: every view is taken at a rest.
double nearestRest(const HandTurnedReport& recording, double yawRad) {
    double best = recording.restYawsRad.front();
    for (const double rest : recording.restYawsRad) {
        if (std::abs(std::remainder(rest - yawRad, 2.0 * M_PI)) <
            std::abs(std::remainder(best - yawRad, 2.0 * M_PI)))
            best = rest;
    }
    return best;
}

double poseSuccess(int repeats, const std::vector<std::string>& libraryDirs,
                   const ParameterSet& params) {
    PoseBenchOptions options;
    options.repeats = repeats;
    options.randomPoses = true;
    options.seed = kPoseRandomSeed;
    options.objects = {kGuidedObject};
    options.libraryDirs = libraryDirs;
    options.methods = {*poseMethodFromName(params.get(param::pose_method))};
    return nlohmann::json::parse(runPoseBenchmark(options, params).json)["methods"][params.get(
        param::pose_method)]["success_rate"]
        .get<double>();
}

GuidedFigures guidedCapture(std::uint64_t seed, int repeats, const ParameterSet& params) {
    const auto folder = std::filesystem::temp_directory_path() /
                        ("lasergrasp-report-guided-" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder);
    const int k = params.get(param::pose_capture_k);
    // The recording `make-hand-turned --seed` writes: the script and the sensor noise of `seed`.
    ParameterSet recordingParams = params;
    recordingParams.set(param::sim_seed, int(seed));
    const HandTurnedReport recording =
        writeHandTurnedRecording(kGuidedObject, k, seed, folder / "recording", recordingParams);
    GuidedFigures figures;
    figures.recordingSeed = seed;
    const auto source = openSource(SourceUri::parse("tum:" + recording.folder), {});
    GuidedCapture capture(kindName(kGuidedObject), kGuidedObject, k, params);
    while (!capture.state().done) {
        const std::optional<Frame> frame = source->grab();
        if (!frame) break;
        capture.update(*frame);
    }
    figures.complete = capture.state().done;
    if (figures.complete) {
        const TemplateLibrary library = capture.library(source->name());
        for (const TemplateView& view : library.views) {
            const double error =
                std::remainder(view.yawRad - nearestRest(recording, view.yawRad), 2.0 * M_PI);
            figures.worstTurnErrorDeg =
                std::max(figures.worstTurnErrorDeg, std::abs(error) * 180.0 / M_PI);
        }
        saveTemplateLibrary(library, (folder / "library").string());
        figures.guidedSuccess = poseSuccess(repeats, {(folder / "library").string()}, params);
    }
    std::filesystem::remove_all(folder);
    return figures;
}

nlohmann::json graspTrials(int trials, const ParameterSet& params) {
    GraspTrialOptions options;
    options.trials = trials;
    options.seed = kGraspSeed;
    return nlohmann::json::parse(runGraspTrials(options, params).json);
}

HeadlessRunReport liveLoop(int frames, const ParameterSet& params) {
    auto simulation = std::make_unique<SimulatedSource>(demoScene(), params, false);
    SimulatedSource* truth = simulation.get();
    return runHeadless(std::move(simulation), std::make_unique<Pipeline>(params),
                       std::uint64_t(frames), false, truth);
}

}  // namespace

/// The simulated camera recorded at its own 30 Hz into a scratch folder, the pipeline beside it.
RecordReport recording(int frames, const ParameterSet& params) {
    const auto folder = std::filesystem::temp_directory_path() /
                        ("lasergrasp-report-recording-" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder);
    auto source = std::make_unique<SimulatedSource>(demoScene(), params, /*realtime=*/true);
    SimulatedSource* simulation = source.get();
    RecordReport report =
        recordSession(std::move(source), simulation, std::make_unique<Pipeline>(params), params,
                      folder, std::uint64_t(frames));
    std::filesystem::remove_all(folder);
    return report;
}

std::optional<std::string> withHeadline(const std::string& document, const std::string& table) {
    const std::string begin = "<!-- headline:begin -->", end = "<!-- headline:end -->";
    const auto from = document.find(begin);
    const auto to = document.find(end);
    if (from == std::string::npos || to == std::string::npos || to < from) return std::nullopt;
    std::string out = document;
    out.replace(from + begin.size(), to - from - begin.size(), "\n" + table);
    return out;
}

ResultsReport runResultsReport(const ResultsReportOptions& options, const ParameterSet& params,
                               const std::function<void(const std::string&)>& progress) {
    const Sizes sizes = sizesFor(options.quick);
    const auto step = [&](const std::string& what) {
        if (progress) progress(what);
    };
    step("detection");
    const DetectionFigures ideal = detection(sizes, params, false);
    const nlohmann::json& det = ideal.own;
    // The timed benchmarks first, while the machine is as quiet as at the start.
    step("live loop");
    const HeadlessRunReport run = liveLoop(sizes.runFrames, params);
    step("recording");
    const RecordReport recorded = recording(sizes.recordFrames, params);
    step("segmentation");
    std::optional<nlohmann::json> mosd;
    if (!options.mosdDir.empty()) {
        mosd = nlohmann::json::parse(
            runMosdSegmentationEvaluation(mosdScenePaths(options.mosdDir), params));
    }
    std::optional<nlohmann::json> realLock, realLockRandom;
    if (!options.mosdDir.empty()) {
        step("lock on real frames");
        RealLockOptions lockOptions;
        lockOptions.seed = kRealLockSeed;
        lockOptions.framesPerAim = sizes.realLockFramesPerAim;
        realLock = nlohmann::json::parse(
            runRealLockEvaluation(mosdScenePaths(options.mosdDir), params, lockOptions));
        lockOptions.randomCamera = true;
        realLockRandom = nlohmann::json::parse(
            runRealLockEvaluation(mosdScenePaths(options.mosdDir), params, lockOptions));
    }
    SimSegmentationOptions simSeg;
    simSeg.scenes = sizes.segmentationScenes;
    simSeg.seed = kSegmentationSeed;
    const nlohmann::json seg = nlohmann::json::parse(runSimSegmentationEvaluation(simSeg, params));
    step("detection, random camera");
    const DetectionFigures randomCamera = detection(sizes, params, true);
    const nlohmann::json& randomDet = randomCamera.own;
    std::optional<nlohmann::json> photos;
    if (!options.laserPhotoLabels.empty()) {
        step("real laser photos");
        LaserPhotoOptions photoOptions;
        if (!options.mosdDir.empty()) photoOptions.dotlessSources = {"pcd:" + options.mosdDir};
        photos = nlohmann::json::parse(
            evaluateLaserPhotos(readLaserPhotos(options.laserPhotoLabels, options.sharedDataDir),
                                params, photoOptions)
                .toJson())["laser_photos"];
    }
    step("pose (paper protocol)");
    const std::string method = params.get(param::pose_method);
    const nlohmann::json paper = poseBench(sizes.paperRepeats, false, params)["methods"][method];
    step("pose (random poses)");
    const nlohmann::json random = poseBench(sizes.randomRepeats, true, params)["methods"][method];
    step("pose (random poses, the camera moved)");
    const nlohmann::json jittered =
        poseBench(sizes.randomRepeats, true, params, true)["methods"][method];
    step("grasp trials");
    const nlohmann::json grasp = graspTrials(sizes.graspTrials, params);
    step("guided capture");
    const double turntableSuccess = poseSuccess(sizes.guidedRepeats, {}, params);
    std::vector<GuidedFigures> guided;
    for (int i = 0; i < sizes.handTurnedRecordings; ++i)
        guided.push_back(guidedCapture(kHandTurnedSeeds[i], sizes.guidedRepeats, params));

    const std::string simDet = "simulation, seed " + std::to_string(kDetectionSeed) + ", " +
                               std::to_string(sizes.detectionFrames) + " frames";
    const std::string paperPoses = "simulation, paper protocol, k = 6, seed " +
                                   std::to_string(kPosePaperSeed) + ", " +
                                   std::to_string(sizes.paperRepeats) + " per object";
    const std::string randomPoses = "simulation, random poses seed " +
                                    std::to_string(kPoseRandomSeed) + ", " +
                                    std::to_string(sizes.randomRepeats) + " per object";
    const std::string trials = "simulation, seed " + std::to_string(kGraspSeed) + ", " +
                               std::to_string(sizes.graspTrials) + " per object";
    std::vector<Row> headline = {
        {"laser recall / precision",
         percent(det["laser_recall"]) + " / " + percent(det["laser_precision"]), simDet},
        {"lock precision / recall",
         percent(det["lock_precision"]) + " / " + percent(det["lock_recall"]), simDet},
        {"false locks (ideal lock off)", percent(det["false_lock_rate"]), simDet},
        {"time to lock p50 / p95",
         ms(det["time_to_lock_ms_p50"]) + " / " + ms(det["time_to_lock_ms_p95"]), simDet},
        {"detection path p50 / p95",
         ms(det["ms_per_frame_p50"]) + " / " + ms(det["ms_per_frame_p95"]), simDet},
    };
    const std::string randomCam = simDet + ", a camera and pointer drawn per episode";
    const std::string other = otherDetector(params);
    const auto randomRows = [&](const nlohmann::json& d, const std::string& which) {
        headline.push_back({"laser recall / precision, random camera" + which,
                            percent(d["laser_recall"]) + " / " + percent(d["laser_precision"]),
                            randomCam});
        headline.push_back({"false locks / time to lock p50, random camera" + which,
                            percent(d["false_lock_rate"]) + " / " + ms(d["time_to_lock_ms_p50"]),
                            randomCam});
        headline.push_back(
            {"laser stage p50 / p95, random camera" + which,
             ms(d["stages"]["laser"]["ms_p50"]) + " / " + ms(d["stages"]["laser"]["ms_p95"]),
             randomCam});
    };
    randomRows(randomDet, "");
    randomRows(randomCamera.other, ", " + other + " detector");
    headline.push_back(
        {"laser recall / precision, " + other + " detector",
         percent(ideal.other["laser_recall"]) + " / " + percent(ideal.other["laser_precision"]),
         simDet});
    if (photos) {
        const auto photoRow = [&](const char* key, const std::string& name) {
            const nlohmann::json& s = (*photos)[key];
            headline.push_back(
                {"laser on real photos, " + name,
                 "recall " + percent(s["laser_recall"]) + ", precision " +
                     percent(s["laser_precision"]) + ", detections on " + percent(s["fp_rate"]) +
                     " of dot-less frames",
                 std::to_string(s["visible"].get<int>()) + " photos with a dot, " +
                     std::to_string(s["dotless"].get<int>()) +
                     " dot-less real frames (development data: looked at, not fitted on)"});
        };
        photoRow("pointer_colour", "colour set");
        photoRow("auto_colour", "colour auto");
        photoRow("other_pointer_colour", other + " detector, colour set");
        photoRow("other_auto_colour", other + " detector, colour auto");
        photoRow("hsv_baseline", "HSV threshold baseline");
    }
    if (realLock) {
        const auto lockRow = [&](const nlohmann::json& r, const std::string& camera) {
            headline.push_back(
                {"lock precision / recall on real RGB-D frames, " + camera,
                 percent(r["lock"]["lock_precision"]) + " / " + percent(r["lock"]["lock_recall"]) +
                     " (" + std::to_string(r["aims_locked_right"].get<int>()) + " of " +
                     std::to_string(r["aims"].get<int>()) + " objects locked, laser recall " +
                     percent(r["laser_recall"]) + ")",
                 "a dot painted on each object of the mOSD scenes of `" + options.mosdLabel +
                     "`, seed " + std::to_string(kRealLockSeed) +
                     " (development data: looked at while choosing the lock rule)"});
        };
        lockRow(*realLock, "ideal camera");
        lockRow(*realLockRandom, "random camera");
    }
    if (mosd) {
        headline.push_back(
            {"segmentation mean IoU", number((*mosd)["overall"]["mean_iou"], 3),
             "real mOSD scenes of `" + options.mosdLabel + "` (development data: tuned on)"});
    }
    headline.push_back({"segmentation mean IoU", number(seg["overall"]["mean_iou"], 3),
                        "simulation, " + std::to_string(sizes.segmentationScenes) +
                            " random table-tops, seed " + std::to_string(kSegmentationSeed)});
    headline.push_back({"object determination (Eq. 1)",
                        percent(seg["overall"]["determination"]["accuracy"]),
                        "the same simulated table-tops"});
    headline.push_back({"pose E_r / success",
                        percent(paper["E_r"], 2) + " / " + percent(paper["success_rate"]),
                        paperPoses});
    headline.push_back({"pose E_r / success",
                        percent(random["E_r"], 2) + " / " + percent(random["success_rate"]),
                        randomPoses});
    headline.push_back({"pose E_r / success, camera moved " + number(kCameraJitterDeg, 0) +
                            " deg and " + number(kCameraJitterM * 1000.0, 0) +
                            " mm after the capture",
                        percent(jittered["E_r"], 2) + " / " + percent(jittered["success_rate"]),
                        randomPoses + ", the live table plane"});
    headline.push_back({"grasp success, judged teaching",
                        percent(grasp["teaching"]["judged"]["total"]["success_rate"]), trials});
    headline.push_back({"grasp success, centroid teaching",
                        percent(grasp["teaching"]["centroid"]["total"]["success_rate"]), trials});
    headline.push_back(
        {"live loop",
         number(run.fps, 1) + " frames/s, latency p50 " + number(run.latencyMsP50, 0) +
             " ms, locked on " + std::to_string(run.lockedWhileResting) + " of " +
             std::to_string(run.restingFrames) + " frames with the dot at rest",
         "simulation demo, " + std::to_string(sizes.runFrames) + " frames as fast as they come"});
    headline.push_back({"recording 640x480 at 30 Hz",
                        std::to_string(recorded.dropped) + " of " +
                            std::to_string(recorded.frames + recorded.dropped) + " dropped, " +
                            number(recorded.fps, 1) + " frames/s",
                        "simulation demo paced at sim.fps, the pipeline beside it"});

    std::string guidedSeeds;
    double guidedMean = 0.0;
    std::vector<Row> guidedRows;
    const std::string guidedBench = "random poses seed " + std::to_string(kPoseRandomSeed) + ", " +
                                    std::to_string(sizes.guidedRepeats) + " targets";
    for (const GuidedFigures& g : guided) {
        guidedSeeds += (guidedSeeds.empty() ? "" : ", ") + std::to_string(g.recordingSeed);
        guidedMean += g.guidedSuccess / double(guided.size());
        guidedRows.push_back(
            {kindName(kGuidedObject) + ", recording seed " + std::to_string(g.recordingSeed),
             g.complete ? "success " + percent(g.guidedSuccess) + " (turntable library " +
                              percent(turntableSuccess) + "), worst turn error " +
                              number(g.worstTurnErrorDeg, 1) + "\u00b0"
                        : "capture incomplete: recording ended before all views",
             "simulation, " + guidedBench});
    }
    headline.push_back(
        {"pose success, guided capture's library (" + kindName(kGuidedObject) + ")",
         percent(guidedMean) + " vs turntable library " + percent(turntableSuccess),
         "simulation, hand-turned recordings seed " + guidedSeeds + ", " + guidedBench});

    std::ostringstream md;
    md << "# Results\n\n"
       << "Written by `lasergrasp-cli report" << (options.quick ? " --quick" : "")
       << "`; do not edit by hand. Protocols and scoring: [benchmarks.md](benchmarks.md).\n\n"
       << options.stamp << "\n"
       << "## Headline (strict)\n\n"
       << "A failure a user would count is a failure here. Every figure comes from the "
          "simulation unless it says otherwise, on seeds not used while tuning.\n\n"
       << table(headline) << "\n"
       << "## Forgiving variants, for comparison\n\n"
       << table(
              {{"pose E_r_visible / success_rate_visible (unseen turns forgiven)",
                percent(paper["E_r_visible"], 2) + " / " + percent(paper["success_rate_visible"]),
                paperPoses},
               {"pose E_r_visible / success_rate_visible (unseen turns forgiven)",
                percent(random["E_r_visible"], 2) + " / " + percent(random["success_rate_visible"]),
                randomPoses},
               {"lock_accuracy_forgiven (both locks off counted right)",
                percent(det["lock_accuracy_forgiven"]), simDet}})
       << "\n## Detection path by stage (p50 / p95)\n\n";
    std::vector<Row> stages;
    for (const auto& [stage, t] : det["stages"].items()) {
        stages.push_back({stage, ms(t["ms_p50"]) + " / " + ms(t["ms_p95"]), simDet});
    }
    md << table(stages) << "\n## Grasp trials\n\n";
    std::vector<Row> graspRows;
    for (const auto& [teaching, t] : grasp["teaching"].items()) {
        for (const auto& [object, o] : t["objects"].items()) {
            graspRows.push_back({teaching + ": " + object,
                                 std::to_string(o["successes"].get<int>()) + " of " +
                                     std::to_string(o["trials"].get<int>()) + ", " +
                                     std::to_string(o["redraws"].get<int>()) + " redraws",
                                 trials});
        }
    }
    md << table(graspRows) << "\n"
       << "A redraw is a placement drawn again because the plan on the true pose was not "
          "feasible there (out of reach).\n"
       << "\n## Guided capture (simulated hand-turned recordings)\n\n"
       << "A library captured by turning the object by hand in front of the camera "
          "(`capture-templates --source`), against the turntable's library of the same object. "
          "An incomplete capture counts as 0 %. The turn error is a view's measured turn "
          "against the rest it was taken at.\n\n"
       << table(guidedRows);
    if (mosd) {
        md << "\n## Segmentation by mOSD category (development data)\n\n";
        std::vector<Row> categories;
        for (const auto& [name, c] : (*mosd)["categories"].items()) {
            categories.push_back({name,
                                  "mean IoU " + number(c["mean_iou"], 3) + " over " +
                                      std::to_string(c["objects"].get<int>()) + " objects",
                                  std::to_string(c["scenes"].get<int>()) + " scenes"});
        }
        md << table(categories);
    }
    return {md.str(), table(headline)};
}

}  // namespace lasergrasp::core
