#include "eval/RealLockEvaluation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "cloud/ClusterPixels.h"
#include "common/Percentiles.h"
#include "eval/DetectionEvaluation.h"
#include "eval/SegmentationEvaluation.h"
#include "runtime/Pipeline.h"
#include "sim/CameraPipeline.h"
#include "sim/HandTremor.h"
#include "sim/LaserPointer.h"
#include "sim/SeedHash.h"
#include "vision/LockTracker.h"

namespace lasergrasp::core {

namespace {

constexpr double kFps = 30.0;
/// Objects with fewer labelled pixels are not aimed at (the segmentation benchmark's floor).
constexpr int kMinObjectPixels = 50;
/// The aimed pixel lies this far inside the object's outline, so that the dot's core, 1-3 px in
/// radius, falls on the object as a user aiming at it would put it.
constexpr int kInsetPx = 3;
/// The smallest core a real dot shows (LaserPointer's floor).
constexpr double kMinCoreRadiusPx = 1.0;
/// A laser detection within this of the painted dot found it (the 4 px).
constexpr double kLaserHitPx = 4.0;
/// What a lock holds when its cloud is no one object's: counted as a lock, never a right one.
constexpr int kNoOneObject = -1;

/// One labelled object of a scene: its box and the pixels the dot may be aimed at.
struct LabelledObject {
    int id = 0;
    cv::Rect box;
    std::vector<cv::Point> interior;
};

std::vector<LabelledObject> labelledObjects(const LabelledScene& scene) {
    double maxId = 0.0;
    cv::minMaxLoc(scene.objectIds, nullptr, &maxId);
    const cv::Mat validDepth = scene.frame.depth > 0.0f;  // NaN compares false
    std::vector<LabelledObject> objects;
    for (int id = 1; id <= int(maxId); ++id) {
        const cv::Mat mask = scene.objectIds == id;
        if (cv::countNonZero(mask) < kMinObjectPixels) continue;
        cv::Mat inside;
        cv::erode(mask, inside, cv::Mat(), cv::Point(-1, -1), kInsetPx);
        LabelledObject o{id, cv::boundingRect(mask), {}};
        cv::findNonZero(inside & validDepth, o.interior);
        if (!o.interior.empty()) objects.push_back(std::move(o));
    }
    return objects;
}

/// The ideal lock's view of a frame: every object's true box and the dot where it is painted.
Detections truthDetections(const std::vector<LabelledObject>& objects, cv::Point2f dot) {
    Detections d;
    for (const LabelledObject& o : objects) {
        Detection object;
        object.box = cv::Rect2f(o.box);
        object.score = 1.0f;
        d.objects.push_back(object);
    }
    Detection laser;
    laser.laser = true;
    laser.box = {dot.x - 3.0f, dot.y - 3.0f, 6.0f, 6.0f};
    d.laser = laser;
    return d;
}

/// The object whose true box the ideal lock holds (0: none).
int idealObject(const LockState& lock, const std::vector<LabelledObject>& objects) {
    if (!lock.locked || !lock.target) return 0;
    for (const LabelledObject& o : objects) {
        if (cv::Rect2f(o.box) == lock.target->box) return o.id;
    }
    return 0;
}

/// The object our lock holds: the true object under most of the cluster Eq. (1) chose; 0 when
/// nothing is locked, kNoOneObject when the locked cloud is no one object's.
int lockedObject(const FrameResult& r, const LabelledScene& scene, const ParameterSet& params) {
    if (!r.lock.locked) return 0;
    if (!r.determination.found() || !r.segmentation) return kNoOneObject;
    const int id =
        majorityObjectOf(scene.objectIds, clusterLabelImage(*r.frame, *r.segmentation, params),
                         r.determination.cluster + 1);
    return id != 0 ? id : kNoOneObject;
}

/// The real frame with the dot painted at `dot` through the simulated camera at `timeS`.
FramePtr paintedFrame(const LabelledScene& scene, cv::Point2f dot, double coreRadiusPx,
                      DotLight light, CameraPipeline& camera, double timeS, cv::RNG& rng) {
    auto frame = std::make_shared<Frame>(scene.frame);
    frame->color = scene.frame.color.clone();
    frame->timestampS = timeS;
    light.power *= camera.expose(frame->color, timeS);
    LaserPointer::drawDot(frame->color, dot, coreRadiusPx, light);
    camera.develop(frame->color, rng);
    return frame;
}

/// The figures of a set of aims.
struct RealLockScore {
    LockCounts lock;      ///< strict: right is the object the dot was aimed at
    LockCounts lockRule;  ///< issue 7's: the object the ideal lock took counts as right too
    nlohmann::json aimed = nlohmann::json::array();  ///< each aim and what held it
    int aims = 0, aimsRight = 0, aimsWrong = 0;
    int laserFrames = 0, laserFound = 0;
    std::vector<double> timeToLockMs;

    RealLockScore& operator+=(const RealLockScore& o) {
        lock += o.lock;
        lockRule += o.lockRule;
        aimed.insert(aimed.end(), o.aimed.begin(), o.aimed.end());
        aims += o.aims;
        aimsRight += o.aimsRight;
        aimsWrong += o.aimsWrong;
        laserFrames += o.laserFrames;
        laserFound += o.laserFound;
        timeToLockMs.insert(timeToLockMs.end(), o.timeToLockMs.begin(), o.timeToLockMs.end());
        return *this;
    }
};

/// Aims the dot at `object` for options.framesPerAim frames and scores each one.
void scoreAim(const LabelledScene& scene, const std::vector<LabelledObject>& objects,
              const LabelledObject& object, ParameterSet params, const RealLockOptions& options,
              std::uint64_t aimSeed, double startS, RealLockScore& score) {
    cv::RNG rng(aimSeed);
    if (options.randomCamera) randomiseCamera(params, rng);
    // The user sets the detector to the pointer's colour.
    params.set(param::vision_laser_color, params.get(param::sim_laser_color));
    Pipeline pipeline(params);
    LockTracker ideal(params);
    CameraPipeline camera(CameraPipelineSettings::fromParameters(params), scene.frame.color.size(),
                          aimSeed);
    const LaserSettings laser = LaserSettings::fromParameters(params);
    const DotLight light = DotLight::of(laser);
    const HandTremor tremor(aimSeed, laser.tremorDeg);
    const cv::Point aim = object.interior[std::size_t(rng.uniform(0, int(object.interior.size())))];
    const double z = scene.frame.depth.at<float>(aim);
    const double fx = scene.frame.intrinsics.fx;
    // The beam leaves from beside the camera: its length is about the depth.
    const double coreRadiusPx =
        std::max(kMinCoreRadiusPx, fx * 1e-3 * (laser.spotRadiusMm + laser.divergenceMrad * z) / z);
    std::optional<double> lockedAfterS;
    bool wrong = false;
    int lastPredicted = 0, lastIdeal = 0;
    for (int f = 0; f < options.framesPerAim; ++f) {
        const double t = f / kFps;
        const Eigen::Vector2d offset = fx * tremor.offsetRad(startS + t);
        const cv::Point2f dot(float(aim.x + offset.x()), float(aim.y + offset.y()));
        const FrameResult r = pipeline.process(
            paintedFrame(scene, dot, coreRadiusPx, light, camera, startS + t, rng));
        const int predicted = lockedObject(r, scene, params);
        const int idealId = idealObject(ideal.update(truthDetections(objects, dot)), objects);
        // The ideal lock says when a lock is due; the user's aim says on which object.
        countLock(score.lock, predicted, idealId != 0 ? object.id : 0, object.id);
        countLock(score.lockRule, predicted, idealId, object.id);
        lastPredicted = predicted;
        lastIdeal = idealId;
        wrong = wrong || (predicted != 0 && predicted != object.id);
        if (!lockedAfterS && predicted == object.id) lockedAfterS = t;
        ++score.laserFrames;
        score.laserFound +=
            r.detections.laser && cv::norm(r.detections.laser->centre() - dot) <= kLaserHitPx;
    }
    score.aimed.push_back({{"scene", scene.name},
                           {"object", object.id},
                           {"pixel", {aim.x, aim.y}},
                           {"held_at_end", lastPredicted},
                           {"ideal_at_end", lastIdeal}});
    ++score.aims;
    score.aimsRight += lockedAfterS ? 1 : 0;
    score.aimsWrong += wrong ? 1 : 0;
    if (lockedAfterS) score.timeToLockMs.push_back(1000.0 * *lockedAfterS);
}

/// The seed of a scene's aims: from its name, so that a scene gets the same aims alone or among
/// others.
std::uint64_t sceneSeed(std::uint64_t seed, const std::string& name) {
    for (const char c : name) seed = mixSeed(seed, std::uint8_t(c));
    return seed;
}

double ratio(int a, int b) {
    return b > 0 ? double(a) / b : 0.0;
}

nlohmann::json orNull(const std::vector<double>& values, double p) {
    return values.empty() ? nlohmann::json(nullptr) : nlohmann::json(percentile(values, p));
}

}  // namespace

std::string runRealLockEvaluation(const std::vector<std::string>& pcdPaths,
                                  const ParameterSet& params, const RealLockOptions& options) {
    RealLockScore total;
    nlohmann::json perScene = nlohmann::json::array();
    nlohmann::json failed = nlohmann::json::array();
    double startS = 0.0;
    for (std::size_t s = 0; s < pcdPaths.size(); ++s) {
        LabelledScene scene;
        try {
            scene = loadMosdScene(pcdPaths[s]);
        } catch (const std::exception& e) {
            failed.push_back({{"scene", pcdPaths[s]}, {"error", e.what()}});
            continue;
        }
        const std::vector<LabelledObject> objects = labelledObjects(scene);
        RealLockScore sceneScore;
        for (std::size_t i = 0; i < objects.size(); ++i) {
            scoreAim(scene, objects, objects[i], params, options,
                     mixSeed(sceneSeed(options.seed, scene.name), i), startS, sceneScore);
            startS += options.framesPerAim / kFps;
        }
        perScene.push_back({{"scene", scene.name},
                            {"aims", sceneScore.aims},
                            {"aims_locked_right", sceneScore.aimsRight},
                            {"aims_locked_wrong", sceneScore.aimsWrong},
                            {"lock", lockJson(sceneScore.lock)}});
        total += sceneScore;
    }
    const nlohmann::json report = {
        {"scenes", perScene.size()},
        {"aims", total.aims},
        {"frames_per_aim", options.framesPerAim},
        {"seed", options.seed},
        {"camera", options.randomCamera ? "random per aim" : "parameters"},
        {"lock", lockJson(total.lock)},
        {"lock_ideal_rule", lockJson(total.lockRule)},
        {"aims_locked_right", total.aimsRight},
        {"aims_locked_wrong", total.aimsWrong},
        {"aim_recall", ratio(total.aimsRight, total.aims)},
        {"time_to_lock_ms_p50", orNull(total.timeToLockMs, 50)},
        {"time_to_lock_ms_p95", orNull(total.timeToLockMs, 95)},
        {"laser_recall", ratio(total.laserFound, total.laserFrames)},
        {"per_scene", perScene},
        {"aimed", total.aimed},
        {"failed_scenes", failed}};
    return report.dump(2);
}

}  // namespace lasergrasp::core
