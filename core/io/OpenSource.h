#pragma once

#include <memory>
#include <string>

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

/// The URI of a recording the user picked in a file dialog: a folder is `tum:` (with rgb.txt),
/// `pcd:` (with .pcd files) or `images:`; a file is `rosbag:` (.bag), `openni2:` (.oni) or
/// `video:`.
std::string sourceUriForPath(const std::string& path);

/// Whether this build reads ROS bags (LASERGRASP_WITH_ROS).
bool rosbagSupported();

}  // namespace lasergrasp::core
