#pragma once

#include <array>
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
    std::vector<LaserCoreKind> kept;  ///< kinds whose weights are kept from keptFrom, not fitted
    std::string keptFrom;             ///< a weights file (needed when `kept` is not empty)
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
    std::array<LaserFitCounts, kLaserCoreKinds.size()> counts;  ///< per kind (fitted ones)
    std::vector<LaserCoreKind> kept;  ///< options.kept: not fitted, copied from keptFrom
    std::string keptFrom;
    /// What the weights of this kind were fitted on.
    const LaserFitCounts& of(LaserCoreKind kind) const { return counts.at(int(kind)); }
    /// Whether this kind was kept rather than fitted.
    bool wasKept(LaserCoreKind kind) const;
    /// The weights file (schema 1, "about", "provenance", one set per kind) that
    /// loadLaserWeights() reads, with `checkedOn` as the provenance's "checked_on".
    std::string toJson(const std::string& checkedOn) const;
};

/// Runs the detection benchmark's frames of every seed through a LaserDetector with `params`
/// (the gates and windows as they will be used), and fits a logistic regression (Newton's
/// method on standardised features, the classes weighed by options.falseDotCost) of "at the
/// true dot" on the features of every candidate that passed the gates, apart for each kind
/// (round, merged and tinted cores), or keeps the sets of options.kept from options.keptFrom.
/// A merged core's roundness is its highlight's, so its weight stays 0. Throws
/// std::runtime_error when a fitted kind has no dot or no other candidate to fit on, or when
/// options.keptFrom cannot be read.
LaserFitResult fitLaserWeights(const Scene& scene, const ParameterSet& params,
                               const LaserFitOptions& options);

}  // namespace lasergrasp::core
