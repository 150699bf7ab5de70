#pragma once

#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "sensor/CameraIntrinsics.h"

namespace lasergrasp::core {

/// One registered RGB-D frame as it leaves a FrameSource. Treated as immutable once published.
struct Frame {
    cv::Mat color;  ///< CV_8UC3, BGR
    cv::Mat depth;  ///< CV_32FC1, metres along the optical axis, NaN where invalid
    CameraIntrinsics intrinsics;
    double timestampS = 0.0;  ///< seconds since the source started
    std::uint64_t sequence = 0;

    /// Whether both images are present and of the intrinsics' size.
    bool isValid() const;
};

/// Frames cross threads as shared immutable values.
using FramePtr = std::shared_ptr<const Frame>;

}  // namespace lasergrasp::core
