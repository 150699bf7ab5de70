#include "common/Percentiles.h"

#include <algorithm>
#include <cmath>

namespace lasergrasp::core {

double percentile(std::vector<double> values, double pct) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const double rank = std::clamp(pct, 0.0, 100.0) / 100.0 * (values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(rank));
    const auto hi = std::min(lo + 1, values.size() - 1);
    const double t = rank - lo;
    return values[lo] * (1.0 - t) + values[hi] * t;
}

}  // namespace lasergrasp::core
