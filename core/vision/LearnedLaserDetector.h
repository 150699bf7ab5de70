#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "vision/AddedLight.h"
#include "vision/LaserDetectorStage.h"
#include "vision/LaserSpotFeatures.h"
#include "vision/LaserSpotModel.h"
#include "vision/TemporalPrior.h"

namespace lasergrasp::core {

/// The tunable values of the learned detector (vision.laser.learned.*, and the colour, prior,
/// box and added-light rows it shares with the classical one).
struct LearnedLaserSettings {
    std::vector<LaserColor> colors;     ///< the colours tried: the set one, or red and green (auto)
    LaserSpotFinder::SeedLimits seeds;  ///< which spots are examined
    double minConfidence{};
    double boxHalfPx{};
    TemporalPrior::Settings prior;  ///< log-odds added near the last detection
    AddedLightSettings change;
    double addedSeedLight{};  ///< added light (B + G + R) that seeds a spot of its own
    /// The classifier; null: spots are measured but none is taken for the dot (fitting).
    std::shared_ptr<const LaserSpotModel> model;

    /// The settings stored in a parameter set (loads vision.laser.learned.model; throws
    /// std::runtime_error when it cannot be read).
    static LearnedLaserSettings fromParameters(const ParameterSet& params);
    /// The same without the model (to fit one).
    static LearnedLaserSettings withoutModel(const ParameterSet& params);
};

/// The learned laser-dot detector: every bright spot (LaserSpotFinder), and every spot of
/// light added to the learnt static scene (AddedLight), is measured for each colour tried and
/// scored by one classifier fitted on the randomised simulation (LaserSpotModel), so that a
/// spot found only across frames passes the same colour and shape tests as one seen in a
/// single frame. The best spot above vision.laser.learned.min_confidence, with the temporal
/// prior's bonus near the last detection, is the dot; the scene is then learnt around it.
class LearnedLaserDetector : public LaserDetectorStage {
public:
    /// Reads the settings (and the model) from the parameter set.
    explicit LearnedLaserDetector(const ParameterSet& params);
    /// A detector with these settings (tests, fitting).
    explicit LearnedLaserDetector(LearnedLaserSettings settings);

    /// "laser-learned".
    std::string name() const override;
    /// Finds the dot. Throws std::invalid_argument for an empty or non-CV_8UC3 image.
    LaserResult detect(const cv::Mat& bgr) override;
    /// Drops the temporal prior and the learnt scene.
    void reset() override;

    /// Every spot of the last detect() call, once per colour tried, best first.
    const std::vector<LaserSpot>& lastSpots() const { return spots_; }

private:
    /// The spots of the frame: its bright spots, and the added light's peaks not among them.
    std::vector<LaserSpot> seedSpots(const cv::Mat& bgr);
    /// Scores `spots_` with the model and the prior, best first.
    void score();
    /// The detection and status for the best spot, or the reason there is none.
    LaserResult decide(int seeds);

    LearnedLaserSettings settings_;
    LaserSpotFinder finder_;
    AddedLight change_;
    cv::Mat addedBlur_, features_;
    std::vector<LaserSpot> spots_;
    TemporalPrior prior_;
};

/// The laser stage vision.laser.detector names: LaserDetector (classic) or
/// LearnedLaserDetector (learned). Throws std::runtime_error when its weights or model
/// cannot be read.
std::unique_ptr<LaserDetectorStage> makeLaserDetector(const ParameterSet& params);

}  // namespace lasergrasp::core
