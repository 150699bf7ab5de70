#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "sensor/FrameSource.h"
#include "sim/CameraPipeline.h"
#include "sim/DepthNoiseModel.h"
#include "sim/GroundTruth.h"
#include "sim/HandTremor.h"
#include "sim/LaserPointer.h"
#include "sim/LaserScript.h"
#include "sim/Rasterizer.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The simulated RGB-D camera looking at a Scene, with the user's laser pointer in it.
///
/// Each grab() renders the scene, draws the laser dot and applies the sensor noise;
/// grabWithTruth() hands the full ground truth beside the frame, to the harnesses only. Frame i
/// depends only on (scene, parameters, sim.seed, i, aim): its random draws come from an RNG seeded
/// with a hash of the seed and i, and its time is the sensor clock (i / sim.fps), not the wall
/// clock. The laser follows a LaserScript until aimLaserAt() is called, then the mouse aim. grab()
/// runs on one thread (the capture thread); aimLaserAt(), followScript(), setParameters() and
/// setObjectPose() may be called from any thread and take effect on the next frame.
class SimulatedSource : public FrameSource {
public:
    /// A source for the scene. realtime = true paces grab() to sim.fps (it sleeps until the next
    /// frame is due); false delivers frames as fast as they are made. Throws SceneError when the
    /// scene cannot be rendered (an object without mesh, an id outside 1..65535 or repeated).
    SimulatedSource(Scene scene, const ParameterSet& params, bool realtime);

    /// "simulation: " + the scene's name.
    std::string name() const override;
    /// Live, with depth, at sim.fps.
    SourceInfo info() const override;
    /// The next frame; never ends.
    std::optional<Frame> grab() override;
    /// The next frame with what the simulation knows of it (for the harnesses and tests); the
    /// same frame grab() would have given.
    std::optional<SimulatedFrame> grabWithTruth();
    /// Aims the laser at what the camera sees at this pixel from the next frame on; false when
    /// the pixel is outside the image.
    bool aimLaserAt(const cv::Point2f& pixel) override;
    /// Uses the "sim.*" values of these parameters from the next frame on.
    void setParameters(const ParameterSet& params) override;
    /// Returns the laser to its scripted path from the next frame on.
    void followScript();

    /// One object of the scene as it stands now.
    struct PlacedObject {
        int id = 0;
        std::string name;
        std::shared_ptr<const Mesh> mesh;
        Eigen::Isometry3d worldFromObject = Eigen::Isometry3d::Identity();
    };
    /// Moves object `id` (a hand carrying it, in the grasp simulation) from the next frame on;
    /// false when the scene has no such object or the pose is not finite. Any thread.
    bool setObjectPose(int id, const Eigen::Isometry3d& worldFromObject);
    /// Every object with its latest pose (including moves not yet rendered). Any thread.
    std::vector<PlacedObject> placedObjects() const;

    /// The simulated world as constructed. Its objects' poses are the capture thread's (they
    /// change with setObjectPose()): other threads read placedObjects() instead; the rest (table,
    /// camera, arm base, meshes) never changes.
    const Scene& scene() const { return scene_; }
    /// The camera model of every frame.
    const CameraIntrinsics& intrinsics() const { return rasterizer_.intrinsics(); }

private:
    /// Rebuilds everything that depends on the parameters (capture thread).
    void applyParameters(const ParameterSet& params);
    /// Sleeps until the current frame is due when pacing in real time.
    void pace();
    /// Draws the shot's dot as the shutter saw it (sim.camera.exposure_ms): a streak from the
    /// last frame's dot when it moved; returns the most light added to a pixel (B + G + R).
    double drawDotDuringExposure(cv::Mat& color, const LaserShot& shot,
                                 const DotLight& light) const;

    Scene scene_;
    Rasterizer rasterizer_;
    LaserPointer laser_;
    bool realtime_;

    // Capture-thread state.
    DepthNoiseModel noise_;
    LaserSettings laserSettings_;
    CameraPipeline camera_{CameraPipelineSettings{}, cv::Size(), 0};
    std::unique_ptr<LaserScript> script_;
    std::unique_ptr<HandTremor> tremor_;
    std::atomic<double> fps_{30.0};  ///< set with the parameters, read by info() from any thread
    std::uint64_t seed_ = 1;
    std::uint64_t nextSequence_ = 0;
    double sensorTimeS_ = 0.0;
    std::optional<std::chrono::steady_clock::time_point> due_;

    // Shared with the callers of aimLaserAt(), followScript(), setParameters() and
    // setObjectPose().
    mutable std::mutex mutex_;
    std::optional<ParameterSet> pendingParameters_;
    std::optional<cv::Point2f> mouseAim_;
    std::optional<cv::Point2f> lastDotPixel_;  ///< where the dot was seen the frame before
    std::vector<PlacedObject> placed_;         ///< scene_.objects' latest poses, in the same order
    bool posesChanged_ = false;                ///< placed_ has moves scene_ has not taken yet
};

}  // namespace lasergrasp::core
