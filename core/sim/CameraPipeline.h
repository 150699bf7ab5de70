#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// What the simulated colour camera's own processing does ("sim.camera.*"); all off is an
/// ideal camera.
struct CameraPipelineSettings {
    bool bayer{};               ///< one channel per pixel (BGGR mosaic), demosaiced bilinearly
    bool chroma420{};           ///< colour at half resolution, as every video codec keeps it
    int jpegQuality{};          ///< JPEG compression at this quality, 0 = none
    bool autoExposure{};        ///< the gain follows the scene's mean level
    double exposureTarget{};    ///< the mean level it aims for
    double exposureRate{};      ///< share of the way to the target gain per frame
    double flickerAmplitude{};  ///< relative swing of the light on a lamp-lit patch, 0 = none
    double flickerHz{};         ///< its beat with the frame rate
    double shotNoise{};         ///< photon noise: variance this times the level
    double exposureS{};         ///< shutter time per frame, 0 = an instant

    /// The settings stored in a parameter set.
    static CameraPipelineSettings fromParameters(const ParameterSet& params);
};

/// The simulated colour camera between the light and the image a detector sees, in two steps
/// around the laser dot (which adds light of its own): expose() sets the scene's brightness
/// (auto exposure, a flickering lamp), develop() what the sensor and the encoder do to the
/// whole image (photon noise, the Bayer mosaic, chroma subsampling, JPEG). Each effect is what
/// made real footage differ from the simulation: a dot whose other channels do not clip once
/// colour is smeared over 2x2 pixels and compressed, exposure steps, flicker.
class CameraPipeline {
public:
    /// A pipeline for images of `size`; the lamp-lit patch is placed from `seed`.
    CameraPipeline(const CameraPipelineSettings& settings, cv::Size size, std::uint64_t seed);

    /// Applies auto exposure and flicker to the rendered scene at sensor time `timeS` in place
    /// (CV_8UC3) and returns the exposure gain, which the dot's light takes too.
    double expose(cv::Mat& bgr, double timeS);
    /// Photon noise, mosaic and demosaicing, chroma subsampling and compression, in place.
    void develop(cv::Mat& bgr, cv::RNG& rng) const;

    const CameraPipelineSettings& settings() const { return settings_; }

private:
    CameraPipelineSettings settings_;
    cv::Mat lampPatch_;  ///< CV_32FC3: the share of each pixel's light that flickers
    double gain_ = 1.0;
};

}  // namespace lasergrasp::core
