#pragma once

#include <map>
#include <optional>
#include <string>

#include "sensor/CameraIntrinsics.h"

namespace lasergrasp::core {

/// A source as the user names it: `scheme:location[?key=value&key=value]`, e.g. `sim:demo`,
/// `tum:/data/fr1_desk`, `rosbag:run.bag?rgb=/camera/rgb/image_raw`, `openni2:`.
struct SourceUri {
    std::string scheme;                        ///< sim, video, images, tum, pcd, rosbag, openni2
    std::string location;                      ///< the path or device; may be empty
    std::map<std::string, std::string> query;  ///< options after '?'

    /// Parses `text`; throws SourceError naming the text when it has no known scheme or a
    /// malformed option.
    static SourceUri parse(const std::string& text);
    /// The option `key`, or `fallback` when absent.
    std::string option(const std::string& key, const std::string& fallback = {}) const;
    /// The URI as text again (the form parse() reads).
    std::string text() const;
    /// Intrinsics given as options `fx`, `fy`, `cx`, `cy` (all four), or nullopt when there is
    /// no `fx`; throws SourceError when one is missing or not a number.
    std::optional<CameraIntrinsics> intrinsics() const;
};

/// The schemes parse() knows, with a one-line description each, for the command-line help.
const std::map<std::string, std::string>& sourceSchemes();

}  // namespace lasergrasp::core
