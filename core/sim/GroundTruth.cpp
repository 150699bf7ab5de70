#include "sim/GroundTruth.h"

#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

std::vector<cv::Point> interiorPixels(const GroundTruth& truth, int id) {
    std::vector<cv::Point> points;
    if (truth.labels.empty()) return points;
    cv::Mat inner;
    cv::erode(truth.labels == id, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    if (cv::countNonZero(inner) > 0) cv::findNonZero(inner, points);
    return points;
}

}  // namespace lasergrasp::core
