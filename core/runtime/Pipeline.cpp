#include "runtime/Pipeline.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/ClusterPixels.h"
#include "cloud/DepthToCloud.h"
#include "cloud/ObjectDetermination.h"
#include "common/Paths.h"
#include "vision/CnnDetector.h"
#include "vision/CnnModelConfig.h"
#include "vision/LearnedLaserDetector.h"

namespace lasergrasp::core {

namespace {

/// The dot's surface point is the median depth within this radius: the dot's own pixel may have
/// none (an edge, a dark spot).
constexpr int kDotDepthRadiusPx = 2;

std::size_t countValid(const CloudXYZRGB& cloud) {
    std::size_t n = 0;
    for (const auto& p : cloud.points) n += std::isfinite(p.z) ? 1 : 0;
    return n;
}

/// The model a path names; a bare .cfg/.onnx borrows the class map of the shipped description.
CnnModelConfig modelConfig(const std::string& path) {
    const std::string dataRoot = sharedDataRoot(repositoryRoot());
    const std::string resolved = resolveResourcePath(path);
    // A .json description needs no defaults; load the shipped one only for a bare model file.
    if (resolved.size() >= 5 && resolved.compare(resolved.size() - 5, 5, ".json") == 0) {
        return loadCnnModelConfig(resolved, dataRoot);
    }
    const auto& shipped =
        std::get<std::string>(parameterSpec(param::vision_cnn_model_config.name).defaultValue);
    return cnnModelConfigForFile(resolved, dataRoot,
                                 loadCnnModelConfig(resolveResourcePath(shipped), dataRoot));
}

}  // namespace

Detections proposalsFromClusters(const TabletopSegmentation& segmentation, int laserCluster) {
    Detections d;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) {
        const ObjectCluster& cluster = segmentation.clusters[i];
        if (cluster.outlineBox.empty()) continue;
        Detection object;
        object.box = cv::Rect2f(cluster.outlineBox);
        object.score = 1.0f;  // a cluster is there or not; its kind is unknown
        object.source = "depth";
        object.holdsLaser = int(i) == laserCluster;
        d.objects.push_back(object);
    }
    d.status = segmentation.status;
    return d;
}

Pipeline::Pipeline(const ParameterSet& params)
    : params_(params),
      preprocessor_(params),
      laser_(makeLaserDetector(params)),
      segmenter_(params),
      lock_(params) {
    configure(params, true);
}

Pipeline::Pipeline(const ParameterSet& params, ArmSetup arm) : Pipeline(params) {
    grasp_ = std::make_unique<GraspStage>(std::move(arm), params);
}

Pipeline::~Pipeline() = default;

GraspStage& Pipeline::arm(const char* what) {
    if (!grasp_) throw std::logic_error(std::string("this pipeline has no arm to ") + what);
    return *grasp_;
}

void Pipeline::noteArmMotion() {
    armMoving_ = grasp_ && grasp_->driver().isMoving();
}

void Pipeline::jogArm(const JogCommand& command) {
    arm("jog").jog(command);
    noteArmMotion();
}

std::string Pipeline::teachGrasp() {
    auto library =
        std::make_shared<const TemplateLibrary>(arm("teach").taughtLibrary(pose_.libraries()));
    const std::string dir = (std::filesystem::path(libraryDir_) / library->name).string();
    saveTemplateLibrary(*library, dir);
    pose_.addLibrary(library);
    return "taught grasp saved for '" + library->name + "' in " + dir;
}

void Pipeline::executeGrasp() {
    arm("execute").execute();
    noteArmMotion();
}

void Pipeline::stopArm() {
    if (grasp_) grasp_->stop();
    noteArmMotion();
}

void Pipeline::emergencyStop(StopCause cause) {
    if (grasp_) grasp_->requestStop(cause);  // grasp_ is set once, by the constructor
}

void Pipeline::setParameters(const ParameterSet& params) {
    // Reloading the model is slow: only when a value the CNN is built from has changed.
    static const char* const kCnnKeys[] = {
        param::vision_objects_source.name,      param::vision_cnn_model_config.name,
        param::vision_cnn_enabled.name,         param::vision_cnn_input_size.name,
        param::vision_cnn_score_threshold.name, param::vision_cnn_nms_threshold.name};
    bool reload = false;
    for (const char* key : kCnnKeys) reload = reload || params.get(key) != params_.get(key);
    // The laser's temporal prior and the lock are state: a change elsewhere (a cloud filter, the
    // simulation) must not drop the user's lock.
    if (changedUnder("vision.laser.", params, params_)) {
        laser_ = makeLaserDetector(params);
    }
    if (changedUnder("vision.lock.", params, params_)) lock_ = LockTracker(params);
    configure(params, reload);
    if (grasp_) grasp_->setParameters(params);
}

void Pipeline::resetTracking() {
    laser_->reset();
    lock_.reset();
    lastSegmentation_.reset();
}

void Pipeline::configure(const ParameterSet& params, bool reloadCnn) {
    params_ = params;
    preprocessor_ = Preprocessor(params);
    segmenter_ = TabletopSegmenter(params);
    lastSegmentation_.reset();
    laserChannel_ = laserChannel(laserColorNamed(params.get(param::vision_laser_color)));
    pose_.setParameters(params);
    const std::string dir = params.get(param::pose_library_dir);
    if (const std::string resolved = dir.empty() ? defaultTemplateDir() : dir;
        resolved != libraryDir_) {
        libraryDir_ = resolved;
        loadLibraries();
    }
    if (!reloadCnn) return;
    cnn_.reset();
    cnnError_.clear();
    if (params.get(param::vision_objects_source) == "depth") {
        cnnError_ = "not used: object boxes come from depth proposals";
        return;
    }
    if (!params.get(param::vision_cnn_enabled)) {
        cnnError_ = "disabled (vision.cnn.enabled)";
        return;
    }
    try {
        cnn_ = std::make_unique<CnnDetector>(
            applyCnnParameters(modelConfig(params.get(param::vision_cnn_model_config)), params));
    } catch (const std::exception& e) {
        cnnError_ = e.what();
    }
}

Detections Pipeline::detectObjects(const cv::Mat& image, const std::optional<Detection>& laser,
                                   FrameResult& result) {
    if (cnn_)
        return timeStage(result.timings, "objects (cnn)", [&] { return cnn_->detect(image); });
    int laserCluster = -1;
    const double onObjectM = params_.get(param::vision_lock_dot_on_object_m);
    if (laser && onObjectM > 0.0) {
        if (const auto point = surfacePointAt(*result.frame, laser->centre(), kDotDepthRadiusPx))
            laserCluster = clusterHoldingPoint(*result.segmentation, *point, float(onObjectM));
    }
    Detections proposals = proposalsFromClusters(*result.segmentation, laserCluster);
    if (params_.get(param::vision_objects_source) == "cnn") {
        proposals.status =
            "CNN unavailable (" + cnnError_ + "); boxes from depth: " + proposals.status;
    }
    return proposals;
}

void Pipeline::loadLibraries() {
    libraryErrors_.clear();
    pose_ = PoseStage(params_);
    for (auto& library : loadTemplateLibraries(libraryDir_, libraryErrors_))
        pose_.addLibrary(std::move(library));
}

void Pipeline::addTemplateLibrary(std::shared_ptr<const TemplateLibrary> library) {
    pose_.addLibrary(std::move(library));
}

std::shared_ptr<const PoseResult> Pipeline::estimatePose(const FrameResult& result) {
    if (!result.determination.found()) {
        pose_.reset();
        return nullptr;
    }
    const ObjectCluster& object =
        result.segmentation->clusters[std::size_t(result.determination.cluster)];
    const TabletopSegmentation& segmentation = *result.segmentation;
    const auto plane = segmentation.planeFound ? std::optional(segmentation.plane) : std::nullopt;
    return pose_.update(object.centroid, plane, [&] {
        return clusterPointsAtFullResolution(*result.frame, *result.segmentation,
                                             result.determination.cluster, params_);
    });
}

ObjectDetermination Pipeline::determine(const FrameResult& result) const {
    if (!result.lock.locked || !result.lock.target) {
        ObjectDetermination none;
        none.status = "no object locked";
        return none;
    }
    return determineObject(result.lock.target->box, *result.segmentation, result.frame->intrinsics,
                           params_.get(param::cloud_determination_threshold));
}

FrameResult Pipeline::process(const FramePtr& frame) {
    FrameResult result;
    result.frame = frame;
    if (!frame || !frame->isValid()) {
        result.error = "the frame has no colour image, or an image not of the camera's size";
        return result;
    }
    result.preprocessed =
        timeStage(result.timings, "preprocess", [&] { return preprocessor_.apply(frame->color); });
    const bool laserOnRaw = params_.get(param::vision_laser_input) == "raw";
    LaserResult laser = timeStage(result.timings, "laser", [&] {
        return laser_->detect(laserOnRaw ? frame->color : result.preprocessed);
    });
    // The cloud stage runs on every frame: it gives the depth proposals, and the locked object's
    // points whichever detector drew its box.
    result.segmentation = timeStage(result.timings, "segmentation", [&] {
        std::optional<LaserLight> light;
        if (laser.laser) {
            light =
                LaserLight{laser.laser->box, laser.channel >= 0 ? laser.channel : laserChannel_};
        }
        lastSegmentation_ = std::make_shared<const TabletopSegmentation>(
            segmenter_.segment(*frame, light, lastSegmentation_.get()));
        return lastSegmentation_;
    });
    result.detections = detectObjects(result.preprocessed, laser.laser, result);
    result.detections.laser = laser.laser;
    result.lock =
        timeStage(result.timings, "lock", [&] { return lock_.update(result.detections); });
    result.determination =
        timeStage(result.timings, "determination", [&] { return determine(result); });
    result.pose = timeStage(result.timings, "pose", [&] { return estimatePose(result); });
    // A new pose was estimated or tracked on this frame: said apart, as the two differ 10-fold.
    if (result.pose && result.pose != lastPose_) {
        result.timings.push_back({result.pose->estimate.tracked ? "pose/tracking" : "pose/estimate",
                                  result.timings.back().ms});
    }
    lastPose_ = result.pose;
    if (grasp_) {
        result.grasp = timeStage(result.timings, "grasp",
                                 [&] { return grasp_->update(result, pose_.libraries()); });
        noteArmMotion();
    }
    result.cloud = timeStage(result.timings, "cloud", [&] {
        return depthToCloud(*frame, params_.get(param::cloud_display_stride));
    });
    if (!frame->hasDepth()) {
        result.status = std::string(kNoDepthStatus) + "; " + result.lock.status;
    } else {
        result.status =
            countValid(*result.cloud) == 0 ? "no valid depth in this frame" : result.lock.status;
    }
    return result;
}

}  // namespace lasergrasp::core
