#include "eval/DetectionEvaluation.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/Percentiles.h"
#include "runtime/Pipeline.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

namespace {

/// The stated proportions of the hard cases (glossy highlights, the red toy, hand tremor and
/// camera noise are in every frame of the demo scene).
struct CaseShare {
    LaserCase laserCase;
    double share;
};
constexpr CaseShare kCaseShares[] = {{LaserCase::ObjectInterior, 0.45},
                                     {LaserCase::ObjectEdge, 0.15},
                                     {LaserCase::Table, 0.15},
                                     {LaserCase::Absent, 0.10},
                                     {LaserCase::Sweep, 0.15}};

LaserCase drawCase(cv::RNG& rng) {
    double u = rng.uniform(0.0, 1.0);
    for (const auto& c : kCaseShares) {
        if ((u -= c.share) < 0) return c.laserCase;
    }
    return LaserCase::Sweep;
}

/// Pixels to aim at, taken from the ground-truth labels of a reference frame.
struct AimTargets {
    std::vector<int> objectIds;
    std::map<int, std::vector<cv::Point>> interior;
    std::map<int, std::vector<cv::Point>> edge;
    std::vector<cv::Point> table;
};

std::vector<cv::Point> nonZero(const cv::Mat& mask) {
    std::vector<cv::Point> points;
    if (cv::countNonZero(mask) > 0) cv::findNonZero(mask, points);
    return points;
}

AimTargets aimTargets(const SimulatedFrame& reference) {
    AimTargets t;
    const cv::Mat& labels = reference.truth.labels;
    for (const auto& object : reference.truth.objects) {
        const cv::Mat mask = labels == object.id;
        auto interior = interiorPixels(reference.truth, object.id);
        if (interior.empty()) continue;
        t.objectIds.push_back(object.id);
        t.interior[object.id] = std::move(interior);
        cv::Mat thin;
        cv::erode(mask, thin, cv::Mat());
        t.edge[object.id] = nonZero(mask & ~thin);
    }
    cv::Mat nearObjects;
    cv::dilate(labels > 0, nearObjects, cv::getStructuringElement(cv::MORPH_RECT, {31, 31}));
    const cv::Mat validDepth = reference.frame.depth == reference.frame.depth;  // false for NaN
    t.table = nonZero(~nearObjects & validDepth);
    return t;
}

template <typename T>
const T& pick(const std::vector<T>& v, cv::RNG& rng) {
    return v[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(v.size())))];
}

/// Points the simulated user's laser for one episode of the given case.
void startEpisode(LaserCase c, const AimTargets& targets, const ParameterSet& simParams,
                  SimulatedSource& source, cv::RNG& rng) {
    ParameterSet params = simParams;
    params.set(param::sim_laser_enabled, c != LaserCase::Absent);
    source.setParameters(params);
    switch (c) {
        case LaserCase::ObjectInterior:
            source.aimLaserAt(pick(targets.interior.at(pick(targets.objectIds, rng)), rng));
            break;
        case LaserCase::ObjectEdge:
            source.aimLaserAt(pick(targets.edge.at(pick(targets.objectIds, rng)), rng));
            break;
        case LaserCase::Table:
            source.aimLaserAt(pick(targets.table, rng));
            break;
        case LaserCase::Absent:
        case LaserCase::Sweep:
            source.followScript();
            break;
    }
}

/// The object id whose ground-truth box best overlaps `box` (0 when none overlaps enough).
int matchObject(const cv::Rect2f& box, const GroundTruth& truth) {
    int best = 0;
    double bestIou = 0.3;
    for (const auto& o : truth.objects) {
        const cv::Rect2f r(o.box);
        const double inter = (r & box).area();
        const double iou = inter / (r.area() + box.area() - inter);
        if (iou >= bestIou) {
            bestIou = iou;
            best = o.id;
        }
    }
    return best;
}

/// Whether the camera can see the dot at all: in the image and not drowned in a clipped
/// highlight (see DetectionEvalOptions::minObservableLevels).
/// Detections as a perfect detector would report them, for the ideal lock: every object's true
/// box, and the dot wherever the camera can see it.
Detections truthDetections(const GroundTruth& truth, double minObservableLevels) {
    Detections d;
    for (const auto& o : truth.objects) {
        if (o.box.empty()) continue;
        Detection object;
        object.box = cv::Rect2f(o.box);
        object.kind = o.kind;
        object.score = 1.0f;
        d.objects.push_back(object);
    }
    if (laserObservable(truth.laser, minObservableLevels)) {
        Detection laser;
        laser.laser = true;
        laser.box = {truth.laser.pixel.x - 3.0f, truth.laser.pixel.y - 3.0f, 6.0f, 6.0f};
        d.laser = laser;
    }
    return d;
}

/// The stages of the detection path: pre-processing, the laser, the object boxes (the CNN when
/// it ran, else the depth proposals, which need the segmentation) and the lock.
std::map<std::string, double> detectionStageMs(const FrameResult& r) {
    std::map<std::string, double> ms;
    for (const auto& t : r.timings) ms[t.stage] = t.ms;
    std::map<std::string, double> path;
    for (const char* stage : {"preprocess", "laser", "lock"}) path[stage] = ms[stage];
    if (ms.count("objects (cnn)")) {
        path["objects (cnn)"] = ms["objects (cnn)"];
    } else {
        path["proposals"] = ms["segmentation"];
    }
    return path;
}

bool laserCorrect(const FrameResult& r, const GroundTruth& truth, double hitRadius) {
    if (!r.detections.laser || !truth.laser.visible) return false;
    return cv::norm(r.detections.laser->centre() - truth.laser.pixel) <= hitRadius;
}

/// Writes a frame whose laser was missed or misplaced (the raw colour image) and appends a line
/// with the truth and the detection to misses.jsonl beside it, so that a failure can be replayed.
void saveMiss(const std::string& dir, int index, const std::string& caseName, const FrameResult& r,
              const GroundTruth& truth) {
    const std::string image = std::to_string(index) + "-" + caseName + ".png";
    if (!cv::imwrite(dir + "/" + image, r.frame->color)) {
        throw std::runtime_error(dir + "/" + image + ": cannot write the file");
    }
    nlohmann::json line = {{"image", image}, {"case", caseName}, {"status", r.status}};
    if (truth.laser.visible) line["truth"] = {truth.laser.pixel.x, truth.laser.pixel.y};
    if (const auto& laser = r.detections.laser) {
        line["detected"] = {laser->centre().x, laser->centre().y};
    }
    std::ofstream log(dir + "/misses.jsonl", std::ios::app);
    log << line.dump() << '\n';
    if (!log) throw std::runtime_error(dir + "/misses.jsonl: cannot write the file");
}

/// Ends the dot's stay on an object: counts it when the ideal lock locked during it.
void closeArrival(DetectorScore& s) {
    const LockArrival& a = s.arrival;
    if (a.objectId != 0 && a.idealLocked) {
        ++s.arrivals;
        if (a.lockedAfterS) {
            s.timeToLockMs.push_back(1000.0 * *a.lockedAfterS);
        } else {
            ++s.arrivalsMissed;
        }
    }
    s.arrival = LockArrival{};
}

/// Follows the dot's stays on objects (a frame without the dot on the object ends a stay).
void trackArrival(DetectorScore& s, double timeS, int predicted, int idealId, int dotOn) {
    if (dotOn != s.arrival.objectId) {
        closeArrival(s);
        s.arrival.objectId = dotOn;
        s.arrival.startS = timeS;
    }
    LockArrival& a = s.arrival;
    if (a.objectId == 0) return;
    a.idealLocked = a.idealLocked || idealId == a.objectId;
    if (!a.lockedAfterS && predicted == a.objectId) a.lockedAfterS = timeS - a.startS;
}

/// Adds one frame; `correct` says whether its laser detection is the true dot (laserCorrect()).
void score(DetectorScore& s, const FrameResult& r, const GroundTruth& truth, int idealId,
           const std::string& caseName, bool correct, double minObservableLevels) {
    ++s.frames;
    const auto& laser = r.detections.laser;
    const bool visible = laserObservable(truth.laser, minObservableLevels);
    const bool drowned = truth.laser.visible && !visible;
    s.drownedLaserFrames += drowned ? 1 : 0;
    if (laser) {
        ++s.laserDetections;
        if (correct) {
            ++s.laserCorrect;
            s.laserPxErrors.push_back(cv::norm(laser->centre() - truth.laser.pixel));
        }
    }
    if (visible) {
        ++s.visibleLaserFrames;
        s.laserFoundVisible += correct ? 1 : 0;
        auto& [found, total] = s.laserRecallByCase[caseName];
        found += correct ? 1 : 0;
        ++total;
    }
    const int predicted = lockedId(r.lock, truth);
    const int dotOn = visible ? truth.laser.hitObjectId : 0;
    for (LockCounts* c : {&s.lock, &s.lockByCase[caseName]}) {
        countLock(*c, predicted, idealId, dotOn);
    }
    trackArrival(s, r.frame->timestampS, predicted, idealId, dotOn);
    double pathMs = 0.0;
    for (const auto& [stage, ms] : detectionStageMs(r)) {
        s.stageMs[stage].push_back(ms);
        pathMs += ms;
    }
    s.msPerFrame.push_back(pathMs);
}

double ratio(int a, int b) {
    return b > 0 ? double(a) / b : 0.0;
}

nlohmann::json orNull(const std::vector<double>& values, double p) {
    return values.empty() ? nlohmann::json(nullptr) : nlohmann::json(percentile(values, p));
}

nlohmann::json toJson(const DetectorScore& s) {
    nlohmann::json byCase = nlohmann::json::object();
    for (const auto& [name, counts] : s.lockByCase) {
        const auto laser = s.laserRecallByCase.count(name) ? s.laserRecallByCase.at(name)
                                                           : std::pair<int, int>{0, 0};
        byCase[name] = lockJson(counts);
        byCase[name]["frames"] = counts.frames;
        byCase[name]["laser_visible_frames"] = laser.second;
        byCase[name]["laser_recall"] = ratio(laser.first, laser.second);
    }
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [stage, ms] : s.stageMs) {
        stages[stage] = {{"ms_p50", percentile(ms, 50)}, {"ms_p95", percentile(ms, 95)}};
    }
    nlohmann::json out = lockJson(s.lock);
    out.update({{"frames", s.frames},
                {"laser_visible_frames", s.visibleLaserFrames},
                {"laser_drowned_frames", s.drownedLaserFrames},
                {"laser_detections", s.laserDetections},
                {"laser_recall", ratio(s.laserFoundVisible, s.visibleLaserFrames)},
                {"laser_precision", ratio(s.laserCorrect, s.laserDetections)},
                {"laser_px_error_p50", orNull(s.laserPxErrors, 50)},
                {"time_to_lock_ms_p50", orNull(s.timeToLockMs, 50)},
                {"time_to_lock_ms_p95", orNull(s.timeToLockMs, 95)},
                {"lock_arrivals", s.arrivals},
                {"lock_arrivals_missed", s.arrivalsMissed},
                {"ms_per_frame_p50", percentile(s.msPerFrame, 50)},
                {"ms_per_frame_p95", percentile(s.msPerFrame, 95)},
                {"stages", stages},
                {"cases", byCase}});
    return out;
}

/// Sets the pipeline's laser colour to the pointer's when it differs (a new detector: the user
/// switching the colour in the GUI does the same).
void followPointerColor(Pipeline& pipeline, ParameterSet& params, const std::string& color) {
    if (params.get(param::vision_laser_color) == color) return;
    params.set(param::vision_laser_color, color);
    pipeline.setParameters(params);
}

}  // namespace

void randomiseCamera(ParameterSet& params, cv::RNG& rng) {
    params.set(param::sim_camera_bayer, rng.uniform(0.0, 1.0) < 0.5);
    params.set(param::sim_camera_chroma_420, rng.uniform(0.0, 1.0) < 0.5);
    params.set(param::sim_camera_jpeg_quality,
               rng.uniform(0.0, 1.0) < 0.3 ? 0 : rng.uniform(60, 96));
    params.set(param::sim_camera_auto_exposure, rng.uniform(0.0, 1.0) < 0.5);
    params.set(param::sim_camera_flicker_amplitude,
               rng.uniform(0.0, 1.0) < 0.5 ? 0.0 : rng.uniform(0.05, 0.25));
    params.set(param::sim_camera_shot_noise, rng.uniform(0.0, 1.5));
    params.set(param::sim_camera_exposure_ms,
               rng.uniform(0.0, 1.0) < 0.5 ? 0.0 : rng.uniform(5.0, 33.0));
    params.set(param::sim_laser_power, rng.uniform(0.5, 3.0));
    // A green pointer in one episode of three; from a fine spot (the real photos' dots, shrunk
    // to this camera, have a core of about 1 px) to the default 1.5 mm, log-uniformly.
    params.set(param::sim_laser_color,
               std::string(rng.uniform(0.0, 1.0) < 1.0 / 3.0 ? "green" : "red"));
    params.set(param::sim_laser_spot_radius_mm,
               std::exp(rng.uniform(std::log(0.4), std::log(1.5))));
    // The halo and its tint as the real photos show them (docs/benchmarks.md): from the faint
    // pink ring on a white surface to the simulation's bright red one, log-uniformly.
    params.set(param::sim_laser_halo_gain, 0.85 * std::exp(rng.uniform(std::log(0.1), 0.0)));
    params.set(param::sim_laser_cross_talk, std::exp(rng.uniform(0.0, std::log(5.0))));
}

LockCounts& LockCounts::operator+=(const LockCounts& o) {
    frames += o.frames;
    locked += o.locked;
    lockedRight += o.lockedRight;
    idealOn += o.idealOn;
    idealOnSame += o.idealOnSame;
    idealOff += o.idealOff;
    lockedWhileIdealOff += o.lockedWhileIdealOff;
    agreeForgiven += o.agreeForgiven;
    return *this;
}

int lockedId(const LockState& lock, const GroundTruth& truth) {
    return lock.locked && lock.target ? matchObject(lock.target->box, truth) : 0;
}

void countLock(LockCounts& c, int predicted, int idealId, int dotOn) {
    ++c.frames;
    if (predicted != 0) {
        ++c.locked;
        c.lockedRight += predicted == idealId || predicted == dotOn ? 1 : 0;
    }
    if (idealId != 0) {
        ++c.idealOn;
        c.idealOnSame += predicted == idealId ? 1 : 0;
    } else {
        ++c.idealOff;
        c.lockedWhileIdealOff += predicted != 0 ? 1 : 0;
    }
    c.agreeForgiven += predicted == idealId ? 1 : 0;
}

nlohmann::json lockJson(const LockCounts& c) {
    return {{"lock_precision", ratio(c.lockedRight, c.locked)},
            {"lock_recall", ratio(c.idealOnSame, c.idealOn)},
            {"false_lock_rate", ratio(c.lockedWhileIdealOff, c.idealOff)},
            {"locked_frames", c.locked},
            {"ideal_locked_frames", c.idealOn},
            {"ideal_unlocked_frames", c.idealOff},
            {"lock_accuracy_forgiven", ratio(c.agreeForgiven, c.frames)}};
}

std::string laserCaseName(LaserCase c) {
    switch (c) {
        case LaserCase::ObjectInterior:
            return "object_interior";
        case LaserCase::ObjectEdge:
            return "object_edge";
        case LaserCase::Table:
            return "table";
        case LaserCase::Absent:
            return "absent";
        case LaserCase::Sweep:
            return "sweep";
    }
    return "?";
}

bool laserObservable(const LaserTruth& laser, double minObservableLevels) {
    return laser.visible && laser.addedLevels >= minObservableLevels;
}

void forEachEvaluationFrame(const Scene& scene, const ParameterSet& simParams,
                            const DetectionEvalOptions& options,
                            const std::function<void(const EvaluationFrame&)>& visit) {
    ParameterSet params = simParams;
    params.set(param::sim_seed, static_cast<int>(options.seed % 1000000000));
    SimulatedSource source(scene, params, false);
    source.setParameters(params);
    const auto reference = source.grabWithTruth();
    if (!reference) throw std::runtime_error("the simulation gave no frame");
    const AimTargets targets = aimTargets(*reference);
    if (targets.objectIds.empty() || targets.table.empty()) {
        throw std::runtime_error("the scene shows no object or no free table to aim at");
    }
    cv::RNG rng(options.seed * 7919 + 17);
    // Apart from the cases' draws, so that a random camera sees the same cases.
    cv::RNG cameraRng(options.seed * 104729 + 5);
    LaserCase current = LaserCase::Sweep;
    std::string pointerColor = params.get(param::sim_laser_color);
    for (int i = 0; i < options.frames; ++i) {
        if (i % options.episodeFrames == 0) {
            current = drawCase(rng);
            ParameterSet episode = params;
            if (options.randomCamera) randomiseCamera(episode, cameraRng);
            pointerColor = episode.get(param::sim_laser_color);
            startEpisode(current, targets, episode, source, rng);
        }
        const auto simulated = source.grabWithTruth();
        if (!simulated) throw std::runtime_error("the simulation stopped");
        visit(EvaluationFrame{i, current, *simulated, pointerColor});
    }
}

std::string runDetectionEvaluation(const Scene& scene, const ParameterSet& simParams,
                                   const DetectionEvalOptions& options) {
    std::vector<std::unique_ptr<Pipeline>> pipelines;
    std::vector<ParameterSet> variantParams;
    std::vector<DetectorScore> scores(options.variants.size());
    for (const auto& v : options.variants) {
        pipelines.push_back(std::make_unique<Pipeline>(v.params));
        variantParams.push_back(v.params);
    }
    LockTracker ideal(simParams);
    std::map<std::string, int> caseFrames;
    forEachEvaluationFrame(scene, simParams, options, [&](const EvaluationFrame& f) {
        const int i = f.index;
        const FramePtr shared = std::make_shared<const Frame>(f.simulated.frame);
        const GroundTruth& truth = f.simulated.truth;
        const int idealId =
            lockedId(ideal.update(truthDetections(truth, options.minObservableLevels)), truth);
        const std::string caseName = laserCaseName(f.laserCase);
        ++caseFrames[caseName];
        for (std::size_t v = 0; v < pipelines.size(); ++v) {
            if (options.variants[v].followPointerColor) {
                followPointerColor(*pipelines[v], variantParams[v], f.pointerColor);
            }
            const FrameResult r = pipelines[v]->process(shared);
            const bool correct = laserCorrect(r, truth, options.laserHitRadiusPx);
            score(scores[v], r, truth, idealId, caseName, correct, options.minObservableLevels);
            const bool observable = laserObservable(truth.laser, options.minObservableLevels);
            const bool miss = (observable || r.detections.laser) && !correct;
            if (v == 0 && miss && !options.missesDir.empty()) {
                saveMiss(options.missesDir, i, caseName, r, truth);
            }
        }
    });

    nlohmann::json cases = nlohmann::json::object();
    for (const auto& c : kCaseShares) {
        cases[laserCaseName(c.laserCase)] = {{"stated_share", c.share},
                                             {"frames", caseFrames[laserCaseName(c.laserCase)]}};
    }
    nlohmann::json detectors = nlohmann::json::object();
    for (auto& detector : scores) closeArrival(detector);
    for (std::size_t v = 0; v < scores.size(); ++v) {
        detectors[options.variants[v].name] = toJson(scores[v]);
        if (!pipelines[v]->cnnError().empty() &&
            options.variants[v].params.get(param::vision_objects_source) == "cnn") {
            detectors[options.variants[v].name]["cnn_error"] = pipelines[v]->cnnError();
        }
    }
    return nlohmann::json{{"default", options.defaultVariant},
                          {"frames", options.frames},
                          {"seed", options.seed},
                          {"episode_frames", options.episodeFrames},
                          {"camera", options.randomCamera ? "random per episode" : "parameters"},
                          {"laser_hit_radius_px", options.laserHitRadiusPx},
                          {"laser_min_observable_levels", options.minObservableLevels},
                          {"cases", cases},
                          {"detectors", detectors}}
        .dump(2);
}

}  // namespace lasergrasp::core
