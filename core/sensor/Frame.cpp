#include "sensor/Frame.h"

namespace lasergrasp::core {

bool Frame::isValid() const {
    const cv::Size size(intrinsics.width, intrinsics.height);
    const bool colorOk = !color.empty() && color.type() == CV_8UC3 && color.size() == size;
    const bool depthOk = depth.empty() || (depth.type() == CV_32FC1 && depth.size() == size);
    return colorOk && depthOk;
}

}  // namespace lasergrasp::core
