#pragma once

#include <memory>

#include "io/SourceUri.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// How a recording plays once opened (see PlaybackControl).
struct PlaybackOptions {
    double speed = 0.0;  ///< 1 = real time, 0 = as fast as frames are taken
    bool loop = false;
};

/// Opens a camera or a recording: every scheme of SourceUri but `sim:`, which the apps build
/// from the simulation library. Throws SourceError naming the file or device and the problem.
std::unique_ptr<FrameSource> openSource(const SourceUri& uri, const PlaybackOptions& options);

/// Whether this build reads ROS bags (LASERGRASP_WITH_ROS).
bool rosbagSupported();

}  // namespace lasergrasp::core
