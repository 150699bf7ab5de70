#include "io/DepthImage.h"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

cv::Mat depthFromUnits(const cv::Mat& units, double unitsPerMetre) {
    cv::Mat metres;
    units.convertTo(metres, CV_32FC1, 1.0 / unitsPerMetre);
    metres.setTo(std::numeric_limits<float>::quiet_NaN(), units == 0);
    return metres;
}

cv::Mat depthToUnits(const cv::Mat& metres, double unitsPerMetre) {
    cv::Mat units(metres.size(), CV_16UC1);
    const double maxUnits = std::numeric_limits<std::uint16_t>::max();
    for (int v = 0; v < metres.rows; ++v) {
        const float* in = metres.ptr<float>(v);
        auto* out = units.ptr<std::uint16_t>(v);
        for (int u = 0; u < metres.cols; ++u) {
            const double scaled = std::round(double(in[u]) * unitsPerMetre);
            const bool valid = std::isfinite(scaled) && scaled > 0 && scaled <= maxUnits;
            out[u] = valid ? std::uint16_t(scaled) : std::uint16_t(0);
        }
    }
    return units;
}

cv::Mat toBgr8(const cv::Mat& image) {
    cv::Mat eight = image;
    if (image.depth() == CV_16U) image.convertTo(eight, CV_8U, 1.0 / 257.0);
    if (eight.depth() != CV_8U) return {};
    cv::Mat bgr;
    switch (eight.channels()) {
        case 1:
            cv::cvtColor(eight, bgr, cv::COLOR_GRAY2BGR);
            break;
        case 3:
            bgr = eight;
            break;
        case 4:
            cv::cvtColor(eight, bgr, cv::COLOR_BGRA2BGR);
            break;
        default:
            return {};
    }
    return bgr;
}

}  // namespace lasergrasp::core
