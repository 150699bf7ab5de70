#pragma once

#include <cstdint>

namespace lasergrasp::core {

/// Mixes a seed with a stream index (frame number, cycle number) into an independent 64-bit
/// seed, so that draw i of a simulation depends only on (seed, i) and never on the draws before.
/// splitmix64 finaliser: cheap, and neighbouring inputs give unrelated outputs.
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t index) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return z != 0 ? z : 0x2545F4914F6CDD1Dull;  // cv::RNG treats state 0 as "default seed"
}

}  // namespace lasergrasp::core
