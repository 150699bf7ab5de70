#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "params/ParameterTable.h"
#include "sim/Scene.h"
#include "vision/LaserWeights.h"

namespace lasergrasp::core {

/// Where and how the classical detector's score weights are fitted.
struct LaserFitOptions {
    std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5, 6, 7, 8};  ///< the detection benchmark's
    int framesPerSeed = 1000;
    bool randomCamera = true;  ///< a colour camera and pointer drawn per episode
    /// Seeds whose frames are added with the parameters' camera (the hard cases it shows
    /// plainly: a red dot on the banana, where only the clipping tells it).
    std::vector<std::uint64_t> idealSeeds;
    double hitRadiusPx = 3.0;  ///< a candidate this close to the true dot is the dot
    /// The other candidates together weigh this many times the dots (1: class-balanced). A
    /// false dot sends the arm to the wrong object, a missed frame only delays the lock.
    double falseDotCost = 1.0;
    std::string mergedFrom;  ///< a weights file whose merged set is kept instead of fitted
};

/// The candidates one kind of weights was fitted on.
struct LaserFitCounts {
    int dots = 0;                  ///< candidates at the true dot
    int others = 0;                ///< candidates elsewhere (highlights, red objects, edges)
    double dotsAboveHalf = 0.0;    ///< share of dots the fitted score puts above 0.5
    double othersBelowHalf = 0.0;  ///< share of others it puts below 0.5
};

/// Fitted weights and what they were fitted on.
struct LaserFitResult {
    LaserWeightSet weights;
    LaserFitCounts plain, merged;
    std::string mergedKeptFrom;  ///< options.mergedFrom: the merged set was not fitted
    /// The weights file (schema 1, "about", "provenance", "plain", "merged") that
    /// loadLaserWeights() reads, with `checkedOn` as the provenance's "checked_on".
    std::string toJson(const std::string& checkedOn) const;
};

/// Runs the detection benchmark's frames of every seed through a LaserDetector with `params`
/// (the gates and windows as they will be used), and fits a logistic regression (Newton's
/// method on standardised features, the classes weighed by options.falseDotCost) of "at the
/// true dot" on the features of every candidate that passed the gates, apart for round and
/// merged cores (or keeps the merged set of options.mergedFrom). A merged core's roundness is
/// its highlight's, so its weight stays 0. Throws std::runtime_error when a kind has no dot or
/// no other candidate to fit on, or when options.mergedFrom cannot be read.
LaserFitResult fitLaserWeights(const Scene& scene, const ParameterSet& params,
                               const LaserFitOptions& options);

}  // namespace lasergrasp::core
