#include "vision/Preprocessor.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

Preprocessor::Preprocessor(const ParameterSet& params)
    : medianEnabled_(params.get(param::vision_preprocess_median_enabled)),
      medianKernel_(params.get(param::vision_preprocess_median_kernel) | 1),  // odd sizes only
      saturationEnabled_(params.get(param::vision_preprocess_saturation_enabled)),
      saturationLut_(1, 256, CV_8UC1) {
    const int weakMax = params.get(param::vision_preprocess_weak_saturation_max);
    const int boost = params.get(param::vision_preprocess_saturation_boost);
    for (int s = 0; s < 256; ++s) {
        const bool weak = s > 0 && s < weakMax;
        saturationLut_.at<uchar>(s) = static_cast<uchar>(weak ? std::min(255, s + boost) : s);
    }
}

cv::Mat Preprocessor::apply(const cv::Mat& bgr) const {
    cv::Mat out;
    if (medianEnabled_ && medianKernel_ > 1) {
        cv::medianBlur(bgr, out, medianKernel_);
    } else {
        out = bgr.clone();
    }
    if (!saturationEnabled_) return out;
    cv::Mat hsv;
    cv::cvtColor(out, hsv, cv::COLOR_BGR2HSV);
    std::vector<cv::Mat> channels;
    cv::split(hsv, channels);
    cv::LUT(channels[1], saturationLut_, channels[1]);
    cv::merge(channels, hsv);
    cv::cvtColor(hsv, out, cv::COLOR_HSV2BGR);
    return out;
}

}  // namespace lasergrasp::core
