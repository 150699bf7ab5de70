#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// The tunable values of the added-light model ("vision.laser.change.*").
struct AddedLightSettings {
    bool enabled{};
    double riseRate{};         ///< share of a brightening the background takes on per frame
    double fallRate{};         ///< share of a darkening it takes on per frame
    int guardPx{};             ///< no brightening learnt this close to the detected dot
    int readyFrames{};         ///< steady frames needed before the model is trusted
    int changedLevel{};        ///< added light (sum of 3 channels) that counts a pixel as changed
    double maxChangedShare{};  ///< more changed pixels than this: the scene itself moved
    int clippedLevel{};        ///< a channel this bright may have clipped under the camera's noise
    bool followGain{};         ///< rescale the background when the image is scaled
    int gainCellPx{};          ///< width of the cells the gain is measured in (0: one gain)

    /// The settings stored in a parameter set.
    static AddedLightSettings fromParameters(const ParameterSet& params);
};

/// What the camera sees that the static scene does not: a background of the scene, kept as a
/// slowly rising, quickly falling envelope of the frames, and per pixel the light added to it
/// (the sum over B, G, R of how much the frame is brighter than the background).
///
/// A laser pointer only adds light, and the hand holding it never keeps it still, while a
/// glossy highlight stays where it is as long as the camera and the lights do. So a highlight
/// adds nothing and the dot adds its whole core, even where the two overlap and no single-frame
/// test can tell them apart (the dot inside the highlight of an orange, on a steel fork). The
/// dot itself is kept out of the background by not learning any brightening near it; when the
/// dot leaves, the quick fall forgets what it lit.
///
/// A dot already there when the model starts (or starts again) is in its first background: the
/// pixels around the dot detected in that frame stay unknown until the dot leaves them, and no
/// candidate there can be called static (knownNear()).
///
/// A change that scales the image (auto exposure, gain, a flickering or dimmed light) is
/// followed: the background is scaled by the frame's gain before the added light is measured,
/// so that neither the step nor the dot present during it blinds the model. The gain is the
/// median ratio of frame to background in each cell of a coarse grid, blended between the cells,
/// because a lamp flickering on one part of the table scales only that part.
/// When more than a small share of the image changed after that (the camera moved, a new
/// scene), the model says it is not ready and learns again; the detector then works on the
/// single frame alone, as before the model existed. Written by hand: OpenCV's background
/// subtractors (MOG2, KNN) model a foreground that may be darker or brighter and have no notion
/// of light that is only ever added, which is what makes this one immune to the dot's own
/// shadowless ghost.
class AddedLight {
public:
    /// A model that has seen no frame.
    explicit AddedLight(
        const AddedLightSettings& settings = AddedLightSettings::fromParameters(ParameterSet()));

    /// Measures the light `bgr` adds to the background learnt from the frames before it.
    /// Throws std::invalid_argument for an empty or non-CV_8UC3 image.
    void measure(const cv::Mat& bgr);
    /// Learns the frame last measured into the background, except any brightening within
    /// guardPx of `dot`.
    void learn(const std::optional<cv::Point2f>& dot);
    /// Forgets the background.
    void reset();

    /// Whether the last measure() can be trusted: enabled, enough steady frames, and the scene
    /// did not change as a whole.
    bool ready() const { return ready_; }
    /// Added light (CV_32FC1, levels summed over the 3 channels) of the last measure().
    const cv::Mat& added() const { return added_; }
    /// The largest added light within `radius` px of `p` (0 outside the image or when empty).
    double peakNear(const cv::Point2f& p, int radius) const;
    /// Whether the background within `radius` px of `p` was learnt without the dot on it.
    bool knownNear(const cv::Point2f& p, int radius) const;
    /// The centre, within `searchPx` of `start`, of the round Gaussian spot of `sigma` px and
    /// `colour` (share of its light per B, G, R channel) that best explains the light the last
    /// frame adds there, leaving out every channel the frame may have clipped (clippedLevel: on
    /// steel, on an orange or in a highlight the dot's core and inner halo clip, and their
    /// added light says nothing of where the dot is). Hand-written: a least-squares fit of one
    /// spot on a 1 px, then 1/4 px grid, too small a problem for a general optimiser.
    cv::Point2f spotCentre(const cv::Point2f& start, double sigma, int searchPx,
                           const cv::Vec3f& colour) const;
    /// The light the last frame adds within `radius` px of `p`, summed per B, G, R channel over
    /// the pixels where no channel may have clipped and channel `roomIn` had room to rise in the
    /// background (a clipped core, or a red dot on an orange, says nothing of its colour).
    cv::Vec3f addedColourNear(const cv::Point2f& p, int radius, int roomIn) const;
    /// Share of the last frame's 4 x 4 pixel blocks that changed (their mean added at least
    /// changedLevel).
    double changedShare() const { return changedShare_; }

private:
    /// The median ratio of the frame to the background over a sparse grid of lit, unclipped
    /// pixels and channels, per cell of gainCellPx (CV_32FC1; a cell with too few samples, or
    /// within noise of the whole image's gain, takes that): an exposure or gain step, or a
    /// flickering light, scales the image.
    cv::Mat cellGains();
    /// Scales the background by cellGains(), blended bilinearly between the cells' centres.
    void scaleBackgroundByGain();
    /// Fills added_ for the frame last measured and returns its changedShare().
    double measureAdded();
    /// Starts the background again from the frame last measured.
    void restart();
    /// Marks the dot's surroundings unknown in a first background; elsewhere, the dot has left.
    void forgetUnknownAway(const std::optional<cv::Point2f>& dot);

    AddedLightSettings settings_;
    cv::Mat background_;  ///< CV_32FC3
    cv::Mat frame_;       ///< the frame last measured (CV_8UC3)
    cv::Mat added_;
    cv::Mat gainField_;   ///< CV_32FC1: the gain per pixel, blended from cellGains()
    std::vector<float> ratios_;  ///< one cell's samples for cellGains(), kept for its memory
    cv::Mat unknown_, guard_;  ///< CV_8UC1: background not learnt without the dot; guard disc
    bool started_ = false;     ///< the background was (re)started from the last frame measured
    bool relearnt_ = false;    ///< ... and so holds nothing to learn from it
    int steadyFrames_ = 0;
    double changedShare_ = 0.0;
    bool ready_ = false;
};

}  // namespace lasergrasp::core
