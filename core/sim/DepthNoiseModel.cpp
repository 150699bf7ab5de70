#include "sim/DepthNoiseModel.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace lasergrasp::core {

SensorNoiseSettings SensorNoiseSettings::fromParameters(const ParameterSet& params) {
    SensorNoiseSettings s;
    s.depthNoise = params.get(param::sim_noise_enabled);
    s.sigmaZ0Mm = params.get(param::sim_noise_sigma_z0_mm);
    s.sigmaZ2Mm = params.get(param::sim_noise_sigma_z2_mm);
    s.quantizationMm = params.get(param::sim_noise_quantization_mm);
    s.edgeJumpM = params.get(param::sim_noise_edge_jump_m);
    s.edgeInvalidPx = params.get(param::sim_noise_edge_invalid_px);
    s.minDepthM = params.get(param::sim_depth_min_m);
    s.maxDepthM = params.get(param::sim_depth_max_m);
    s.obliqueDeg = params.get(param::sim_noise_oblique_deg);
    s.obliqueDropout = params.get(param::sim_noise_oblique_dropout);
    s.colorSigma = params.get(param::sim_color_noise_sigma);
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
    const double jump = settings_.edgeJumpM;
    // Along each axis: the difference of neighbours a (first) and b (second). b - a > jump marks
    // b and the n - 1 pixels after it; a - b > jump marks a and the n - 1 before it. NaN
    // compares false, so a surface next to "nothing" is no edge: that side is invalid anyway.
    // Whole-image OpenCV operations (vectorised) rather than a loop over pixels.
    auto markAlong = [&](bool columns) {
        const int length = columns ? ideal.cols : ideal.rows;
        if (length < 2) return;
        auto span = [columns](const cv::Mat& m, int from, int to) {
            return columns ? m.colRange(from, to) : m.rowRange(from, to);
        };
        const cv::Mat diff = span(ideal, 1, length) - span(ideal, 0, length - 1);
        const cv::Mat farAfter = diff > jump;    // at index i: pixel i + 1 is far
        const cv::Mat farBefore = diff < -jump;  // at index i: pixel i is far
        for (int k = 0; k < n && k < length - 1; ++k) {
            cv::Mat after = span(mask, 1 + k, length);
            cv::bitwise_or(after, span(farAfter, 0, length - 1 - k), after);
            cv::Mat before = span(mask, 0, length - 1 - k);
            cv::bitwise_or(before, span(farBefore, k, length - 1), before);
        }
    };
    markAlong(true);
    markAlong(false);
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
    cv::Mat invalid;
    cv::compare(idealDepth, idealDepth, invalid, cv::CMP_NE);  // NaN: no surface
    cv::Mat out;
    if (settings_.depthNoise) {
        // Whole-image operations: NaN pixels compute garbage that the mask discards.
        cv::Mat gauss(idealDepth.size(), CV_32FC1);
        rng.fill(gauss, cv::RNG::NORMAL, 0.0, 1.0);
        cv::Mat sigma;
        cv::multiply(idealDepth, idealDepth, sigma, 1e-3 * settings_.sigmaZ2Mm);
        sigma += 1e-3 * settings_.sigmaZ0Mm;
        cv::multiply(sigma, gauss, sigma);
        cv::add(idealDepth, sigma, out);
        // Below a micrometre a step is finer than float resolution at metres.
        const double q = 1e-3 * settings_.quantizationMm;
        if (q >= 1e-6) {
            cv::Mat steps;
            out.convertTo(steps, CV_32S, 1.0 / q);  // rounds to nearest, saturates
            steps.convertTo(out, CV_32F, q);
        }
        invalid |= edgeShadowMask(idealDepth);
        const float cosStart = float(std::cos(settings_.obliqueDeg * CV_PI / 180.0));
        const float dropout = float(settings_.obliqueDropout);
        if (!cosIncidence.empty() && dropout > 0.0f && cosStart > 0.0f) {
            // Ramps from 0 at the start angle to the maximum at grazing incidence; the uniform
            // draws happen only for such pixels, in scan order, so they stay deterministic.
            for (int y = 0; y < out.rows; ++y) {
                const float* c = cosIncidence.ptr<float>(y);
                uchar* bad = invalid.ptr<uchar>(y);
                for (int x = 0; x < out.cols; ++x) {
                    if (c[x] < cosStart && !bad[x] &&
                        rng.uniform(0.0f, 1.0f) < dropout * (1.0f - c[x] / cosStart)) {
                        bad[x] = 255;
                    }
                }
            }
        }
    } else {
        out = idealDepth.clone();
    }
    invalid |= out < settings_.minDepthM;
    invalid |= out > settings_.maxDepthM;
    out.setTo(std::numeric_limits<float>::quiet_NaN(), invalid);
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
