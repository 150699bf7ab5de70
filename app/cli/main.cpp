// lasergrasp-cli: the headless tool. Thin: parse arguments, wire objects, print results.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "CliOutput.h"
#include "FreedMemory.h"
#include "SourceCommands.h"
#include "common/AtomicFile.h"
#include "common/Paths.h"
#include "eval/ArmBenchmark.h"
#include "eval/DetectionEvaluation.h"
#include "eval/GraspTrials.h"
#include "eval/HandTurnedRecording.h"
#include "eval/HeadlessRun.h"
#include "eval/LaserPhotoEvaluation.h"
#include "eval/LaserSpotFit.h"
#include "eval/LaserWeightFit.h"
#include "eval/ModelSearch.h"
#include "eval/PoseBenchmark.h"
#include "eval/RealLockEvaluation.h"
#include "eval/ResultsReport.h"
#include "eval/SafetyBench.h"
#include "eval/SegmentationEvaluation.h"
#include "lasergrasp/Version.h"
#include "params/InputLimitParameters.h"
#include "params/ParameterTable.h"
#include "pose/TemplateCapture.h"
#include "pose/TemplateLibrary.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "sim/SimulatedTurntable.h"
#include "vision/LaserDetector.h"
#include "vision/LearnedLaserDetector.h"

namespace core = lasergrasp::core;
namespace cli = lasergrasp::cli;
using cli::writeJson;

namespace {

/// Options shared by the commands that run the simulated world.
struct WorldOptions {
    std::string scene = "demo";
    std::string params;
    int seed = -1;
};

void addWorldOptions(CLI::App& cmd, WorldOptions& o) {
    cmd.add_option("--scene", o.scene, "Scene: 'demo' or a scene JSON file")->capture_default_str();
    cmd.add_option("--params", o.params, "Parameter JSON file (defaults when absent)");
    cmd.add_option("--seed", o.seed, "Seed of the simulation (overrides sim.seed)");
}

/// The parameters of --params and --seed, whose input limits are then in force.
core::ParameterSet loadParameters(const WorldOptions& o) {
    core::ParameterSet params =
        o.params.empty() ? core::ParameterSet() : core::ParameterSet::load(o.params);
    if (o.seed >= 0) params.set(core::param::sim_seed, o.seed);
    core::setInputLimits(core::inputLimitsFrom(params));
    return params;
}

core::Scene loadWorld(const WorldOptions& o) {
    core::SceneLoadResult loaded = core::loadSceneOrDemo(o.scene);
    if (!loaded.warning.empty()) std::cerr << "warning: " << loaded.warning << '\n';
    return std::move(loaded.scene);
}

/// Writes the colour image, the depth in millimetres (16-bit PNG, 0 = invalid) and the
/// ground-truth labels of simulated frame `index`.
int snapshotCommand(const WorldOptions& world, std::uint64_t index, const std::string& prefix) {
    const core::ParameterSet params = loadParameters(world);  // first: its limits apply
    core::SimulatedSource source(loadWorld(world), params, false);
    std::optional<core::SimulatedFrame> simulated;
    for (std::uint64_t i = 0; i <= index; ++i) simulated = source.grabWithTruth();
    if (!simulated) {
        throw std::runtime_error("the simulation produced no frame: " + source.lastError());
    }
    const core::Frame* frame = &simulated->frame;
    cv::Mat depthMm;
    cv::Mat valid = frame->depth == frame->depth;  // false for NaN
    frame->depth.convertTo(depthMm, CV_16UC1, 1000.0);
    depthMm.setTo(0, ~valid);
    const std::pair<std::string, cv::Mat> images[] = {
        {prefix + "color.png", frame->color},
        {prefix + "depth.png", depthMm},
        {prefix + "labels.png", simulated->truth.labels}};
    for (const auto& [path, image] : images) {
        if (image.empty()) continue;
        if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the file");
        std::cout << path << '\n';
    }
    return 0;
}

/// The detector configurations eval-detection compares; the first is the parameters' own
/// (the app's default when they are).
std::vector<core::DetectorVariant> detectionVariants(const core::ParameterSet& base,
                                                     const std::string& model) {
    std::vector<core::DetectorVariant> variants;
    const std::string own = base.get(core::param::vision_laser_detector);
    for (const std::string& detector :
         {own, std::string(own == "classic" ? "learned" : "classic")}) {
        core::ParameterSet p = base;
        p.set(core::param::vision_laser_detector, detector);
        variants.push_back({detector + "+depth", p});
        p.set(core::param::vision_laser_color, std::string("auto"));
        variants.push_back({detector + "-auto-colour+depth", p, false});
    }
    core::ParameterSet preprocessed = base;
    preprocessed.set(core::param::vision_laser_detector, std::string("classic"));
    preprocessed.set(core::param::vision_laser_input, std::string("preprocessed"));
    variants.push_back({"classic-on-preprocessed+depth", preprocessed});
    if (!model.empty()) {
        core::ParameterSet cnn = base;
        cnn.set(core::param::vision_laser_detector, std::string("classic"));
        cnn.set(core::param::vision_objects_source, std::string("cnn"));
        cnn.set(core::param::vision_cnn_enabled, true);
        cnn.set(core::param::vision_cnn_model_config, model);
        variants.push_back({"classic+cnn", cnn});
        cnn.set(core::param::vision_preprocess_median_enabled, false);
        cnn.set(core::param::vision_preprocess_saturation_enabled, false);
        variants.push_back({"classic+cnn-no-preprocess", cnn});
    }
    return variants;
}

int evalDetectionCommand(const WorldOptions& world, int frames, bool randomCamera,
                         const std::string& model, const std::string& missesDir,
                         const std::string& jsonPath) {
    const core::ParameterSet params = loadParameters(world);
    core::DetectionEvalOptions options;
    options.frames = frames;
    options.randomCamera = randomCamera;
    options.seed = static_cast<std::uint64_t>(params.get(core::param::sim_seed));
    options.variants = detectionVariants(params, model);
    options.defaultVariant = options.variants.front().name;
    options.missesDir = missesDir;
    writeJson(core::runDetectionEvaluation(loadWorld(world), params, options), jsonPath);
    return 0;
}

/// Fits the laser detector's score weights on simulated frames and writes the weights file.
int fitLaserWeightsCommand(const WorldOptions& world, const core::LaserFitOptions& options,
                           const std::string& checkedOn, const std::string& out) {
    const core::ParameterSet params = loadParameters(world);  // first: its limits apply
    const core::LaserFitResult fit = core::fitLaserWeights(loadWorld(world), params, options);
    writeJson(fit.toJson(checkedOn), out);
    for (const core::LaserCoreKind kind : core::kLaserCoreKinds) {
        std::cerr << core::laserCoreKindName(kind) << ": "
                  << (fit.wasKept(kind) ? "kept from " + fit.keptFrom
                                        : std::to_string(fit.of(kind).dots) + " dots, " +
                                              std::to_string(fit.of(kind).others) + " others")
                  << "\n";
    }
    return 0;
}

/// Fits the learned laser detector's classifier and writes it (fit-laser-model).
int fitLaserModelCommand(const WorldOptions& world, const core::LaserSpotFitOptions& options,
                         const std::string& checkedOn, const std::string& out) {
    const core::ParameterSet params = loadParameters(world);  // first: its limits apply
    const core::LaserSpotFitResult fit = core::fitLaserSpotModel(loadWorld(world), params, options);
    core::saveLaserSpotModel(*fit.model, out, fit.fitJson(), checkedOn);
    std::cerr << fit.dots << " dots, " << fit.others << " other spots; "
              << fit.dotsAboveHalf * 100.0 << " % of dots and " << fit.othersBelowHalf * 100.0
              << " % of others on their side of 0.5; " << fit.seconds << " s\n"
              << "wrote " << out << "\n";
    return 0;
}

/// Segmentation figures on mOSD scenes or on random simulated table-tops.
int evalSegmentationCommand(const WorldOptions& world, const std::string& mosdDir, int simScenes,
                            const std::string& imagesDir, const std::string& jsonPath) {
    const core::ParameterSet params = loadParameters(world);
    if (!mosdDir.empty()) {
        writeJson(
            core::runMosdSegmentationEvaluation(core::mosdScenePaths(mosdDir), params, imagesDir),
            jsonPath);
        return 0;
    }
    core::SimSegmentationOptions options;
    options.scenes = simScenes;
    options.imagesDir = imagesDir;
    options.seed = static_cast<std::uint64_t>(params.get(core::param::sim_seed));
    writeJson(core::runSimSegmentationEvaluation(options, params), jsonPath);
    return 0;
}

/// The lock on real mOSD frames with a painted dot (eval-lock).
int evalLockCommand(const WorldOptions& world, const std::string& mosdDir,
                    core::RealLockOptions options, const std::string& jsonPath) {
    const core::ParameterSet params = loadParameters(world);
    options.seed = static_cast<std::uint64_t>(params.get(core::param::sim_seed));
    writeJson(core::runRealLockEvaluation(core::mosdScenePaths(mosdDir), params, options),
              jsonPath);
    return 0;
}

/// The classical detector's best candidates with every feature it gates and scores.
nlohmann::json classicCandidatesJson(const core::LaserDetector& detector, int top) {
    nlohmann::json candidates = nlohmann::json::array();
    for (const auto& c : detector.lastCandidates()) {
        if (static_cast<int>(candidates.size()) >= top) break;
        candidates.push_back({{"centre", {c.centre.x, c.centre.y}},
                              {"color", core::laserColorName(c.color)},
                              {"rejection", c.rejection},
                              {"confidence", c.confidence},
                              {"core_level", c.coreLevel},
                              {"core_contrast", c.coreContrast},
                              {"core_radius_px", c.coreRadiusPx},
                              {"roundness", c.roundness},
                              {"halo_median", c.haloMedian},
                              {"halo_upper", c.haloUpper},
                              {"saturated_near", c.saturatedNear},
                              {"saturated_far", c.saturatedFar},
                              {"merged_core", c.mergedCore}});
    }
    return candidates;
}

/// The learned detector's best spots with the features its classifier weighs.
nlohmann::json learnedSpotsJson(const core::LearnedLaserDetector& detector, int top) {
    nlohmann::json spots = nlohmann::json::array();
    for (const core::LaserSpot& s : detector.lastSpots()) {
        if (static_cast<int>(spots.size()) >= top) break;
        nlohmann::json features = nlohmann::json::object();
        for (int i = 0; i < core::kLaserSpotFeatureCount; ++i) {
            features[core::laserSpotFeatureNames()[std::size_t(i)]] = s.features[std::size_t(i)];
        }
        spots.push_back({{"centre", {s.centre.x, s.centre.y}},
                         {"color", core::laserColorName(s.color)},
                         {"confidence", s.confidence},
                         {"from_added_light", s.fromAddedLight},
                         {"features", features}});
    }
    return spots;
}

/// Runs the laser detector vision.laser.detector names on one image file and reports its
/// decision and its best candidates with every feature, to see why a dot was missed or a glint
/// taken.
int detectLaserCommand(const std::string& imagePath, const std::string& paramsPath, int top,
                       const std::string& jsonPath) {
    const cv::Mat image = cv::imread(imagePath, cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error(imagePath + ": not a readable image");
    const core::ParameterSet params =
        paramsPath.empty() ? core::ParameterSet() : core::ParameterSet::load(paramsPath);
    const auto detector = core::makeLaserDetector(params);
    const core::LaserResult result = detector->detect(image);
    const auto* learned = dynamic_cast<const core::LearnedLaserDetector*>(detector.get());
    nlohmann::json report = {
        {"image", imagePath},
        {"detector", detector->name()},
        {"status", result.status},
        {"candidates_examined", result.candidates},
        {"candidates", learned ? learnedSpotsJson(*learned, top)
                               : classicCandidatesJson(
                                     dynamic_cast<const core::LaserDetector&>(*detector), top)}};
    if (result.laser) {
        const cv::Point2f centre = result.laser->centre();
        report["laser"] = {{"centre", {centre.x, centre.y}}, {"confidence", result.laser->score}};
    }
    writeJson(report.dump(2), jsonPath);
    return 0;
}

/// The laser detector, with the colour set and "auto", and the HSV baseline on the labelled
/// real photos and on dot-less real frames.
int evalLaserPhotosCommand(const std::string& labelsPath, const std::string& dataRoot,
                           const std::vector<std::string>& dotless, const std::string& paramsPath,
                           const std::string& jsonPath) {
    const core::ParameterSet params =
        paramsPath.empty() ? core::ParameterSet() : core::ParameterSet::load(paramsPath);
    const std::string root =
        dataRoot.empty() ? core::sharedDataRoot(core::repositoryRoot()) : dataRoot;
    const auto photos = core::readLaserPhotos(core::resolveResourcePath(labelsPath), root);
    core::LaserPhotoOptions options;
    options.dotlessSources = dotless;
    if (dotless.empty() && std::filesystem::is_directory(root + "/mosd/learn")) {
        options.dotlessSources.push_back("pcd:" + root + "/mosd/learn");
    }
    writeJson(core::evaluateLaserPhotos(photos, params, options).toJson(), jsonPath);
    return 0;
}

/// Comma-separated names through `parse`; throws CLI::ValidationError naming a bad one.
template <typename T, typename Parse>
std::vector<T> parseList(const std::string& list, const char* what, Parse parse) {
    std::vector<T> values;
    std::stringstream in(list);
    for (std::string name; std::getline(in, name, ',');) {
        const auto value = parse(name);
        if (!value) throw CLI::ValidationError(std::string(what) + " '" + name + "' is unknown");
        values.push_back(*value);
    }
    return values;
}

/// Options of bench-pose as given on the command line.
struct BenchPoseArgs {
    int k = 6;
    int repeats = 10;
    std::string poses = "paper";
    std::string objects;  ///< comma-separated kinds; empty: all eight
    std::string methods;  ///< comma-separated method names; empty: all
    std::string markdownPath;
    std::vector<std::string> libraries;
    std::vector<double> cameraJitter;  ///< DEG, MM; empty: the capture's camera
};

int benchPoseCommand(const WorldOptions& world, const BenchPoseArgs& args,
                     const std::string& jsonPath) {
    const core::ParameterSet params = loadParameters(world);
    core::PoseBenchOptions options;
    options.k = args.k;
    options.repeats = args.repeats;
    options.randomPoses = args.poses == "random";
    options.libraryDirs = args.libraries;
    if (!args.cameraJitter.empty()) {
        options.cameraJitterDeg = args.cameraJitter[0];
        options.cameraJitterM = args.cameraJitter[1] / 1000.0;
    }
    options.seed = static_cast<std::uint64_t>(params.get(core::param::sim_seed));
    if (!args.objects.empty())
        options.objects = parseList<core::ObjectKind>(args.objects, "object", core::kindFromName);
    if (!args.methods.empty())
        options.methods =
            parseList<core::PoseMethod>(args.methods, "method", core::poseMethodFromName);
    const core::PoseBenchReport report = core::runPoseBenchmark(options, params);
    writeJson(report.json, jsonPath);
    if (!args.markdownPath.empty()) {
        writeJson(report.markdown, args.markdownPath);
    } else {
        (jsonPath.empty() || jsonPath == "-" ? std::cerr : std::cout) << report.markdown;
    }
    return 0;
}

/// Options of grasp-trials as given on the command line.
struct GraspTrialArgs {
    int trials = 30;
    std::string objects;  ///< comma-separated kinds; empty: all eight
    double fps = 5.0;
    std::string teaching = "judged,centroid";  ///< the first is the headline
    std::string markdownPath;
};

/// "judged" or "centroid" (GraspTeaching).
std::optional<core::GraspTeaching> teachingFromName(const std::string& name) {
    for (const auto t : {core::GraspTeaching::Judged, core::GraspTeaching::Centroid}) {
        if (core::teachingName(t) == name) return t;
    }
    return std::nullopt;
}

int graspTrialsCommand(const WorldOptions& world, const GraspTrialArgs& args,
                       const std::string& jsonPath) {
    const core::ParameterSet params = loadParameters(world);
    core::GraspTrialOptions options;
    options.trials = args.trials;
    options.fps = args.fps;
    options.seed = static_cast<std::uint64_t>(params.get(core::param::sim_seed));
    if (!args.objects.empty())
        options.objects = parseList<core::ObjectKind>(args.objects, "object", core::kindFromName);
    options.teachings = parseList<core::GraspTeaching>(args.teaching, "teaching", teachingFromName);
    const core::GraspTrialReport report = core::runGraspTrials(options, params);
    writeJson(report.json, jsonPath);
    if (!args.markdownPath.empty()) {
        writeJson(report.markdown, args.markdownPath);
    } else {
        (jsonPath.empty() || jsonPath == "-" ? std::cerr : std::cout) << report.markdown;
    }
    std::cerr << "seconds per trial: " << report.secondsPerTrial << '\n';
    return 0;
}

/// The first line a shell command prints, or "" (the commit and the load for the report's
/// stamp; neither is worth a library).
std::string firstLineOf(const std::string& command) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe) return {};
    char line[256] = {};
    if (!std::fgets(line, sizeof line, pipe.get())) return {};
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return text;
}

/// Replaces what stands between the README's headline markers with `table`; false when the
/// file has no markers (it is then left alone).
bool updateReadmeHeadline(const std::string& readmePath, const std::string& table) {
    std::ifstream in(readmePath);
    if (!in) return false;
    std::stringstream text;
    text << in.rdbuf();
    const std::optional<std::string> readme = core::withHeadline(text.str(), table);
    if (!readme) return false;
    core::writeFileAtomically(readmePath, *readme);
    return true;
}

/// Runs every benchmark at one size and writes docs/results.md (and the README's headline).
int reportCommand(const WorldOptions& world, bool quick, const std::string& outPath,
                  const std::string& readmePath) {
    const core::ParameterSet params = loadParameters(world);
    const std::string root = core::repositoryRoot();
    const std::string loadBefore = firstLineOf("cat /proc/loadavg");
    core::ResultsReportOptions options;
    options.quick = quick;
    const std::string mosd = core::sharedDataRoot(root) + "/mosd/learn";
    if (std::filesystem::is_directory(mosd)) {
        options.mosdDir = mosd;
        options.mosdLabel = std::filesystem::relative(mosd, root).string();
    }
    const std::string photoLabels = root + "/resources/labels/laser-photos.csv";
    if (std::filesystem::is_directory(core::sharedDataRoot(root) + "/laser")) {
        options.laserPhotoLabels = photoLabels;
        options.sharedDataDir = core::sharedDataRoot(root);
    } else {
        std::cerr << "report: " << core::sharedDataRoot(root)
                  << "/laser not found: the real laser photos are left out\n";
    }
    std::ostringstream stamp;
    const std::string commit = firstLineOf("git -C '" + root + "' rev-parse --short HEAD");
    const bool dirty = !firstLineOf("git -C '" + root + "' status --porcelain").empty();
    stamp << "- commit: " << (commit.empty() ? "unknown" : commit)
          << (dirty ? " with uncommitted changes" : "") << "\n"
          << "- machine: " << std::thread::hardware_concurrency() << " cores, "
          << firstLineOf("uname -sr") << "\n"
          << "- date: " << firstLineOf("date -u +%Y-%m-%dT%H:%M:%SZ") << "\n"
          << "- load average before the run: " << loadBefore << "\n";
    options.stamp = stamp.str();
    if (options.mosdDir.empty()) {
        std::cerr << "report: " << mosd << " not found: the mOSD segmentation is left out\n";
    }
    core::ResultsReport report = core::runResultsReport(
        options, params, [](const std::string& what) { std::cerr << "report: " << what << "\n"; });
    report.markdown += "\nLoad average after the run: " + firstLineOf("cat /proc/loadavg") + "\n";
    core::writeFileAtomically(outPath, report.markdown);
    std::cout << "wrote " << outPath << '\n';
    if (!readmePath.empty()) {
        if (updateReadmeHeadline(readmePath, report.headline)) {
            std::cout << "updated the headline table of " << readmePath << '\n';
        } else {
            std::cerr << "report: " << readmePath << " has no headline markers; not updated\n";
        }
    }
    return 0;
}

/// Captures a template library of one object of the scene on the simulated turntable.
int captureTemplatesCommand(const WorldOptions& world, const std::string& kind, int k,
                            const std::string& outDir) {
    const core::ParameterSet params = loadParameters(world);
    const core::Scene scene = loadWorld(world);
    const auto wanted = core::kindFromName(kind);
    if (!wanted) throw std::runtime_error("'" + kind + "' is not an object kind");
    core::SimulatedTurntable turntable(scene, core::objectOfKind(scene, *wanted).id, params);
    const core::TemplateLibrary library =
        core::captureTemplates(turntable, kind, *wanted, k, params, [](int done, int total) {
            std::cerr << "captured view " << done << " of " << total << '\n';
            return true;
        });
    core::saveTemplateLibrary(library, outDir);
    std::cout << outDir << ": " << library.k << " views of " << kind << '\n';
    return 0;
}

/// Renders a simulated hand-turned capture of one object of the demo scene into a TUM folder.
int makeHandTurnedCommand(const WorldOptions& world, const std::string& kind, int k,
                          const std::string& outDir, const std::string& jsonPath) {
    const core::ParameterSet params = loadParameters(world);
    const auto wanted = core::kindFromName(kind);
    if (!wanted) throw std::runtime_error("'" + kind + "' is not an object kind");
    const int views = k > 0 ? k : params.get(core::param::pose_capture_k);
    const core::HandTurnedReport report = core::writeHandTurnedRecording(
        *wanted, views, std::uint64_t(params.get(core::param::sim_seed)), outDir, params);
    writeJson(report.toJson(), jsonPath);
    return 0;
}

/// Finds a model (PCD) among the objects of an organized scene (PCD) and reports the fit.
int findModelCommand(const std::string& modelPath, const std::string& scenePath,
                     const std::string& paramsPath, const std::string& jsonPath) {
    const core::ParameterSet params =
        paramsPath.empty() ? core::ParameterSet() : core::ParameterSet::load(paramsPath);
    const core::CloudXYZRGBConstPtr model = core::loadModelCloud(modelPath);
    const core::LabelledScene scene = core::loadMosdScene(scenePath);
    std::srand(1);  // PCL's sample consensus draws with rand(): a reproducible figure
    const core::ModelSearchResult found = core::findModelInScene(*model, scene.frame, params);
    nlohmann::json transform = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) transform.push_back(found.registration.transform(r, c));
    }
    const nlohmann::json report = {{"model", modelPath},
                                   {"scene", scenePath},
                                   {"model_points", found.modelPoints},
                                   {"clusters", found.clusters},
                                   {"found", found.cluster >= 0},
                                   {"cluster", found.cluster},
                                   {"best_cluster", found.bestCluster},
                                   {"inlier_ratios", found.inlierRatios},
                                   {"inlier_rmse_mm", found.registration.inlierRmseM * 1000.0},
                                   {"inlier_ratio", found.registration.inlierRatio},
                                   {"ms", found.ms},
                                   {"transform", transform},
                                   {"status", found.status}};
    writeJson(report.dump(2), jsonPath);
    return found.cluster >= 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    lasergrasp::app::keepFreedMemoryInProcess();
    CLI::App app{std::string("lasergrasp-cli ") + lasergrasp::kVersion + ": " +
                 lasergrasp::kDescription + " (headless tool)"};
    app.set_version_flag("--version", std::string("lasergrasp-cli ") + lasergrasp::kVersion);
    app.require_subcommand(1);

    WorldOptions world;
    cli::SourceArgs sourceArgs;
    std::uint64_t frames = 300;
    std::string jsonPath;
    CLI::App* run = app.add_subcommand(
        "run", "Run the source and the pipeline headless for N frames and report timings as JSON");
    addWorldOptions(*run, world);
    cli::addSourceOptions(*run, sourceArgs);
    run->add_option("--frames", frames, "Number of frames")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    run->add_option("--json", jsonPath, "Write the JSON report here ('-' or absent: stdout)");

    std::string recordDir;
    CLI::App* record = app.add_subcommand(
        "record", "Record a source into a TUM RGB-D folder with session.json and events.jsonl");
    addWorldOptions(*record, world);
    cli::addSourceOptions(*record, sourceArgs);
    record->add_option("--out", recordDir, "New or empty folder to record into")->required();
    record->add_option("--frames", frames, "Number of frames")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    record->add_option("--json", jsonPath, "Write the JSON report here ('-' or absent: stdout)");

    CLI::App* devices = app.add_subcommand("devices", "List the OpenNI2 cameras connected");
    devices->add_option("--json", jsonPath, "Write the list here ('-' or absent: stdout)");

    std::uint64_t snapshotIndex = 0;
    std::string prefix = "lasergrasp-";
    CLI::App* snapshot = app.add_subcommand(
        "snapshot", "Write one simulated frame as PNGs: colour, depth (mm, 16-bit), labels");
    addWorldOptions(*snapshot, world);
    snapshot->add_option("--frame", snapshotIndex, "Index of the frame")->capture_default_str();
    snapshot->add_option("--prefix", prefix, "Path prefix of the PNG files")->capture_default_str();

    int evalFrames = 1000;
    std::string model;
    CLI::App* evalDetection = app.add_subcommand(
        "eval-detection",
        "Laser detection and lock accuracy on labelled simulated frames with hard cases");
    addWorldOptions(*evalDetection, world);
    evalDetection->add_option("--frames", evalFrames, "Number of frames")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    evalDetection->add_option(
        "--model", model, "Also evaluate CNN object boxes from this model (.json, .cfg, .onnx)");
    bool randomCamera = false;
    evalDetection->add_flag("--random-camera", randomCamera,
                            "Draw the colour camera's effects (sim.camera.*) and the pointer's "
                            "power per episode");
    std::string missesDir;
    evalDetection
        ->add_option("--misses", missesDir,
                     "Save the frames where the default detector got the laser wrong here")
        ->check(CLI::ExistingDirectory);
    evalDetection->add_option("--json", jsonPath,
                              "Write the JSON report here ('-' or absent: stdout)");
    std::string labelsPath;
    cli::addSourceOptions(*evalDetection, sourceArgs);
    evalDetection
        ->add_option("--labels", labelsPath,
                     "labels.csv of the --source (frame,visible,x,y[,object]): score the laser "
                     "on that footage instead of the simulation")
        ->check(CLI::ExistingFile);

    std::string mosdDir;
    int simScenes = 0;
    CLI::App* evalSegmentation = app.add_subcommand(
        "eval-segmentation",
        "Table-top segmentation IoU and timing on mOSD scenes or simulated scenes (with Eq. (1))");
    evalSegmentation->add_option("--params", world.params, "Parameter JSON file");
    evalSegmentation->add_option("--seed", world.seed, "Seed of the simulated scenes");
    auto* mosd =
        evalSegmentation->add_option("--mosd", mosdDir, "Folder of mOSD scenes (*.pcd with labels)")
            ->check(CLI::ExistingDirectory);
    auto* sim =
        evalSegmentation->add_option("--sim", simScenes, "Number of random simulated scenes")
            ->check(CLI::PositiveNumber);
    mosd->excludes(sim);
    std::string imagesDir;
    evalSegmentation
        ->add_option("--images", imagesDir, "Draw each scene's clusters into a PNG in this folder")
        ->check(CLI::ExistingDirectory);
    evalSegmentation->add_option("--json", jsonPath,
                                 "Write the JSON report here ('-' or absent: stdout)");
    evalSegmentation->callback([&] {
        if (mosdDir.empty() && simScenes == 0) throw CLI::ValidationError("give --mosd or --sim");
    });

    std::string lockMosdDir;
    core::RealLockOptions lockOptions;
    CLI::App* evalLock = app.add_subcommand(
        "eval-lock",
        "The lock on real RGB-D frames: a dot painted on each labelled object of mOSD scenes");
    evalLock->add_option("--params", world.params, "Parameter JSON file");
    evalLock->add_option("--seed", world.seed, "Seed of the aimed pixels, tremor and noise");
    evalLock->add_option("--mosd", lockMosdDir, "Folder of mOSD scenes (*.pcd with labels)")
        ->required()
        ->check(CLI::ExistingDirectory);
    evalLock
        ->add_option("--frames-per-aim", lockOptions.framesPerAim,
                     "Frames at 30 Hz the dot rests on each object")
        ->capture_default_str()
        ->check(CLI::Range(1, 300));
    evalLock->add_flag("--random-camera", lockOptions.randomCamera,
                       "Draw each aim's camera and pointer as the detection benchmark does");
    evalLock->add_option("--json", jsonPath, "Write the JSON report here ('-' or absent: stdout)");

    std::vector<int> fitSeeds{1, 2, 3, 4, 5, 6, 7, 8};
    core::LaserFitOptions fitOptions;
    bool fitIdealCamera = false;
    std::string fitCheckedOn = "not checked yet", fitOut;
    CLI::App* fitWeights = app.add_subcommand(
        "fit-laser-weights",
        "Fit the laser detector's score weights on simulated frames (a weights JSON)");
    fitWeights->add_option("--scene", world.scene, "Scene: 'demo' or a scene JSON file");
    fitWeights->add_option("--params", world.params, "Parameter JSON file (the gates to fit for)");
    fitWeights->add_option("--seeds", fitSeeds, "Seeds of the detection benchmark to fit on")
        ->delimiter(',')
        ->capture_default_str();
    std::vector<int> fitIdealSeeds;
    fitWeights
        ->add_option("--ideal-seeds", fitIdealSeeds,
                     "Seeds whose frames are added with the parameters' camera")
        ->delimiter(',');
    fitWeights->add_option("--frames", fitOptions.framesPerSeed, "Frames per seed")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    fitWeights->add_flag("--ideal-camera", fitIdealCamera,
                         "Fit on the parameters' camera instead of one drawn per episode");
    fitWeights
        ->add_option("--false-dot-cost", fitOptions.falseDotCost,
                     "The other candidates together weigh this many times the dots (1: balanced)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    std::vector<std::string> fitKept;
    CLI::Option* keepFrom =
        fitWeights
            ->add_option("--keep-from", fitOptions.keptFrom, "The weights file --keep keeps from")
            ->check(CLI::ExistingFile);
    fitWeights
        ->add_option("--keep", fitKept,
                     "Kinds whose weights are kept from --keep-from, not fitted (plain, merged, "
                     "tinted)")
        ->delimiter(',')
        ->check(CLI::IsMember({"plain", "merged", "tinted"}))
        ->needs(keepFrom);
    fitWeights->add_option("--checked-on", fitCheckedOn, "Where the weights were checked (text)");

    std::vector<int> modelSeeds{1, 2, 3, 4, 5, 6, 7, 8};
    core::LaserSpotFitOptions modelOptions;
    std::string modelCheckedOn = "not checked yet", modelOut;
    CLI::App* fitModel = app.add_subcommand(
        "fit-laser-model",
        "Fit the learned laser detector's classifier on randomised simulated frames (a model "
        "JSON and its trees beside it)");
    fitModel->add_option("--scene", world.scene, "Scene: 'demo' or a scene JSON file");
    fitModel->add_option("--params", world.params, "Parameter JSON file (the seeds to examine)");
    fitModel->add_option("--seeds", modelSeeds, "Seeds of the detection benchmark to fit on")
        ->delimiter(',')
        ->capture_default_str();
    fitModel->add_option("--frames", modelOptions.framesPerSeed, "Frames per seed")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    fitModel
        ->add_option("--rounds", modelOptions.rounds,
                     "Fits, each after the first run with "
                     "the model before")
        ->capture_default_str()
        ->check(CLI::Range(1, 5));
    fitModel->add_option("--trees", modelOptions.trees, "Weak trees of the boosting")
        ->capture_default_str()
        ->check(CLI::Range(1, 5000));
    fitModel->add_option("--depth", modelOptions.depth, "Depth of each tree")
        ->capture_default_str()
        ->check(CLI::Range(1, 10));
    fitModel->add_option("--other-share", modelOptions.otherShare, "Share of the other spots kept")
        ->capture_default_str()
        ->check(CLI::Range(0.001, 1.0));
    fitModel
        ->add_option("--background", modelOptions.realBackgrounds,
                     "A real frame (organized PCD or image) to paint dots on; repeatable. Never "
                     "one a benchmark scores")
        ->check(CLI::ExistingFile);
    fitModel
        ->add_option("--background-episodes", modelOptions.backgroundEpisodes,
                     "Episodes per real frame")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000));
    fitModel->add_option("--checked-on", modelCheckedOn, "Where the model was checked (text)");
    fitModel->add_option("--out", modelOut, "The model JSON to write")->required();
    fitWeights->add_option("--out", fitOut, "The weights file to write")->required();

    std::string photoLabels = "resources/labels/laser-photos.csv", photoData;
    std::vector<std::string> dotlessSources;
    CLI::App* evalPhotos = app.add_subcommand(
        "eval-laser-photos",
        "Laser detection on labelled real photos and dot-less real frames, beside an HSV "
        "threshold baseline");
    evalPhotos->add_option("--labels", photoLabels, "Photo labels (file,color,scale,kind,x,y)")
        ->capture_default_str();
    evalPhotos->add_option("--data", photoData,
                           "Folder the labels' paths start from (default: ../shared/data)");
    evalPhotos->add_option(
        "--dotless", dotlessSources,
        "Sources without a laser, e.g. pcd:DIR (default: the mOSD learn scenes)");
    evalPhotos->add_option("--params", world.params, "Parameter JSON file (defaults when absent)");
    evalPhotos->add_option("--json", jsonPath,
                           "Write the JSON report here ('-' or absent: stdout)");

    std::string imagePath;
    int top = 5;
    CLI::App* detectLaser = app.add_subcommand(
        "detect-laser", "Run the laser detector on an image file and explain its decision");
    detectLaser->add_option("--image", imagePath, "Colour image (PNG, JPEG)")
        ->check(CLI::ExistingFile);
    cli::addSourceOptions(*detectLaser, sourceArgs);
    detectLaser->callback([&] {
        if (imagePath.empty() == sourceArgs.uri.empty())
            throw CLI::ValidationError("give --image or --source (one of them)");
    });
    detectLaser->add_option("--params", world.params, "Parameter JSON file (defaults when absent)");
    detectLaser->add_option("--top", top, "Candidates to list")->capture_default_str();
    detectLaser->add_option("--json", jsonPath,
                            "Write the JSON report here ('-' or absent: stdout)");

    BenchPoseArgs benchArgs;
    CLI::App* benchPose = app.add_subcommand(
        "bench-pose",
        "Pose accuracy and speed of every method on simulated template libraries "
        "(the paper's Tables 1 and 2)");
    benchPose->add_option("--params", world.params, "Parameter JSON file");
    benchPose->add_option("--seed", world.seed, "Seed of the sensor noise and the random poses");
    benchPose->add_option("--templates", benchArgs.k, "Templates per library (k)")
        ->capture_default_str()
        ->check(CLI::Range(1, 72));
    benchPose->add_option("--repeats", benchArgs.repeats, "Targets per object")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    benchPose->add_option("--poses", benchArgs.poses, "paper: z 45 deg, P (10, 10, 0) mm; random")
        ->capture_default_str()
        ->check(CLI::IsMember({"paper", "random"}));
    benchPose->add_option("--objects", benchArgs.objects, "Comma-separated kinds (default: all)");
    benchPose->add_option("--library", benchArgs.libraries,
                          "A library to use for its kind instead of a turntable capture (e.g. a "
                          "guided capture's; repeatable)");
    benchPose->add_option("--methods", benchArgs.methods, "Comma-separated methods (default: all)");
    benchPose
        ->add_option("--camera-jitter", benchArgs.cameraJitter,
                     "DEG,MM: move each target's camera after the capture, turned by DEG about a "
                     "random axis through the object and shifted by MM (a wheelchair's camera "
                     "between sessions)")
        ->delimiter(',')
        ->expected(2)
        ->check(CLI::Range(0.0, 500.0));
    benchPose->add_option("--json", jsonPath, "Write the JSON report here ('-' or absent: stdout)");
    benchPose->add_option("--markdown", benchArgs.markdownPath, "Write the tables here");

    GraspTrialArgs trialArgs;
    CLI::App* graspTrials = app.add_subcommand(
        "grasp-trials",
        "Simulated grasps through the whole pipeline, laser to lift (the paper's Table 3)");
    graspTrials->add_option("--params", world.params, "Parameter JSON file");
    graspTrials->add_option("--seed", world.seed, "Seed of the placements and the sensor noise");
    graspTrials->add_option("--trials", trialArgs.trials, "Trials per object")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    graspTrials->add_option("--objects", trialArgs.objects, "Comma-separated kinds (default: all)");
    graspTrials
        ->add_option("--teaching", trialArgs.teaching,
                     "Comma-separated teaching modes, the first the headline: judged (the "
                     "simulated judgement picks the grasp), centroid (a fixed rule)")
        ->capture_default_str();
    graspTrials->add_option("--fps", trialArgs.fps, "Camera rate during the trials (sim.fps)")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 120.0));
    graspTrials->add_option("--json", jsonPath,
                            "Write the JSON report here ('-' or absent: stdout)");
    graspTrials->add_option("--markdown", trialArgs.markdownPath, "Write the table here");

    bool reportQuick = false;
    std::string reportOut = "docs/results.md";
    std::string reportReadme;
    CLI::App* report = app.add_subcommand(
        "report", "Run every benchmark and write docs/results.md and the README's headline table");
    report->add_option("--params", world.params, "Parameter JSON file");
    report->add_flag("--quick", reportQuick, "A few minutes instead of the full size");
    report->add_option("--out", reportOut, "The results page to write")->capture_default_str();
    report
        ->add_option(
            "--readme", reportReadme,
            "A page with headline:begin/end markers to receive the headline table (default: none)")
        ->capture_default_str();

    std::string captureKind;
    int captureK = 0;
    std::string libraryDir;
    std::vector<int> captureAt;
    CLI::App* captureTemplates = app.add_subcommand(
        "capture-templates",
        "Capture a template library of one object: on the simulated turntable, or with --source "
        "guided while a caregiver turns it by hand");
    addWorldOptions(*captureTemplates, world);
    cli::addSourceOptions(*captureTemplates, sourceArgs);
    captureTemplates->add_option("--object", captureKind, "Kind of the object")->required();
    captureTemplates->add_option("--templates", captureK, "Views (default: pose.capture.k)");
    captureTemplates->add_option("--out", libraryDir, "Library folder to write")->required();
    captureTemplates
        ->add_option("--at", captureAt,
                     "With --source: a pixel X,Y on the object (default: the largest object)")
        ->delimiter(',');
    captureTemplates->add_option("--json", jsonPath, "With --source: write the turns taken here");

    std::string handTurnedDir;
    CLI::App* makeHandTurned = app.add_subcommand(
        "make-hand-turned",
        "Render a simulated recording of a caregiver turning an object by hand (TUM folder)");
    addWorldOptions(*makeHandTurned, world);
    makeHandTurned->add_option("--object", captureKind, "Kind of the demo scene's object")
        ->required();
    makeHandTurned->add_option("--templates", captureK,
                               "Views turned through (default: pose.capture.k)");
    makeHandTurned->add_option("--out", handTurnedDir, "New or empty folder")->required();
    makeHandTurned->add_option("--json", jsonPath, "Write the report here ('-' or absent: stdout)");

    std::string modelPath, scenePath;
    CLI::App* findModel = app.add_subcommand(
        "find-model", "Find a model cloud among the objects of a real organized scene (PCD)");
    findModel->add_option("--model", modelPath, "Model PCD (x, y, z)")->required();
    findModel->add_option("--scene", scenePath, "Organized scene PCD (x, y, z, rgb)")->required();
    findModel->add_option("--params", world.params, "Parameter JSON file");
    findModel->add_option("--json", jsonPath, "Write the JSON report here ('-' or absent: stdout)");

    int armPoses = 1000;
    CLI::App* benchArm = app.add_subcommand(
        "bench-arm", "Jaco FK/IK round trip and timing over random joints within the limits");
    benchArm->add_option("--poses", armPoses, "Random joint vectors")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    benchArm->add_option("--seed", world.seed, "Seed of the joint vectors (default 1)");
    benchArm->add_option("--json", jsonPath, "Write the JSON report here ('-' or absent: stdout)");

    core::SafetyBenchOptions safety;
    CLI::App* safetyBench = app.add_subcommand(
        "safety-bench",
        "E-stop latency during a long stage, watchdog halt times, and commands sent outside the "
        "arm's envelope over a random session (about 3 minutes)");
    safetyBench->add_option("--estops", safety.estopTries, "E-stops, each during a long stage")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    safetyBench->add_option("--watchdog-trips", safety.watchdogTries, "Trips of each watchdog")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    safetyBench->add_option("--commands", safety.sessionCommands, "Commands of the random session")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    safetyBench->add_option("--params", world.params, "Parameter JSON file");
    safetyBench->add_option("--seed", world.seed, "Seed of the session (default 1)");
    safetyBench->add_option("--json", jsonPath,
                            "Write the JSON report here ('-' or absent: stdout)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        const std::string simulated = "sim:" + world.scene;
        if (run->parsed() || record->parsed()) {
            if (sourceArgs.uri.empty()) sourceArgs.uri = simulated;
        }
        if (run->parsed())
            return cli::runOnSource(sourceArgs, loadParameters(world), frames, jsonPath);
        if (record->parsed()) {
            return cli::recordCommand(sourceArgs, loadParameters(world), recordDir, frames,
                                      jsonPath);
        }
        if (devices->parsed()) return cli::devicesCommand(jsonPath);
        if (evalDetection->parsed() && !sourceArgs.uri.empty()) {
            if (labelsPath.empty()) throw std::runtime_error("--source needs --labels");
            return cli::evalFootageCommand(sourceArgs, loadParameters(world), labelsPath, jsonPath);
        }
        if (detectLaser->parsed() && !sourceArgs.uri.empty())
            return cli::detectLaserOnSource(sourceArgs, loadParameters(world), jsonPath);
        if (snapshot->parsed()) return snapshotCommand(world, snapshotIndex, prefix);
        if (evalDetection->parsed())
            return evalDetectionCommand(world, evalFrames, randomCamera, model, missesDir,
                                        jsonPath);
        if (evalSegmentation->parsed())
            return evalSegmentationCommand(world, mosdDir, simScenes, imagesDir, jsonPath);
        if (evalLock->parsed()) return evalLockCommand(world, lockMosdDir, lockOptions, jsonPath);
        if (benchPose->parsed()) return benchPoseCommand(world, benchArgs, jsonPath);
        if (graspTrials->parsed()) return graspTrialsCommand(world, trialArgs, jsonPath);
        if (report->parsed()) return reportCommand(world, reportQuick, reportOut, reportReadme);
        if (safetyBench->parsed()) {
            safety.params = loadParameters(world);
            safety.seed = std::uint64_t(std::max(world.seed, 1));
            writeJson(core::runSafetyBench(safety), jsonPath);
            return 0;
        }
        if (benchArm->parsed()) {
            writeJson(core::runArmBenchmark(armPoses, std::uint64_t(std::max(world.seed, 1))),
                      jsonPath);
            return 0;
        }
        if (findModel->parsed())
            return findModelCommand(modelPath, scenePath, world.params, jsonPath);
        if (captureTemplates->parsed() && !sourceArgs.uri.empty())
            return cli::guidedCaptureCommand(sourceArgs, loadParameters(world), captureKind,
                                             captureK, captureAt, libraryDir, jsonPath);
        if (captureTemplates->parsed())
            return captureTemplatesCommand(world, captureKind, captureK, libraryDir);
        if (makeHandTurned->parsed())
            return makeHandTurnedCommand(world, captureKind, captureK, handTurnedDir, jsonPath);
        if (detectLaser->parsed())
            return detectLaserCommand(imagePath, world.params, top, jsonPath);
        if (fitModel->parsed()) {
            modelOptions.seeds.assign(modelSeeds.begin(), modelSeeds.end());
            return fitLaserModelCommand(world, modelOptions, modelCheckedOn, modelOut);
        }
        if (fitWeights->parsed()) {
            fitOptions.seeds.assign(fitSeeds.begin(), fitSeeds.end());
            fitOptions.idealSeeds.assign(fitIdealSeeds.begin(), fitIdealSeeds.end());
            fitOptions.randomCamera = !fitIdealCamera;
            for (const std::string& kind : fitKept) {
                fitOptions.kept.push_back(*core::laserCoreKindNamed(kind));
            }
            return fitLaserWeightsCommand(world, fitOptions, fitCheckedOn, fitOut);
        }
        if (evalPhotos->parsed()) {
            return evalLaserPhotosCommand(photoLabels, photoData, dotlessSources, world.params,
                                          jsonPath);
        }
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
