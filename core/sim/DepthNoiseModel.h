#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// The tunable values of the simulated sensor's noise ("sim.noise.*", "sim.depth.*",
/// "sim.color.*" in the parameter table).
struct SensorNoiseSettings {
    bool depthNoise{};        ///< axial noise, quantisation, edge shadows, grazing dropout
    double sigmaZ0Mm{};       ///< sigma(z) = a + b z^2: a, mm
    double sigmaZ2Mm{};       ///< b, mm per m^2
    double quantizationMm{};  ///< 0 = off
    double edgeJumpM{};       ///< neighbour depth jump that marks an edge
    int edgeInvalidPx{};      ///< pixels invalidated on the far side of an edge
    double minDepthM{};       ///< working range of the sensor
    double maxDepthM{};
    double obliqueDeg{};      ///< incidence angle where grazing dropout starts
    double obliqueDropout{};  ///< dropout probability at 90 degrees incidence
    double colorSigma{};      ///< Gaussian noise on 8-bit colour levels, 0 = off

    /// The settings stored in a parameter set.
    static SensorNoiseSettings fromParameters(const ParameterSet& params);
};

/// Noise of a structured-light RGB-D sensor (ASUS Xtion / Kinect 1) applied to ideal images.
///
/// Depth: axial Gaussian noise with sigma(z) = a + b z^2, quantisation, invalid pixels on the
/// far side of depth edges (where the projector's pattern is shadowed by the nearer surface),
/// random dropout on grazing surfaces, and invalid pixels outside the working range. Every draw
/// comes from the cv::RNG passed in, in a fixed order, so a given RNG state gives identical
/// images.
class DepthNoiseModel {
public:
    /// A model with these settings.
    explicit DepthNoiseModel(SensorNoiseSettings settings);

    /// Standard deviation of the axial noise at depth z, metres.
    double sigmaAt(double zM) const;

    /// The measured depth (CV_32FC1, NaN = invalid) for an ideal depth image (CV_32FC1, NaN =
    /// no surface). cosIncidence (CV_32FC1 |cos| of the incidence angle, same size) drives the
    /// grazing dropout; pass an empty Mat to skip it. Throws std::invalid_argument on a wrong
    /// type or size.
    cv::Mat applyDepth(const cv::Mat& idealDepth, const cv::Mat& cosIncidence, cv::RNG& rng) const;

    /// Adds the colour sensor's Gaussian noise to a CV_8UC3 image in place (saturating).
    void applyColor(cv::Mat& color, cv::RNG& rng) const;

    /// The settings in use.
    const SensorNoiseSettings& settings() const { return settings_; }

    /// A model with other settings; it shares this one's colour noise when the colour sigma is
    /// unchanged (making it takes a few milliseconds, too long for every parameter change).
    DepthNoiseModel withSettings(const SensorNoiseSettings& settings) const;

private:
    /// Marks the pixels in the projector's shadow next to depth edges of the ideal depth.
    cv::Mat edgeShadowMask(const cv::Mat& idealDepth) const;

    SensorNoiseSettings settings_;
    /// Gaussian colour noise (levels, rounded) drawn once from a fixed seed; each frame reads it
    /// from a random offset. Fresh draws for the 921,600 channels of a VGA image cost 2.6 ms, an
    /// eighth of the frame budget; a shifted noise field looks the same to the eye and to the
    /// detector. Shared: models are copied when parameters change.
    std::shared_ptr<const std::vector<std::int16_t>> colorNoiseBank_;
};

}  // namespace lasergrasp::core
