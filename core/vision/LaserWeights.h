#pragma once

#include <array>
#include <optional>
#include <string>

namespace lasergrasp::core {

/// Logistic weights of one kind of laser candidate: score = sum(weight * feature) + bias.
struct LaserWeights {
    double haloMedian = 0.0;  ///< per level
    double haloUpper = 0.0;   ///< per level
    double roundness = 0.0;
    double saturatedNear = 0.0;
    double saturatedFar = 0.0;
    double addedKnown = 0.0;  ///< when the learnt scene is known at the candidate
    double addedLight = 0.0;  ///< per level of light it adds to that scene (capped)
    double bias = 0.0;
};

/// A candidate's scored features, in this order: halo median, halo upper, roundness, saturated
/// near, saturated far, added known (0 or 1), added light (see laserFeaturesOf()).
using LaserFeatures = std::array<double, 7>;
/// sum(weight * feature) + bias.
double laserScore(const LaserWeights& w, const LaserFeatures& features);
/// Weights in the order of LaserFeatures, and a bias.
LaserWeights laserWeightsOf(const LaserFeatures& weights, double bias);

/// The kinds of laser candidate that have weights of their own.
enum class LaserCoreKind { Plain, Merged, Tinted };
/// Every kind, in the order of the weights file.
inline constexpr std::array<LaserCoreKind, 3> kLaserCoreKinds{
    LaserCoreKind::Plain, LaserCoreKind::Merged, LaserCoreKind::Tinted};
/// "plain", "merged", "tinted": the kind's key in the weights file.
std::string laserCoreKindName(LaserCoreKind kind);
/// The kind a weights file key names, or nullopt.
std::optional<LaserCoreKind> laserCoreKindNamed(const std::string& name);

/// The classical detector's fitted weights: for a round core, for a core merged with a
/// highlight (whose roundness is the highlight's) and for a tinted core (white only with
/// vision.laser.tinted_core_tint), with where they were fitted.
struct LaserWeightSet {
    LaserWeights plain;
    LaserWeights merged;
    LaserWeights tinted;
    std::string provenance;  ///< what data, which seeds (the file's "provenance", as text)

    /// The weights of one kind.
    LaserWeights& of(LaserCoreKind kind);
    const LaserWeights& of(LaserCoreKind kind) const;
};

/// Reads a weights file (resources/models/laser-classic-weights.json: schema 1, "plain",
/// "merged" and "tinted" with every weight a finite number; "added_known" and "added_light"
/// may be absent, as 0, in files that predate them). Throws std::runtime_error naming the
/// file and the problem. Files are read once per path and cached.
LaserWeightSet loadLaserWeights(const std::string& path);

}  // namespace lasergrasp::core
