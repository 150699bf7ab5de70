#pragma once

#include <string>

namespace lasergrasp::core {

/// Logistic weights of one kind of laser candidate: score = sum(weight * feature) + bias.
struct LaserWeights {
    double haloMedian = 0.0;  ///< per level
    double haloUpper = 0.0;   ///< per level
    double roundness = 0.0;
    double saturatedNear = 0.0;
    double saturatedFar = 0.0;
    double bias = 0.0;
};

/// The classical detector's fitted weights: for a round core, and for a core merged with a
/// highlight (whose roundness is the highlight's), with where they were fitted.
struct LaserWeightSet {
    LaserWeights plain;
    LaserWeights merged;
    std::string provenance;  ///< what data, which seeds (the file's "provenance", as text)
};

/// Reads a weights file (resources/models/laser-classic-weights.json: schema 1, "plain" and
/// "merged" with every weight a finite number). Throws std::runtime_error naming the file and
/// the problem. Files are read once per path and cached.
LaserWeightSet loadLaserWeights(const std::string& path);

}  // namespace lasergrasp::core
