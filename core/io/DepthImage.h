#pragma once

#include <opencv2/core.hpp>

namespace lasergrasp::core {

/// Depth units per metre of a TUM RGB-D depth PNG.
inline constexpr double kTumDepthUnitsPerMetre = 5000.0;

/// Metric depth (CV_32FC1, NaN where invalid) from integer depth (CV_16UC1, 0 = invalid) in
/// `unitsPerMetre` (5000 for TUM, 1000 for millimetres).
cv::Mat depthFromUnits(const cv::Mat& units, double unitsPerMetre);
/// Integer depth (CV_16UC1, 0 where invalid or beyond the 16-bit range) from metric depth.
cv::Mat depthToUnits(const cv::Mat& metres, double unitsPerMetre);
/// A colour image as the frames carry it (CV_8UC3 BGR) from grey, BGRA or 16-bit images; an
/// empty Mat when `image` is of a kind it does not know.
cv::Mat toBgr8(const cv::Mat& image);

}  // namespace lasergrasp::core
