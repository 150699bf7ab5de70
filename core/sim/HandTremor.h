#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lasergrasp::core {

/// The slight, smooth wandering of a hand-held pointer: on each of two axes perpendicular to the
/// beam, a sum of sinusoids with seeded random frequencies and phases (slow drift of a few tenths
/// of a hertz plus a weaker 8-12 Hz physiological tremor). A function of time alone, so frame i
/// needs no history and consecutive frames move a little, as a real hand does.
class HandTremor {
public:
    /// Tremor whose angle has the given standard deviation per axis (degrees).
    HandTremor(std::uint64_t seed, double stdDevDeg);

    /// Angular offsets of the beam (radians, two perpendicular axes) at a time in seconds.
    Eigen::Vector2d offsetRad(double timeS) const;

private:
    struct Component {
        double amplitudeRad;
        double frequencyHz;
        double phase;
    };
    std::array<std::vector<Component>, 2> axes_;
};

}  // namespace lasergrasp::core
