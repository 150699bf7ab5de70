#pragma once

#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/AddedLight.h"
#include "vision/LaserDetector.h"

namespace lasergrasp::core {

/// The number of features the learned detector measures on a spot (laserSpotFeatureNames()).
inline constexpr int kLaserSpotFeatureCount = 37;
/// What the learned detector measures on one spot, in the order of laserSpotFeatureNames().
using LaserSpotFeatures = std::array<float, kLaserSpotFeatureCount>;
/// The features' names, as the model file lists them: a model fitted on other features is
/// refused rather than fed these.
const std::array<const char*, kLaserSpotFeatureCount>& laserSpotFeatureNames();

/// One bright spot the learned detector examined.
struct LaserSpot {
    cv::Point2f centre;           ///< sub-pixel centre (top-hat weighted)
    LaserColor color{};           ///< the pointer colour its features were measured for
    float topHat = 0.0f;          ///< white top-hat of B + G + R at the seed (levels)
    bool fromAddedLight = false;  ///< seeded by the light it adds to the learnt scene
    LaserSpotFeatures features{};
    double confidence = 0.0;  ///< the classifier's, with the temporal prior; 0..1
    bool nearPrior = false;   ///< within the prior's radius of the last detection
};

/// Finds the bright spots of a frame and measures them, for any camera: nothing here assumes
/// that the dot clips, or clips in all channels. A laser dot is a small spot brighter than its
/// surroundings; what tells it from a highlight, a lamp or a red object is how its light rises
/// in each channel towards its centre (the laser's own channel most, the others by the
/// camera's cross-talk and clipping), how small and round it is, and whether it adds light to
/// the learnt static scene. Those are the features; a classifier fitted on the randomised
/// simulation (LaserSpotModel) weighs them. Channels are named relative to the pointer's
/// colour (laser channel L, then the other two in a fixed order), so one model serves red and
/// green pointers.
class LaserSpotFinder {
public:
    /// Which spots are examined: the compact top-hat (the smaller of the row and column
    /// white top-hats) of B + G + R at least `contrast` (levels), the `limit` strongest.
    struct SeedLimits {
        int contrast{};  ///< levels of B + G + R a seed needs
        int limit{};     ///< seeds at most, strongest first
    };

    explicit LaserSpotFinder(SeedLimits limits);

    /// The centres of the frame's compact bright spots, strongest first, at most one within
    /// 3 px of another. Throws std::invalid_argument for an empty or non-CV_8UC3 image.
    std::vector<LaserSpot> spots(const cv::Mat& bgr);
    /// A spot at `centre` (seeded elsewhere, e.g. by added light), with its top-hat.
    LaserSpot spotAt(const cv::Point2f& centre) const;
    /// The features of `spot` in `bgr` (the frame last passed to spots()) for a pointer of
    /// each of `colors`, in their order; `added`: the added-light model, or nullptr.
    std::vector<LaserSpotFeatures> measure(const cv::Mat& bgr, const LaserSpot& spot,
                                           const std::vector<LaserColor>& colors,
                                           const AddedLight* added) const;

private:
    struct PatchStats;
    /// The per-channel profile, clipping and shape of the patch around `centre`.
    PatchStats patchStats(const cv::Mat& bgr, const cv::Point2f& centre) const;
    /// The seeds: compact_'s strongest local maxima, at most one within 3 px of another.
    std::vector<cv::Point> strongestPeaks();

    SeedLimits limits_;
    cv::Mat aperture_;  ///< the square top-hat's structuring element (the top_hat feature)
    cv::Mat rowAperture_, columnAperture_;
    cv::Mat wide_, sum_, topHat_, rowTopHat_, compact_, dilated_, peaks_, strong_;
    std::vector<cv::Point> points_;
    // Per-spot working memory, kept between spots so that it is reused.
    mutable cv::Mat patch_, contrast_;
    mutable std::array<std::vector<float>, 3> outerRing_;
};

}  // namespace lasergrasp::core
