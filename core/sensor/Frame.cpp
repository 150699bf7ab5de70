#include "sensor/Frame.h"

namespace lasergrasp::core {

bool Frame::isValid() const {
    const cv::Size size(intrinsics.width, intrinsics.height);
    return !color.empty() && !depth.empty() && color.type() == CV_8UC3 &&
           depth.type() == CV_32FC1 && color.size() == size && depth.size() == size;
}

}  // namespace lasergrasp::core
