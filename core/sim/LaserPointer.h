#pragma once

#include <optional>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "sensor/CameraIntrinsics.h"
#include "sim/GroundTruth.h"
#include "sim/Scene.h"
#include "sim/SceneRayCaster.h"

namespace lasergrasp::core {

/// The wavelength of the simulated pointer (sim.laser.color).
enum class LaserWavelength { Red650, Green532 };

/// The tunable values of the simulated laser pointer ("sim.laser.*" in the parameter table).
struct LaserSettings {
    bool enabled{};
    double tremorDeg{};       ///< per-axis standard deviation of the hand's pointing
    double spotRadiusMm{};    ///< at the aperture
    double divergenceMrad{};  ///< radius growth per metre travelled
    double power{};           ///< brightness relative to a typical 5 mW red pointer
    LaserWavelength wavelength{};
    double coreGain{};   ///< the core's light at power 1, in full scales of its own channel
    double haloGain{};   ///< the halo's light at its centre at power 1, the same way
    double crossTalk{};  ///< multiplies the other channels' share of the light

    /// The settings stored in a parameter set.
    static LaserSettings fromParameters(const ParameterSet& params);
};

/// The light a dot puts on the colour sensor: how strong, and how much of it each BGR channel
/// sees. A colour filter passes some light of every wavelength to the other channels, so the
/// core, many times the full scale of its own channel, clips that one and lifts the others by
/// their share: white on a strong pointer, coloured on a weak one.
struct DotLight {
    double power = 0.0;     ///< sim.laser.power
    double coreGain = 0.0;  ///< sim.laser.core_gain
    double haloGain = 0.0;  ///< sim.laser.halo_gain
    cv::Vec3d response;     ///< B, G, R share of the light (the laser's own channel 1)

    static DotLight of(const LaserSettings& settings);
};

/// Where the user points in one frame.
struct LaserAim {
    bool on = true;  ///< false while the pointer is switched off
    Eigen::Vector3d targetWorld = Eigen::Vector3d::Zero();
    int intendedObjectId = 0;  ///< object the user means to point at, 0 when none (sweeps)
};

/// One shot of the pointer: the ground truth and how large the dot looks in the image.
struct LaserShot {
    LaserTruth truth;
    double spotRadiusPx = 0.0;  ///< radius of the saturated core, pixels
};

/// The virtual laser pointer in the user's hand (Scene::laserOriginWorld): casts its beam into
/// the scene and draws the dot the colour camera would see.
class LaserPointer {
public:
    /// A pointer for this scene; keeps the geometry it needs (the scene may be destroyed).
    explicit LaserPointer(const Scene& scene);

    /// The world point seen at an image pixel: the ideal depth there, or where the camera ray
    /// meets the table plane z = 0 when the pixel shows nothing; nullopt when neither exists
    /// (the pixel is outside the image or its ray points away from the table plane).
    std::optional<Eigen::Vector3d> targetAtPixel(const CameraIntrinsics& intrinsics,
                                                 const cv::Mat& idealDepth,
                                                 const cv::Point2f& pixel) const;

    /// Casts the beam from the hand toward aim.targetWorld, turned by the tremor offsets
    /// (radians about two axes perpendicular to the beam), and finds what the camera sees of the
    /// hit: the dot is visible when it projects into the image and the ideal depth there is not
    /// nearer than the hit (CV_32FC1, NaN = nothing).
    LaserShot shine(const LaserAim& aim, const Eigen::Vector2d& tremorRad,
                    const LaserSettings& settings, const CameraIntrinsics& intrinsics,
                    const cv::Mat& idealDepth) const;

    /// Adds a dot to a CV_8UC3 BGR image: a core of the given radius, many times the sensor's
    /// full scale, with a halo of scattered light falling off over a few pixels, each channel
    /// lifted by its share of the light and clipped on its own. Returns the most light it added
    /// to one pixel (B + G + R after the 8-bit clipping): near 0 when the dot falls inside a
    /// clipped highlight, where no camera sees it.
    static double drawDot(cv::Mat& colorBgr, const cv::Point2f& centre, double coreRadiusPx,
                          const DotLight& light);
    /// The same with the default pointer (sim.laser.*) at `power`.
    static double drawDot(cv::Mat& colorBgr, const cv::Point2f& centre, double coreRadiusPx,
                          double power);

private:
    Eigen::Vector3d originWorld_;
    Eigen::Isometry3d worldFromCamera_;
    Eigen::Isometry3d cameraFromWorld_;
    SceneRayCaster caster_;
};

}  // namespace lasergrasp::core
