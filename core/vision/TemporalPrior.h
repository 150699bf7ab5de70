#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// The temporal prior both laser detectors share (vision.laser.prior.*): a hand holds the dot
/// near where it was last found, so a spot there is favoured until `frames` frames in a row
/// have no detection.
class TemporalPrior {
public:
    /// The vision.laser.prior.* rows.
    struct Settings {
        bool enabled{};     ///< favour spots near the last detection
        double radiusPx{};  ///< how far the dot may move between frames
        double bonus{};     ///< added to the log-odds of a spot near it
        int frames{};       ///< frames without a detection before the prior is dropped

        static Settings fromParameters(const ParameterSet& params);
    };

    TemporalPrior() = default;
    explicit TemporalPrior(Settings settings) : settings_(settings) {}

    /// Whether `p` lies within the radius of the last detection (enabled or not).
    bool near(const cv::Point2f& p) const;
    /// Whether a spot at `p` gets the bonus: the prior is enabled and `p` is near().
    bool favours(const cv::Point2f& p) const { return settings_.enabled && near(p); }
    /// The log-odds bonus of a favoured spot.
    double bonus() const { return settings_.bonus; }
    /// The dot was found at `p`.
    void found(const cv::Point2f& p);
    /// A frame without a detection: the prior is dropped after `frames` of them in a row.
    void missed();
    /// Forgets the last detection.
    void reset();

private:
    Settings settings_;
    std::optional<cv::Point2f> last_;
    int misses_ = 0;
};

}  // namespace lasergrasp::core
