#pragma once

#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "sensor/CameraIntrinsics.h"

namespace lasergrasp::core {

/// One registered RGB-D frame as it leaves a FrameSource. Treated as immutable once published.
/// Colour-only sources (a video, a folder of images) leave `depth` empty.
struct Frame {
    cv::Mat color;  ///< CV_8UC3, BGR
    cv::Mat depth;  ///< CV_32FC1, metres along the optical axis, NaN where invalid; may be empty
    CameraIntrinsics intrinsics;
    double timestampS = 0.0;  ///< seconds since the source started
    std::uint64_t sequence = 0;

    /// Whether the colour image, and the depth image when there is one, are of the intrinsics'
    /// size and type.
    bool isValid() const;
    /// Whether the frame has a depth image (the 3D stages run only then).
    bool hasDepth() const { return !depth.empty(); }
};

/// Frames cross threads as shared immutable values.
using FramePtr = std::shared_ptr<const Frame>;

}  // namespace lasergrasp::core
