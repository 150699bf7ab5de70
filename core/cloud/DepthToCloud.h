#pragma once

#include "cloud/CloudTypes.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// Organized coloured cloud of a frame in the camera frame (metres), keeping every
/// `stride`-th pixel in each direction; invalid depth gives NaN points, so the cloud stays
/// organized (width = ceil(w / stride)).
CloudXYZRGBConstPtr depthToCloud(const Frame& frame, int stride);

}  // namespace lasergrasp::core
