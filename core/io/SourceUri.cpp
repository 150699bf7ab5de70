#include "io/SourceUri.h"

#include "io/SourceError.h"

namespace lasergrasp::core {

const std::map<std::string, std::string>& sourceSchemes() {
    static const std::map<std::string, std::string> schemes = {
        {"sim", "sim:demo or sim:SCENE.json, the simulated table (the default)"},
        {"video", "video:FILE, any video OpenCV reads (colour only)"},
        {"images", "images:DIR, PNG/JPEG files sorted by name (colour only)"},
        {"tum", "tum:DIR, a TUM RGB-D sequence (rgb.txt, depth.txt)"},
        {"pcd", "pcd:DIR, a folder of organized XYZRGB(A) PCD files"},
        {"rosbag", "rosbag:FILE[?rgb=TOPIC&depth=TOPIC&info=TOPIC], a ROS 1 bag"},
        {"openni2", "openni2:[DEVICE_URI or FILE.oni], an OpenNI2 camera (Xtion, Kinect v1)"}};
    return schemes;
}

SourceUri SourceUri::parse(const std::string& text) {
    const std::size_t colon = text.find(':');
    SourceUri uri;
    uri.scheme = colon == std::string::npos ? text : text.substr(0, colon);
    if (!sourceSchemes().count(uri.scheme)) {
        std::string known;
        for (const auto& [scheme, description] : sourceSchemes()) known += " " + scheme + ":";
        throw SourceError("'" + text + "': not a source; give one of" + known);
    }
    if (colon == std::string::npos) return uri;
    const std::string rest = text.substr(colon + 1);
    const std::size_t question = rest.find('?');
    uri.location = rest.substr(0, question);
    if (question == std::string::npos) return uri;
    std::size_t start = question + 1;
    while (start <= rest.size()) {
        const std::size_t amp = std::min(rest.find('&', start), rest.size());
        const std::string pair = rest.substr(start, amp - start);
        const std::size_t eq = pair.find('=');
        if (eq == std::string::npos || eq == 0) {
            throw SourceError("'" + text + "': option '" + pair + "' is not key=value");
        }
        uri.query[pair.substr(0, eq)] = pair.substr(eq + 1);
        start = amp + 1;
    }
    return uri;
}

std::string SourceUri::option(const std::string& key, const std::string& fallback) const {
    const auto it = query.find(key);
    return it == query.end() ? fallback : it->second;
}

std::string SourceUri::text() const {
    std::string out = scheme + ":" + location;
    char separator = '?';
    for (const auto& [key, value] : query) {
        out += separator + key + "=" + value;
        separator = '&';
    }
    return out;
}

std::optional<CameraIntrinsics> SourceUri::intrinsics() const {
    if (!query.count("fx")) return std::nullopt;
    auto number = [&](const char* key) {
        try {
            return std::stod(option(key));
        } catch (const std::exception&) {
            throw SourceError(text() + ": option " + key + " is missing or not a number");
        }
    };
    CameraIntrinsics c;
    c.fx = number("fx"), c.fy = number("fy"), c.cx = number("cx"), c.cy = number("cy");
    return c;
}

}  // namespace lasergrasp::core
