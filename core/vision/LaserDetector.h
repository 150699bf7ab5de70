#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "vision/AddedLight.h"
#include "vision/LaserDetectorStage.h"
#include "vision/LaserWeights.h"
#include "vision/TemporalPrior.h"

namespace lasergrasp::core {

/// The colour of the pointer's light: which BGR channel its halo lifts.
enum class LaserColor { Red, Green, Blue };

/// The tunable values of the classical detector ("vision.laser.*" in the parameter table).
struct LaserDetectorSettings {
    LaserColor color{};
    bool autoColor{};           ///< try red and green, keep whichever explains a spot best
    int coreTint{};             ///< core level = min(L, each other channel + this): see gate()
    int tintedCoreTint{};       ///< a core white only with this tint is a "tinted" core
    int tintedMinCoreLevel{};   ///< the least level (with that tint) of a tinted core
    int minCoreContrast{};      ///< core brighter than its surroundings by this (8-bit levels)
    int minCoreLevel{};         ///< core level at the core centre at least this (near white)
    double minCoreRadiusPx{};   ///< half-contrast radius of the white core
    double maxCoreRadiusPx{};   ///< larger white spots are highlights (or need the merged path)
    int brightSurroundLevel{};  ///< surround this bright (steel, white): relaxed core gates
    double brightMaxCoreRadiusPx{};  ///< largest core radius on such a bright surround
    double windowScalePx{};          ///< sets the size of every window (see LaserDetector)
    double minRoundness{};           ///< share of rays whose core edge is near the median radius
    double minConfidence{};          ///< a candidate below this is no detection
    int maxCandidates{};             ///< bright spots examined per frame, highest contrast first
    double boxHalfPx{};  ///< half side of the laser box; 0: the measured core radius + 1 px
    TemporalPrior::Settings prior;  ///< favour candidates near the last detection
    AddedLightSettings change;      ///< the model of the static scene the dot adds light to
    double minAddedLight{};         ///< least light a candidate adds to the scene (levels, 3 ch.)
    double changeDotLight{};        ///< added light that makes a dot on its own (levels, 3 ch.)
    double changeMaxAreaPx{};       ///< larger added-light blobs are not a dot (hand, object)
    LaserWeightSet weights;         ///< the candidates' fitted score (vision.laser.weights)

    /// The settings stored in a parameter set.
    static LaserDetectorSettings fromParameters(const ParameterSet& params);
};

/// What the detector measured on one bright spot (for tests, tuning and a debug overlay).
struct LaserCandidate {
    cv::Point2f centre;           ///< sub-pixel centre of the core
    LaserColor color{};           ///< the pointer colour it was measured for
    double coreLevel = 0.0;       ///< core level at the centre (8-bit levels, see coreLevelOf)
    double coreContrast = 0.0;    ///< darkest channel at the centre minus surroundLevel
    double surroundLevel = 0.0;   ///< median of the darkest channel at the surround radius
    double coreRadiusPx = 0.0;    ///< median radius where the core falls to half its contrast
    double roundness = 0.0;       ///< share of rays whose half-contrast radius is near that
    double haloMedian = 0.0;      ///< median over rays of the halo evidence (levels)
    double haloUpper = 0.0;       ///< upper quartile of the same
    double saturatedNear = 0.0;   ///< share of rays with the laser channel clipped next to the core
    double saturatedFar = 0.0;    ///< ... clipped next to the core and one halo width further out
    double score = 0.0;           ///< log-odds that this is the dot (prior bonus included)
    double confidence = 0.0;      ///< logistic of the score, 0..1
    bool nearPrior = false;       ///< within the temporal prior's radius of the last detection
    bool mergedCore = false;      ///< the core touches a highlight; centre found from the halo
    bool tintedCore = false;      ///< not white by core_tint, near white by tinted_core_tint
    bool fromAddedLight = false;  ///< found as a blob of light added to the static scene
    double addedLight = -1.0;     ///< peak light added to the scene at the core; -1: no model
    double addedAtCentre = -1.0;  ///< the same, lightly blurred, at the centre itself
    double addedAreaPx = 0.0;     ///< pixels adding at least half that peak around the centre
    bool addedKnown = false;      ///< the learnt scene is known here (addedLight is measured)
    std::string rejection;        ///< why it failed a gate ("too large (3.4 px)"), or ""

    /// Which weights score it.
    LaserCoreKind kind() const {
        return mergedCore   ? LaserCoreKind::Merged
               : tintedCore ? LaserCoreKind::Tinted
                            : LaserCoreKind::Plain;
    }
};

/// The classical laser-dot detector: finds the pointer's saturated white core and checks the
/// coloured halo around it, so that glossy highlights (white, no halo, usually larger and
/// softer) and red objects (red, but no white core, or a pinkish one) are not taken for it.
///
/// 1. Whole image, vectorised: the darkest channel m = min(B, G, R) is high only where all
///    channels are, i.e. on white. A morphological top-hat of m keeps bright structures narrower
///    than the aperture; its local maxima above the contrast threshold whose core level
///    min(L, O1 + t, O2 + t) (laser channel L, the other two O, t = vision.laser.core_tint) is
///    high are the seeds: the core may be white tinted towards the laser's colour, as a camera
///    that clips only the laser's channel, chroma subsampling and shrinking all tint it. A core
///    below that level whose level with the wider tint of vision.laser.tinted_core_tint still
///    reaches vision.laser.tinted_min_core_level (the dot's light on a coloured surface, a camera
///    that clips only L or nothing) is a "tinted" core, scored with its own weights: it looks
///    more like the pinkish highlights of red objects than a white one does.
///    The core's size and contrast are measured on m, so that a bright halo of the laser's colour
///    never counts as core. With the colour "auto" the core level is the larger of red's and
///    green's, and every candidate is measured for both.
/// 2. Per seed, on 16 rays of samples around the T-weighted centre: the median profile of m gives
///    the core's half-contrast radius, contrast and roundness (size and shape gates); the laser
///    channel L and the other two O give the halo evidence, per ray, between d1, where the median
///    of excess = L - max(O) peaks just outside the core, and d2, one halo reach further out:
///      min( gain(L) - gain(O1), gain(L) - gain(O2), gain(L) + 10, gain(maxO) + 20 ),
///    gain(X) = X(d1) - X(d2): the halo must make the ring gain more in L than in each other
///    channel (a white highlight's falloff gains alike in all, even where one of them is clipped,
///    as red on an orange), and not darken it (added light never darkens). Beside a highlight
///    (a merged core, below) the ring crosses the highlight's own light, and only the brightest
///    other channel is compared. Medians over rays ignore the few rays that cross an edge of the
///    surface. Where L is clipped around the core (a red dot on a bright, yellow or red surface)
///    the halo cannot be seen that way, and the share of clipped rays stands in for it.
///    A white region too large or irregular for a core may be a core merged with a highlight
///    (the dot on the glossy mouse or spoon): it is measured again at the white pixel whose
///    surrounding ring is the most laser-coloured, and scored with its own weights.
/// 3. A logistic score of those features and, once the scene is learnt (4.), of the light the
///    candidate adds to it (weights fitted on simulated frames, see the .cpp),
///    plus a bonus near the previous detection (temporal prior), gives the confidence. The best
///    candidate above vision.laser.min_confidence is the dot.
/// 4. Across frames (AddedLight): once the static scene is learnt, a candidate that adds no light
///    to it is a highlight, whatever it looks like; and when no candidate passes, the strongest
///    compact blob of added light is the dot (the dot inside a highlight, on steel). Such a dot,
///    and one whose core merged with a highlight, is centred on the spot of light it adds where
///    the frame did not clip (AddedLight::spotCentre). A scene that moves as a whole switches
///    this off until it is learnt again.
///
/// It needs the camera's own pixels: the paper's saturation lift (Preprocessor) turns white
/// highlights pink and so makes them look like dots (vision.laser.input = raw).
///
/// Every window scales with windowScalePx = s (top-hat aperture 2 round(1.6 s) + 1, rays of
/// ~5.5 s, surround at ~2.3 s), so a close-up camera only needs that and the core radius range
/// changed.
class LaserDetector : public LaserDetectorStage {
public:
    /// Reads vision.laser.* from the parameter set.
    explicit LaserDetector(const ParameterSet& params = ParameterSet());
    /// A detector with these settings (tests, tools).
    explicit LaserDetector(const LaserDetectorSettings& settings);

    /// "laser-classic".
    std::string name() const override;
    /// Finds the dot. Throws std::invalid_argument for an empty or non-CV_8UC3 image.
    LaserResult detect(const cv::Mat& bgr) override;
    /// Drops the temporal prior.
    void reset() override;

    /// Every candidate of the last detect() call, best score first.
    const std::vector<LaserCandidate>& lastCandidates() const { return candidates_; }
    /// The settings in use.
    const LaserDetectorSettings& settings() const { return settings_; }

private:
    /// Dense stage: the top-hat peaks that may be the core, highest first (fills the buffers).
    std::vector<cv::Point> seeds(const cv::Mat& bgr);
    /// Sub-pixel centre of the top-hat peak at `seed`.
    cv::Point2f centreOf(const cv::Mat& topHat, const cv::Point& seed) const;
    /// For a core merged with a highlight: the white pixel near `seed` with the most
    /// laser-coloured surroundings, or nullopt when there is no white pixel.
    std::optional<cv::Point2f> haloCentre(const cv::Mat& bgr, const cv::Mat& white,
                                          const cv::Point& seed, LaserColor color) const;
    /// The core level image of `color` with this tint (see the class comment) into `out`.
    void coreLevelImage(LaserColor color, int tint, cv::Mat& out);
    /// The per-pixel maximum over the colours tried of their core level with this tint.
    void coreLevelOfColours(int tint, cv::Mat& out);
    /// The ray measurements (core, halo) of a candidate centred at `centre`, for one colour;
    /// `merged`: its core touches a highlight.
    LaserCandidate measureAt(const cv::Mat& bgr, const cv::Point2f& centre, LaserColor color,
                             bool merged) const;
    /// measureAt() and score() for every colour tried; the one that explains the spot best.
    LaserCandidate measureBest(const cv::Mat& bgr, const cv::Point2f& centre, bool merged) const;
    /// Why a measured candidate cannot be the dot, or "" when it may be.
    std::string gate(const LaserCandidate& c) const;
    /// Adds the temporal prior's bonus to a candidate near the last detection.
    void applyPrior(LaserCandidate& c) const;
    /// Fills rejection, score (with the temporal prior) and confidence.
    void score(LaserCandidate& c) const;
    /// The strongest blob of light added to the static scene as a candidate, when the scene is
    /// learnt and one is bright enough.
    std::optional<LaserCandidate> addedLightCandidate(const cv::Mat& bgr);
    /// The blurred added light at a pixel (0 outside the image or before the scene is learnt).
    double blurredAddedAt(const cv::Point2f& p) const;
    /// Centres a dot whose core merged with a highlight, or that only its added light showed,
    /// on the spot of light it adds (AddedLight::spotCentre), once the scene is learnt.
    void centreOnAddedLight(LaserCandidate& c) const;
    /// The detection and status for the best candidate, or the reason there is none.
    LaserResult decide();

    LaserDetectorSettings settings_;
    std::vector<LaserColor> colors_;  ///< the colours tried: the set one, or red and green
    int topHatAperture_;
    int rayLength_;       ///< samples per ray, 0 .. rayLength_-1 px from the centre
    int surroundPx_;      ///< radius where the core's surroundings are measured
    int centroidPx_;      ///< radius of the window that refines the centre
    cv::Mat rayOffsetX_;  ///< CV_32FC1 rays x samples: offsets of the ray samples
    cv::Mat rayOffsetY_;
    std::vector<cv::Point> annulus_;  ///< pixel offsets of the ring haloCentre() sums
    std::vector<LaserCandidate> candidates_;
    // Per-frame working images, kept between frames so that their memory is reused.
    cv::Mat channels_[3], white_, tinted_, seedLevel_, otherTinted_, topHat_, bright_, strong_,
        mask_, opening_, brightSurround_, faint_;
    std::vector<cv::Point> points_;
    AddedLight change_;
    cv::Mat addedBlur_;
    TemporalPrior prior_;
    std::optional<cv::Point2f> lastAddedBlob_;  ///< the last frame's strongest added light
};

/// The channel index (0 = B, 1 = G, 2 = R) a laser of this colour lifts most.
int laserChannel(LaserColor color);
/// The colour "green" or "blue" names; red for anything else ("red", and "auto"'s first).
LaserColor laserColorNamed(const std::string& name);
/// "red", "green", "blue".
std::string laserColorName(LaserColor color);
/// The features the weights score (LaserFeatures' order); the added light is capped at 300
/// levels and counts only where the learnt scene is known.
LaserFeatures laserFeaturesOf(const LaserCandidate& c);
/// The core level of one pixel for a pointer of this colour: min(L, O1 + tint, O2 + tint).
float coreLevelOf(const cv::Vec3f& bgr, LaserColor color, int tint);

}  // namespace lasergrasp::core
