#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "cloud/TabletopSegmenter.h"
#include "pose/PoseStage.h"
#include "runtime/FrameProcessor.h"
#include "runtime/GraspStage.h"
#include "vision/LockTracker.h"
#include "vision/Preprocessor.h"

namespace lasergrasp::core {

class CnnDetector;
class LaserDetectorStage;

/// The status of a frame from a colour-only source: the 2D stages ran, the 3D ones could not.
inline constexpr const char* kNoDepthStatus = "no depth: 3D stages off";

/// The per-frame pipeline of the app: pre-processing, laser detection, object boxes (from the
/// CNN or from depth proposals), the lock, the object's cloud and pose, the grasp (with an arm)
/// and the display cloud.
class Pipeline : public FrameProcessor {
public:
    /// Builds every stage from the parameters; a CNN model that fails to load is reported in
    /// cnnError() and the pipeline goes on with depth proposals. No arm.
    explicit Pipeline(const ParameterSet& params = ParameterSet());
    /// The same with an arm (simulatedArmSetup() for a simulated source): a grasp stage fills
    /// FrameResult::grasp and the arm commands work. Throws std::invalid_argument without a driver.
    Pipeline(const ParameterSet& params, ArmSetup arm);
    ~Pipeline() override;

    FrameResult process(const FramePtr& frame) override;
    /// Takes new parameters; the lock and the laser's temporal prior are kept unless their own
    /// parameters (vision.lock.*, vision.laser.*) changed.
    void setParameters(const ParameterSet& params) override;
    /// Forgets the lock, the laser's temporal prior and the last table and objects (the scene or
    /// the aim jumped).
    void resetTracking();

    /// Why the CNN is not in use ("", "disabled", or the load error).
    const std::string& cnnError() const { return cnnError_; }
    /// Whether object boxes currently come from the CNN.
    bool usesCnn() const { return cnn_ != nullptr; }

    /// The template libraries the pose stage matches against (loaded from pose.library_dir).
    const PoseStage& poseStage() const { return pose_; }
    /// Adds a freshly captured library, replacing one of the same name.
    void addTemplateLibrary(std::shared_ptr<const TemplateLibrary> library) override;
    /// Why libraries under pose.library_dir could not be loaded, one message each.
    const std::vector<std::string>& libraryErrors() const { return libraryErrors_; }
    /// The libraries of poseStage() and libraryErrors() together.
    TemplateLibraries templateLibraries() const override {
        return {pose_.libraries(), libraryErrors_};
    }

    // The arm (see FrameProcessor): std::logic_error without one.
    void jogArm(const JogCommand& command) override;
    /// Saves the locked object's library with the taught grasp under its folder of
    /// pose.library_dir (atomically, saveTemplateLibrary) and swaps it into the pose stage.
    std::string teachGrasp() override;
    void executeGrasp() override;
    void stopArm() override;
    void emergencyStop(StopCause cause) override;
    bool armMoving() const override { return armMoving_; }
    /// The grasp stage; null without an arm.
    const GraspStage* graspStage() const { return grasp_.get(); }

private:
    void configure(const ParameterSet& params, bool reloadCnn);
    Detections detectObjects(const cv::Mat& image, const std::optional<Detection>& laser,
                             FrameResult& result);
    ObjectDetermination determine(const FrameResult& result) const;
    /// The locked object's pose, when it is determined and libraries are loaded.
    std::shared_ptr<const PoseResult> estimatePose(const FrameResult& result);
    void loadLibraries();
    GraspStage& arm(const char* what);
    /// Keeps armMoving() up to date after a frame or an arm command.
    void noteArmMotion();

    ParameterSet params_;
    Preprocessor preprocessor_;
    std::unique_ptr<LaserDetectorStage> laser_;
    int laserChannel_ = 2;  ///< the channel vision.laser.color lifts (laserChannel())
    std::unique_ptr<CnnDetector> cnn_;
    std::string cnnError_;
    TabletopSegmenter segmenter_;
    /// The last frame's table and objects, where the next one starts.
    std::shared_ptr<const TabletopSegmentation> lastSegmentation_;
    LockTracker lock_;
    PoseStage pose_;
    std::shared_ptr<const PoseResult> lastPose_;  ///< the last frame's, to tell a new one
    std::string libraryDir_;
    std::vector<std::string> libraryErrors_;
    std::unique_ptr<GraspStage> grasp_;
    std::atomic<bool> armMoving_{false};
};

/// Object boxes (kind unknown, source "depth") from the tabletop clusters; the one from cluster
/// `laserCluster` (clusterHoldingPoint() of the dot's surface point; -1: none) holds the laser.
Detections proposalsFromClusters(const TabletopSegmentation& segmentation, int laserCluster = -1);

}  // namespace lasergrasp::core
