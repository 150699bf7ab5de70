#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/ObjectKind.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// One frame of a caregiver turning an object by hand: the object's turn from its initial
/// placement and, while the hand holds it, the hand's angle about the axis.
struct HandTurnFrame {
    double yawRad = 0.0;
    std::optional<double> handAngleRad;
};

/// How a caregiver turns an object through k views without a turntable, at 30 frames a second:
/// a still start; per view, the hand comes in, turns the object by an uneven amount (the target
/// 360°/k off by up to 4°) and leaves, and the object rests 20-35 frames. The first turn stops
/// half-way and goes on, the second overshoots by 18° and comes back, as a person following the
/// hints would; the rest are drawn by `seed`.
std::vector<HandTurnFrame> handTurnScript(int k, std::uint64_t seed);

/// What writeHandTurnedRecording() wrote.
struct HandTurnedReport {
    std::string folder;
    std::string object;
    int frames = 0;
    std::vector<double> restYawsRad;  ///< the turn of each rest, in order (the truth)
    std::string toJson() const;
};

/// Renders handTurnScript(k, seed) of the demo scene's object of `kind` on the simulated
/// turntable, the hand as an occluder (makeHandMesh()), into a TUM folder `out` that `tum:`
/// reads, with truth/turns.csv (frame, time, turn, hand) beside it, which `tum:` never reads.
/// Throws SourceError when the folder cannot be written.
HandTurnedReport writeHandTurnedRecording(ObjectKind kind, int k, std::uint64_t seed,
                                          const std::filesystem::path& out,
                                          const ParameterSet& params);

}  // namespace lasergrasp::core
