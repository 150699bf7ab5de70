#include "sim/CameraPipeline.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

namespace {

/// The channel (0 = B, 1 = G, 2 = R) a BGGR sensor measures at (x, y): OpenCV's "BG" pattern,
/// named by the second row's second and third pixels.
int bayerChannel(int x, int y) {
    if ((y & 1) == 0) return (x & 1) == 0 ? 2 : 1;
    return (x & 1) == 1 ? 0 : 1;
}

void mosaicAndDemosaic(cv::Mat& bgr) {
    cv::Mat raw(bgr.size(), CV_8UC1);
    for (int y = 0; y < bgr.rows; ++y) {
        const auto* in = bgr.ptr<cv::Vec3b>(y);
        auto* out = raw.ptr<uchar>(y);
        for (int x = 0; x < bgr.cols; ++x) out[x] = in[x][bayerChannel(x, y)];
    }
    cv::cvtColor(raw, bgr, cv::COLOR_BayerBG2BGR);
}

void subsampleChroma(cv::Mat& bgr) {
    cv::Mat ycrcb;
    cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
    std::vector<cv::Mat> planes;
    cv::split(ycrcb, planes);
    for (int c = 1; c < 3; ++c) {
        cv::Mat half;
        cv::resize(planes[c], half, cv::Size((bgr.cols + 1) / 2, (bgr.rows + 1) / 2), 0, 0,
                   cv::INTER_AREA);
        cv::resize(half, planes[c], bgr.size(), 0, 0, cv::INTER_LINEAR);
    }
    cv::merge(planes, ycrcb);
    cv::cvtColor(ycrcb, bgr, cv::COLOR_YCrCb2BGR);
}

void compress(cv::Mat& bgr, int quality) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
    cv::imdecode(bytes, cv::IMREAD_COLOR, &bgr);
}

void addShotNoise(cv::Mat& bgr, double variancePerLevel, cv::RNG& rng) {
    cv::Mat level;
    bgr.convertTo(level, CV_32FC3);
    cv::Mat noise(bgr.size(), CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    cv::Mat sigma;
    cv::sqrt(level * variancePerLevel, sigma);
    level += noise.mul(sigma);
    level.convertTo(bgr, CV_8UC3);
}

}  // namespace

CameraPipelineSettings CameraPipelineSettings::fromParameters(const ParameterSet& p) {
    CameraPipelineSettings s;
    s.bayer = p.get(param::sim_camera_bayer);
    s.chroma420 = p.get(param::sim_camera_chroma_420);
    s.jpegQuality = p.get(param::sim_camera_jpeg_quality);
    s.autoExposure = p.get(param::sim_camera_auto_exposure);
    s.exposureTarget = p.get(param::sim_camera_exposure_target);
    s.exposureRate = p.get(param::sim_camera_exposure_rate);
    s.flickerAmplitude = p.get(param::sim_camera_flicker_amplitude);
    s.flickerHz = p.get(param::sim_camera_flicker_hz);
    s.shotNoise = p.get(param::sim_camera_shot_noise);
    s.exposureS = p.get(param::sim_camera_exposure_ms) / 1000.0;
    return s;
}

CameraPipeline::CameraPipeline(const CameraPipelineSettings& settings, cv::Size size,
                               std::uint64_t seed)
    : settings_(settings) {
    if (settings_.flickerAmplitude <= 0.0 || size.area() == 0) return;
    // A lamp lights a soft round patch of the table somewhere in view, a third of it across.
    cv::RNG rng(seed * 0x9E3779B97F4A7C15ULL + 3);
    const cv::Point2d centre(rng.uniform(0.2, 0.8) * size.width,
                             rng.uniform(0.2, 0.8) * size.height);
    const double sigma = size.width / 6.0;
    cv::Mat patch(size, CV_32FC1);
    for (int y = 0; y < size.height; ++y) {
        auto* row = patch.ptr<float>(y);
        for (int x = 0; x < size.width; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            row[x] = float(std::exp(-0.5 * d2 / (sigma * sigma)));
        }
    }
    cv::merge(std::vector<cv::Mat>{patch, patch, patch}, lampPatch_);
}

double CameraPipeline::expose(cv::Mat& bgr, double timeS) {
    if (settings_.autoExposure) {
        const cv::Scalar mean = cv::mean(bgr);
        const double level = std::max(1.0, (mean[0] + mean[1] + mean[2]) / 3.0);
        const double wanted = std::clamp(settings_.exposureTarget / level, 0.25, 4.0);
        gain_ += settings_.exposureRate * (wanted - gain_);
    }
    if (!lampPatch_.empty() && lampPatch_.size() == bgr.size()) {
        const double swing =
            settings_.flickerAmplitude * std::sin(2.0 * M_PI * settings_.flickerHz * timeS);
        cv::Mat light;
        bgr.convertTo(light, CV_32FC3, gain_);
        light += light.mul(lampPatch_, swing);
        light.convertTo(bgr, CV_8UC3);
    } else if (gain_ != 1.0) {
        bgr.convertTo(bgr, CV_8UC3, gain_);
    }
    return gain_;
}

void CameraPipeline::develop(cv::Mat& bgr, cv::RNG& rng) const {
    if (bgr.empty() || bgr.type() != CV_8UC3) return;
    if (settings_.shotNoise > 0.0) addShotNoise(bgr, settings_.shotNoise, rng);
    if (settings_.bayer) mosaicAndDemosaic(bgr);
    if (settings_.chroma420) subsampleChroma(bgr);
    if (settings_.jpegQuality > 0) compress(bgr, settings_.jpegQuality);
}

}  // namespace lasergrasp::core
