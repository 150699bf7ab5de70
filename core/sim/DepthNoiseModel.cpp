#include "sim/DepthNoiseModel.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lasergrasp::core {

SensorNoiseSettings SensorNoiseSettings::fromParameters(const ParameterSet& params) {
    SensorNoiseSettings s;
    s.depthNoise = params.getBool("sim.noise.enabled");
    s.sigmaZ0Mm = params.getDouble("sim.noise.sigma_z0_mm");
    s.sigmaZ2Mm = params.getDouble("sim.noise.sigma_z2_mm");
    s.quantizationMm = params.getDouble("sim.noise.quantization_mm");
    s.edgeJumpM = params.getDouble("sim.noise.edge_jump_m");
    s.edgeInvalidPx = params.getInt("sim.noise.edge_invalid_px");
    s.minDepthM = params.getDouble("sim.depth.min_m");
    s.maxDepthM = params.getDouble("sim.depth.max_m");
    s.obliqueDeg = params.getDouble("sim.noise.oblique_deg");
    s.obliqueDropout = params.getDouble("sim.noise.oblique_dropout");
    s.colorSigma = params.getDouble("sim.color.noise_sigma");
    return s;
}

namespace {
constexpr std::size_t kColorNoiseBankSize = std::size_t(1) << 21;  ///< > 640 x 480 x 3 values
}  // namespace

DepthNoiseModel::DepthNoiseModel(SensorNoiseSettings settings) : settings_(settings) {
    if (settings_.colorSigma > 0.0) {
        auto bank = std::make_shared<std::vector<std::int16_t>>(kColorNoiseBankSize);
        cv::Mat view(1, int(bank->size()), CV_16SC1, bank->data());
        cv::RNG rng(0xC0105EEDu);
        rng.fill(view, cv::RNG::NORMAL, 0.0, settings_.colorSigma);
        colorNoiseBank_ = std::move(bank);
    }
}

double DepthNoiseModel::sigmaAt(double zM) const {
    return 1e-3 * (settings_.sigmaZ0Mm + settings_.sigmaZ2Mm * zM * zM);
}

DepthNoiseModel DepthNoiseModel::withSettings(const SensorNoiseSettings& settings) const {
    if (settings.colorSigma != settings_.colorSigma) return DepthNoiseModel(settings);
    DepthNoiseModel model = *this;
    model.settings_ = settings;
    return model;
}

cv::Mat DepthNoiseModel::edgeShadowMask(const cv::Mat& ideal) const {
    cv::Mat mask = cv::Mat::zeros(ideal.size(), CV_8UC1);
    const int n = settings_.edgeInvalidPx;
    if (n <= 0) return mask;
    const float jump = float(settings_.edgeJumpM);
    const int w = ideal.cols;
    const int h = ideal.rows;
    // NaN compares false, so a surface next to "nothing" is no edge: that side is invalid anyway.
    auto markRow = [&](int y, int from, int to) {
        uchar* m = mask.ptr<uchar>(y);
        for (int x = std::max(0, from); x <= std::min(w - 1, to); ++x) m[x] = 1;
    };
    auto markColumn = [&](int x, int from, int to) {
        for (int y = std::max(0, from); y <= std::min(h - 1, to); ++y) mask.at<uchar>(y, x) = 1;
    };
    for (int y = 0; y < h; ++y) {
        const float* z = ideal.ptr<float>(y);
        const float* below = y + 1 < h ? ideal.ptr<float>(y + 1) : nullptr;
        for (int x = 0; x < w; ++x) {
            if (x + 1 < w) {
                if (z[x + 1] - z[x] > jump) markRow(y, x + 1, x + n);
                if (z[x] - z[x + 1] > jump) markRow(y, x - n + 1, x);
            }
            if (below) {
                if (below[x] - z[x] > jump) markColumn(x, y + 1, y + n);
                if (z[x] - below[x] > jump) markColumn(x, y - n + 1, y);
            }
        }
    }
    return mask;
}

cv::Mat DepthNoiseModel::applyDepth(const cv::Mat& idealDepth, const cv::Mat& cosIncidence,
                                    cv::RNG& rng) const {
    if (idealDepth.type() != CV_32FC1) {
        throw std::invalid_argument("DepthNoiseModel: ideal depth must be CV_32FC1");
    }
    if (!cosIncidence.empty() &&
        (cosIncidence.type() != CV_32FC1 || cosIncidence.size() != idealDepth.size())) {
        throw std::invalid_argument(
            "DepthNoiseModel: incidence image must be CV_32FC1 of the depth image's size");
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float minZ = float(settings_.minDepthM);
    const float maxZ = float(settings_.maxDepthM);
    cv::Mat out = idealDepth.clone();
    if (settings_.depthNoise) {
        const cv::Mat shadow = edgeShadowMask(idealDepth);
        cv::Mat gauss(idealDepth.size(), CV_32FC1);
        rng.fill(gauss, cv::RNG::NORMAL, 0.0, 1.0);
        const float a = float(1e-3 * settings_.sigmaZ0Mm);
        const float b = float(1e-3 * settings_.sigmaZ2Mm);
        const float q = float(1e-3 * settings_.quantizationMm);
        // Below a micrometre a step is finer than float resolution at metres (and z / q could
        // overflow cvRound's int).
        const bool quantize = q >= 1e-6f;
        const float cosStart = float(std::cos(settings_.obliqueDeg * CV_PI / 180.0));
        const float dropout = float(settings_.obliqueDropout);
        const bool grazing = !cosIncidence.empty() && dropout > 0.0f && cosStart > 0.0f;
        for (int y = 0; y < out.rows; ++y) {
            float* z = out.ptr<float>(y);
            const float* g = gauss.ptr<float>(y);
            const uchar* s = shadow.ptr<uchar>(y);
            const float* c = grazing ? cosIncidence.ptr<float>(y) : nullptr;
            for (int x = 0; x < out.cols; ++x) {
                if (!std::isfinite(z[x]) || s[x]) {
                    z[x] = nan;
                    continue;
                }
                // The dropout ramps from 0 at the start angle to its maximum at grazing incidence;
                // the uniform draw happens only for such pixels, in scan order (deterministic).
                if (c && c[x] < cosStart &&
                    rng.uniform(0.0f, 1.0f) < dropout * (1.0f - c[x] / cosStart)) {
                    z[x] = nan;
                    continue;
                }
                float noisy = z[x] + (a + b * z[x] * z[x]) * g[x];
                if (quantize) noisy = float(cvRound(noisy / q)) * q;
                z[x] = noisy;
            }
        }
    }
    for (int y = 0; y < out.rows; ++y) {
        float* z = out.ptr<float>(y);
        for (int x = 0; x < out.cols; ++x) {
            if (!(z[x] >= minZ && z[x] <= maxZ)) z[x] = nan;  // also keeps NaN as NaN
        }
    }
    return out;
}

void DepthNoiseModel::applyColor(cv::Mat& color, cv::RNG& rng) const {
    if (!colorNoiseBank_ || color.empty()) return;
    if (color.type() != CV_8UC3) {
        throw std::invalid_argument("DepthNoiseModel: colour image must be CV_8UC3");
    }
    const std::size_t values = color.total() * 3;
    cv::Mat noise;
    if (values <= colorNoiseBank_->size() && color.isContinuous()) {
        const int offset = rng.uniform(0, int(colorNoiseBank_->size() - values) + 1);
        // Read-only use of the shared bank: cv::add does not write its second operand.
        noise = cv::Mat(color.size(), CV_16SC3,
                        const_cast<std::int16_t*>(colorNoiseBank_->data() + offset));
    } else {  // an image larger than the bank: fresh draws
        noise.create(color.size(), CV_16SC3);
        rng.fill(noise, cv::RNG::NORMAL, 0.0, settings_.colorSigma);
    }
    cv::add(color, noise, color, cv::noArray(), CV_8UC3);
}

}  // namespace lasergrasp::core
