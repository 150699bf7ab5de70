#include "vision/LaserDetectorStage.h"

#include <cstdio>
#include <stdexcept>

namespace lasergrasp::core {

void requireBgrImage(const cv::Mat& bgr, const std::string& who) {
    if (!bgr.empty() && bgr.type() == CV_8UC3) return;
    throw std::invalid_argument(
        who + ": the image must be 8-bit BGR (CV_8UC3), got " +
        (bgr.empty() ? std::string("an empty image") : "type " + std::to_string(bgr.type())));
}

LaserResult laserFoundAt(const cv::Point2f& centre, float halfSide, double confidence, int channel,
                         int candidates, const std::string& source) {
    Detection d;
    d.laser = true;
    d.score = float(confidence);
    d.source = source;
    d.box = cv::Rect2f(centre.x - halfSide, centre.y - halfSide, 2 * halfSide, 2 * halfSide);
    LaserResult result;
    result.laser = d;
    result.channel = channel;
    result.candidates = candidates;
    result.status = laserFoundStatus(centre, confidence);
    return result;
}

std::string pixelText(const cv::Point2f& p) {
    char text[64];
    std::snprintf(text, sizeof text, "(%.1f, %.1f)", p.x, p.y);
    return text;
}

std::string numberText(double value, const char* format) {
    char text[32];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

std::string laserFoundStatus(const cv::Point2f& centre, double confidence) {
    char text[96];
    std::snprintf(text, sizeof text, "laser at (%.1f, %.1f), confidence %.2f", centre.x, centre.y,
                  confidence);
    return text;
}

}  // namespace lasergrasp::core
