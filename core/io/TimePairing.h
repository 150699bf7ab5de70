#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace lasergrasp::core {

/// Pairs each colour time with the nearest depth time within `maxGapS`, as {colour index,
/// depth index}; colour times without a depth time that near are left out. `depthS` must be
/// sorted. (The association of TUM's associate.py, per colour image.)
std::vector<std::pair<std::size_t, std::size_t>> pairNearestInTime(
    const std::vector<double>& colourS, const std::vector<double>& depthS, double maxGapS);

}  // namespace lasergrasp::core
