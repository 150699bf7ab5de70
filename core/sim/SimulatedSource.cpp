#include "sim/SimulatedSource.h"

#include <algorithm>
#include <limits>
#include <set>
#include <thread>

#include "common/SceneError.h"
#include "sim/SeedHash.h"

namespace lasergrasp::core {

namespace {

/// The scene itself; throws SceneError when it has something the renderer or the label image
/// cannot hold.
Scene renderable(Scene scene) {
    std::set<int> ids;
    for (const auto& object : scene.objects) {
        const std::string who = "scene '" + scene.name + "': object '" + object.name + "' (id " +
                                std::to_string(object.id) + ")";
        if (object.id < 1 || object.id > 65535) {
            throw SceneError(who + ": the id must be in 1..65535 (it is stored in a 16-bit label)");
        }
        if (!ids.insert(object.id).second) throw SceneError(who + ": the id is used twice");
        if (!object.mesh) throw SceneError(who + ": it has no mesh");
    }
    return scene;
}

/// Ground truth of every object: pose in the camera frame and tight box of its label pixels.
std::vector<ObjectTruth> objectTruths(const Scene& scene, const cv::Mat& labels) {
    const Eigen::Isometry3d cameraFromWorld = scene.worldFromCamera.inverse();
    std::vector<ObjectTruth> truths;
    std::vector<int> indexOfId(65536, -1);
    for (const auto& object : scene.objects) {
        indexOfId[object.id] = int(truths.size());
        ObjectTruth truth;
        truth.id = object.id;
        truth.kind = object.kind;
        truth.name = object.name;
        truth.cameraFromObject = cameraFromWorld * object.worldFromObject;
        truths.push_back(truth);
    }
    struct Bounds {
        int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max();
        int x1 = -1, y1 = -1;
    };
    std::vector<Bounds> bounds(truths.size());
    for (int y = 0; y < labels.rows; ++y) {
        const auto* row = labels.ptr<std::uint16_t>(y);
        for (int x = 0; x < labels.cols; ++x) {
            if (row[x] == 0) continue;
            const int k = indexOfId[row[x]];
            if (k < 0) continue;
            Bounds& b = bounds[k];
            b.x0 = std::min(b.x0, x);
            b.x1 = std::max(b.x1, x);
            b.y0 = std::min(b.y0, y);
            b.y1 = std::max(b.y1, y);
            ++truths[k].visiblePixels;
        }
    }
    for (std::size_t k = 0; k < truths.size(); ++k) {
        const Bounds& b = bounds[k];
        if (b.x1 >= 0) truths[k].box = cv::Rect(b.x0, b.y0, b.x1 - b.x0 + 1, b.y1 - b.y0 + 1);
    }
    return truths;
}

}  // namespace

SimulatedSource::SimulatedSource(Scene scene, const ParameterSet& params, bool realtime)
    : scene_(renderable(std::move(scene))),
      rasterizer_(CameraIntrinsics{}),
      laser_(scene_),
      realtime_(realtime),
      noise_(SensorNoiseSettings::fromParameters(params)) {
    for (const auto& object : scene_.objects) {
        placed_.push_back({object.id, object.name, object.mesh, object.worldFromObject});
    }
    applyParameters(params);
}

std::string SimulatedSource::name() const {
    return "simulation: " + scene_.name;
}

SourceInfo SimulatedSource::info() const {
    SourceInfo i;
    i.name = name();
    i.rateHz = fps_;
    return i;
}

void SimulatedSource::applyParameters(const ParameterSet& params) {
    noise_ = noise_.withSettings(SensorNoiseSettings::fromParameters(params));
    laserSettings_ = LaserSettings::fromParameters(params);
    seed_ = std::uint64_t(params.get(param::sim_seed));
    camera_ = CameraPipeline(CameraPipelineSettings::fromParameters(params),
                             cv::Size(intrinsics().width, intrinsics().height), seed_);
    fps_ = params.get(param::sim_fps);
    script_ =
        std::make_unique<LaserScript>(scene_, LaserScriptSettings::fromParameters(params), seed_);
    tremor_ = std::make_unique<HandTremor>(seed_, laserSettings_.tremorDeg);
}

bool SimulatedSource::aimLaserAt(const cv::Point2f& pixel) {
    if (!intrinsics().contains(pixel.x, pixel.y)) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    mouseAim_ = pixel;
    return true;
}

void SimulatedSource::followScript() {
    std::lock_guard<std::mutex> lock(mutex_);
    mouseAim_.reset();
}

bool SimulatedSource::setObjectPose(int id, const Eigen::Isometry3d& worldFromObject) {
    if (!worldFromObject.matrix().allFinite()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& object : placed_) {
        if (object.id != id) continue;
        object.worldFromObject = worldFromObject;
        posesChanged_ = true;
        return true;
    }
    return false;
}

std::vector<SimulatedSource::PlacedObject> SimulatedSource::placedObjects() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return placed_;
}

void SimulatedSource::setParameters(const ParameterSet& params) {
    std::lock_guard<std::mutex> lock(mutex_);
    pendingParameters_ = params;
}

void SimulatedSource::pace() {
    if (!realtime_) return;
    const auto now = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / fps_));
    if (!due_) due_ = now;
    // A consumer that fell behind gets the next frame now rather than a burst of late ones.
    if (now > *due_ + period) due_ = now;
    std::this_thread::sleep_until(*due_);
    *due_ += period;
}

std::optional<Frame> SimulatedSource::grab() {
    std::optional<SimulatedFrame> simulated = grabWithTruth();
    if (!simulated) return std::nullopt;
    return std::move(simulated->frame);
}

double SimulatedSource::drawDotDuringExposure(cv::Mat& color, const LaserShot& shot,
                                              const DotLight& light) const {
    // The shutter closes at the frame's instant: while open, the dot came from where it was
    // the frame before, along a straight line, spreading its light over the way.
    const double open = std::min(1.0, camera_.settings().exposureS * fps_);
    const cv::Point2f now = shot.truth.pixel;
    if (open <= 0.0 || !lastDotPixel_)
        return LaserPointer::drawDot(color, now, shot.spotRadiusPx, light);
    const cv::Point2f way = (now - *lastDotPixel_) * float(open);
    const int steps = std::clamp(int(std::ceil(2.0 * cv::norm(way))), 1, 32);
    DotLight share = light;
    share.power /= steps;
    const cv::Mat before = color.clone();
    for (int i = 0; i < steps; ++i) {
        const float back = steps == 1 ? 0.0f : float(i) / float(steps - 1);
        LaserPointer::drawDot(color, now - back * way, shot.spotRadiusPx, share);
    }
    cv::Mat added;
    cv::subtract(color, before, added, cv::noArray(), CV_16SC3);
    cv::Mat sum;
    cv::transform(added, sum, cv::Matx13f(1.0f, 1.0f, 1.0f));
    double most = 0.0;
    cv::minMaxLoc(sum, nullptr, &most);
    return most;
}

std::optional<SimulatedFrame> SimulatedSource::grabWithTruth() {
    std::optional<cv::Point2f> mouse;
    std::optional<ParameterSet> parameters;
    bool moved = false;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        parameters.swap(pendingParameters_);
        mouse = mouseAim_;
        moved = posesChanged_;
        posesChanged_ = false;
        if (moved) {
            for (std::size_t i = 0; i < placed_.size(); ++i) {
                scene_.objects[i].worldFromObject = placed_[i].worldFromObject;
            }
        }
    }
    // The laser's ray caster keeps the poses it was built with: rebuild it for the moved objects
    // (a copy of the poses and shared meshes, microseconds).
    if (moved) laser_ = LaserPointer(scene_);
    if (parameters) applyParameters(*parameters);  // outside the lock: it takes milliseconds
    const std::uint64_t index = nextSequence_++;
    const CameraIntrinsics& k = intrinsics();
    RenderOutput render = rasterizer_.render(scene_);
    cv::RNG rng(mixSeed(seed_, index));
    const double exposure = camera_.expose(render.color, sensorTimeS_);

    LaserAim aim = script_->aimAt(index);
    if (mouse) {
        const auto target = laser_.targetAtPixel(k, render.depth, *mouse);
        aim = LaserAim{target.has_value(), target.value_or(Eigen::Vector3d::Zero()), 0};
    }
    const LaserShot shot =
        laser_.shine(aim, tremor_->offsetRad(sensorTimeS_), laserSettings_, k, render.depth);
    double addedLevels = 0.0;
    if (shot.truth.visible) {
        DotLight light = DotLight::of(laserSettings_);
        light.power *= exposure;
        addedLevels = drawDotDuringExposure(render.color, shot, light);
    }
    lastDotPixel_ = shot.truth.visible ? std::optional(shot.truth.pixel) : std::nullopt;
    noise_.applyColor(render.color, rng);
    camera_.develop(render.color, rng);

    SimulatedFrame out;
    Frame& frame = out.frame;
    frame.depth = noise_.applyDepth(render.depth, render.cosIncidence, rng);
    frame.color = render.color;
    frame.intrinsics = k;
    frame.timestampS = sensorTimeS_;
    frame.sequence = index;
    GroundTruth& truth = out.truth;
    truth.objects = objectTruths(scene_, render.labels);
    truth.laser = shot.truth;
    truth.laser.addedLevels = addedLevels;
    truth.labels = render.labels;

    sensorTimeS_ += 1.0 / fps_;
    pace();
    return out;
}

}  // namespace lasergrasp::core
