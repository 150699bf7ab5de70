#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "params/ParameterTable.h"
#include "sim/Scene.h"
#include "vision/LaserSpotModel.h"

namespace lasergrasp::core {

/// Where and how the learned laser detector's classifier is fitted.
struct LaserSpotFitOptions {
    std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5, 6, 7, 8};  ///< the detection benchmark's
    int framesPerSeed = 1000;
    double hitRadiusPx = 3.0;     ///< a spot this close to the true dot is the dot
    double ignoreRadiusPx = 6.0;  ///< ... and one a little farther (its halo's peaks) is left out
    double otherShare = 0.3;      ///< share of the other spots kept (the rest are alike)
    int rounds = 2;               ///< fits; each after the first runs with the model before
    int trees = 200;              ///< weak trees of the boosting
    int depth = 3;                ///< depth of each tree
    /// Real frames (organized PCD files or images) the simulated camera paints dots on, for
    /// what the simulated table never shows: lamps, windows, print, real highlights. They must
    /// not be among the frames the benchmarks score.
    std::vector<std::string> realBackgrounds;
    int backgroundEpisodes = 40;  ///< episodes per real frame: a view, a camera, maybe a dot
    int episodeFrames = 15;       ///< frames per such episode (the added light needs a few)
};

/// A fitted model and what it was fitted on.
struct LaserSpotFitResult {
    std::shared_ptr<const LaserSpotModel> model;
    int dots = 0;                  ///< spots at the true dot (last round)
    int others = 0;                ///< other spots kept (last round)
    double dotsAboveHalf = 0.0;    ///< share of those dots the model puts above 0.5
    double othersBelowHalf = 0.0;  ///< share of the others it puts below 0.5
    double seconds = 0.0;          ///< the whole fit, rendering included

    /// The "fit" object of the model file (JSON text).
    std::string fitJson() const;
};

/// Runs the detection benchmark's frames of every seed, a colour camera and pointer drawn per
/// episode (randomiseCamera) and the detector's colour set to the episode's pointer, through a
/// LearnedLaserDetector, labels each spot it measured by its distance to the true dot, and
/// fits boosted trees (Gentle AdaBoost, the classes weighed equally) on them. The first round
/// runs without a model, so the learnt scene takes no guard around the dot; later rounds run
/// with the model of the round before, so that the added-light features are those the detector
/// will see. Each of options.realBackgrounds adds episodes of its own: a random crop, scale and
/// flip of the frame with 0-4 static highlights painted on it, a camera drawn as for the
/// simulation, and in three episodes of four a dot painted through that camera where the hand
/// holds it. Throws std::runtime_error when
/// there is no dot or no other spot to fit on, or a background cannot be read.
LaserSpotFitResult fitLaserSpotModel(const Scene& scene, const ParameterSet& params,
                                     const LaserSpotFitOptions& options);

}  // namespace lasergrasp::core
