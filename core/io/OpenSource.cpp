#include "io/OpenSource.h"

#include <filesystem>

#include "io/ImageFolderSequence.h"
#include "io/OpenNI2Source.h"
#include "io/PcdFolderSequence.h"
#include "io/Playback.h"
#include "io/SourceError.h"
#include "io/TumSequence.h"
#include "io/VideoSequence.h"
#ifdef LASERGRASP_WITH_ROS
#include "io/ros/RosbagSequence.h"
#endif

namespace lasergrasp::core {

namespace {

double rateOption(const SourceUri& uri) {
    try {
        const double fps = std::stod(uri.option("fps", "30"));
        if (fps > 0) return fps;
    } catch (const std::exception&) {
    }
    throw SourceError(uri.text() + ": option fps must be a positive number");
}

std::unique_ptr<FrameSequence> openSequence(const SourceUri& uri) {
    if (uri.location.empty() && uri.scheme != "openni2") {
        throw SourceError(uri.scheme + ": give a path, e.g. " + uri.scheme + ":/data/recording");
    }
    if (uri.scheme == "video") return std::make_unique<VideoSequence>(uri.location);
    if (uri.scheme == "images") {
        return std::make_unique<ImageFolderSequence>(uri.location, rateOption(uri));
    }
    if (uri.scheme == "tum") return std::make_unique<TumSequence>(uri);
    if (uri.scheme == "pcd") {
        return std::make_unique<PcdFolderSequence>(uri.location, rateOption(uri));
    }
    if (uri.scheme == "rosbag") {
#ifdef LASERGRASP_WITH_ROS
        return std::make_unique<RosbagSequence>(uri);
#else
        throw SourceError(
            "rosbag: this build has no ROS support (install librosbag-dev and "
            "libsensor-msgs-dev, then build again)");
#endif
    }
    throw SourceError(uri.text() + ": not a recording this build opens");
}

}  // namespace

std::unique_ptr<FrameSource> openSource(const SourceUri& uri, const PlaybackOptions& options) {
    if (uri.scheme == "sim") throw SourceError("sim: is opened by the simulation, not here");
    if (uri.scheme == "openni2") return std::make_unique<OpenNI2Source>(uri.location);
    auto playback = std::make_unique<Playback>(openSequence(uri), options.speed);
    playback->setLoop(options.loop);
    return playback;
}

std::string sourceUriForPath(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code error;
    if (fs::is_directory(path, error)) {
        if (fs::exists(fs::path(path) / "rgb.txt", error)) return "tum:" + path;
        for (const auto& entry : fs::directory_iterator(path, error)) {
            if (entry.path().extension() == ".pcd") return "pcd:" + path;
        }
        return "images:" + path;
    }
    const std::string ext = fs::path(path).extension().string();
    if (ext == ".bag") return "rosbag:" + path;
    if (ext == ".oni") return "openni2:" + path;
    return "video:" + path;
}

bool rosbagSupported() {
#ifdef LASERGRASP_WITH_ROS
    return true;
#else
    return false;
#endif
}

}  // namespace lasergrasp::core
