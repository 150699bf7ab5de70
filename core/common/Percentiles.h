#pragma once

#include <vector>

namespace lasergrasp::core {

/// Percentile (0..100) of a sample by linear interpolation between order statistics; 0 when empty.
double percentile(std::vector<double> values, double pct);

}  // namespace lasergrasp::core
