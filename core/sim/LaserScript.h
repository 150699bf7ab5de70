#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "params/ParameterTable.h"
#include "sim/LaserPointer.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// Timing of the scripted laser path ("sim.laser.script_*" in the parameter table).
struct LaserScriptSettings {
    int sweepFrames{};  ///< moving from the previous object to the next, across the table
    int dwellFrames{};  ///< resting on an object
    int offFrames{};    ///< switched off after some dwells

    /// The settings stored in a parameter set.
    static LaserScriptSettings fromParameters(const ParameterSet& params);
};

/// A scripted user for tests and benchmarks: visits the objects one after another in a seeded
/// random order (every object once per cycle), sweeping across the table to each, dwelling on
/// it, and after about one dwell in three switching the pointer off for a while. The aim of
/// frame i is computed directly from (scene, settings, seed, i), without history.
class LaserScript {
public:
    /// A script over the scene's objects (or over four table points when it has none).
    LaserScript(const Scene& scene, LaserScriptSettings settings, std::uint64_t seed);

    /// The aim for frame i.
    LaserAim aimAt(std::uint64_t frame) const;

    /// Frames of one visit (sweep, dwell, then off or a longer dwell).
    std::uint64_t visitFrames() const;

private:
    struct Target {
        Eigen::Vector3d pointWorld;
        int objectId;
    };
    /// The target of visit v.
    const Target& targetOfVisit(std::uint64_t visit) const;
    /// The seeded visiting order (target indices) of one cycle.
    std::vector<int> cycleOrder(std::uint64_t cycle) const;

    std::vector<Target> targets_;
    LaserScriptSettings settings_;
    std::uint64_t seed_;
};

}  // namespace lasergrasp::core
