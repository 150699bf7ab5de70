#include "sim/HandTremor.h"

#include <cmath>

#include <opencv2/core.hpp>

#include "sim/SeedHash.h"

namespace lasergrasp::core {

HandTremor::HandTremor(std::uint64_t seed, double stdDevDeg) {
    // Relative amplitudes: the slow drift dominates; the physiological tremor is a faint shiver.
    struct Band {
        double loHz, hiHz, weight;
        int count;
    };
    constexpr std::array<Band, 2> kBands = {Band{0.12, 0.7, 1.0, 3}, Band{8.0, 12.0, 0.3, 2}};
    cv::RNG rng(mixSeed(seed, 0x7E3E0u));
    const double stdRad = stdDevDeg * CV_PI / 180.0;
    for (auto& axis : axes_) {
        double variance = 0.0;
        for (const Band& band : kBands) {
            for (int i = 0; i < band.count; ++i) {
                const double amplitude = band.weight * rng.uniform(0.6, 1.0);
                axis.push_back(
                    {amplitude, rng.uniform(band.loHz, band.hiHz), rng.uniform(0.0, 2.0 * CV_PI)});
                variance += amplitude * amplitude / 2.0;  // a sinusoid's variance is A^2 / 2
            }
        }
        const double scale = variance > 0.0 ? stdRad / std::sqrt(variance) : 0.0;
        for (auto& c : axis) c.amplitudeRad = c.amplitudeRad * scale;
    }
}

Eigen::Vector2d HandTremor::offsetRad(double timeS) const {
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    for (int k = 0; k < 2; ++k) {
        for (const auto& c : axes_[k]) {
            offset[k] += c.amplitudeRad * std::sin(2.0 * CV_PI * c.frequencyHz * timeS + c.phase);
        }
    }
    return offset;
}

}  // namespace lasergrasp::core
