#include "vision/LaserDetectorStage.h"

#include <cstdio>

namespace lasergrasp::core {

std::string laserFoundStatus(const cv::Point2f& centre, double confidence) {
    char text[96];
    std::snprintf(text, sizeof text, "laser at (%.1f, %.1f), confidence %.2f", centre.x, centre.y,
                  confidence);
    return text;
}

}  // namespace lasergrasp::core
