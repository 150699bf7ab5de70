#include "io/TimePairing.h"

#include <algorithm>
#include <cmath>

namespace lasergrasp::core {

std::vector<std::pair<std::size_t, std::size_t>> pairNearestInTime(
    const std::vector<double>& colourS, const std::vector<double>& depthS, double maxGapS) {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t c = 0; c < colourS.size(); ++c) {
        const auto after = std::lower_bound(depthS.begin(), depthS.end(), colourS[c]);
        auto best = depthS.end();
        auto gap = [&](auto it) { return std::abs(*it - colourS[c]); };
        if (after != depthS.end()) best = after;
        if (after != depthS.begin() && (best == depthS.end() || gap(after - 1) < gap(best))) {
            best = after - 1;
        }
        if (best != depthS.end() && gap(best) <= maxGapS) {
            pairs.emplace_back(c, std::size_t(best - depthS.begin()));
        }
    }
    return pairs;
}

}  // namespace lasergrasp::core
