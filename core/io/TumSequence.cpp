#include "io/TumSequence.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/JsonInput.h"
#include "common/WholeFile.h"
#include "io/DepthImage.h"
#include "io/FolderFiles.h"
#include "io/ImageFolderSequence.h"
#include "io/SourceError.h"
#include "io/TimePairing.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

namespace {

/// A text file of the sequence, whole (readWholeFile: no FIFO, no file beyond its limit).
std::string readListedFile(const fs::path& file) {
    try {
        return readWholeFile(file);
    } catch (const WholeFileError& e) {
        throw SourceError(file.string() + ": " + e.what());
    }
}

/// The RGB intrinsics the TUM benchmark publishes per Kinect (its "Camera calibration" page).
std::optional<CameraIntrinsics> freiburg(const std::string& name) {
    CameraIntrinsics c;
    if (name.find("freiburg1") != std::string::npos || name == "fr1") {
        c.fx = 517.3, c.fy = 516.5, c.cx = 318.6, c.cy = 255.3;
    } else if (name.find("freiburg2") != std::string::npos || name == "fr2") {
        c.fx = 520.9, c.fy = 521.0, c.cx = 325.1, c.cy = 249.7;
    } else if (name.find("freiburg3") != std::string::npos || name == "fr3") {
        c.fx = 535.4, c.fy = 539.2, c.cx = 320.1, c.cy = 247.6;
    } else {
        return std::nullopt;
    }
    return c;
}

/// The intrinsics by the rules of TumSequence; `unitsPerMetre` from intrinsics.json if given.
CameraIntrinsics tumIntrinsics(const SourceUri& uri, const fs::path& folder,
                               double& unitsPerMetre) {
    const fs::path file = folder / "intrinsics.json";
    if (fs::exists(file)) {
        const std::string text = readListedFile(file);
        try {
            const nlohmann::json j = parseJsonWithin<nlohmann::json>(text);
            CameraIntrinsics c;
            c.fx = j.at("fx").get<double>(), c.fy = j.at("fy").get<double>();
            c.cx = j.at("cx").get<double>(), c.cy = j.at("cy").get<double>();
            unitsPerMetre = j.value("depth_units_per_metre", kTumDepthUnitsPerMetre);
            return c;
        } catch (const std::exception&) {
            throw SourceError(file.string() + ": not a JSON object with numbers fx, fy, cx and cy");
        }
    }
    if (auto given = uri.intrinsics()) return *given;
    const std::string camera = uri.option("camera", fs::absolute(folder).filename().string());
    if (auto c = freiburg(camera)) return *c;
    throw SourceError(folder.string() +
                      ": the camera's intrinsics are unknown; put an intrinsics.json "
                      "({\"fx\":..,\"fy\":..,\"cx\":..,\"cy\":..}) in the folder, or add "
                      "?camera=freiburg1|freiburg2|freiburg3 or ?fx=..&fy=..&cx=..&cy=..");
}

cv::Mat readDepthPng(const fs::path& file, double unitsPerMetre) {
    const cv::Mat raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (raw.empty()) throw SourceError(file.string() + ": not an image OpenCV can read");
    if (raw.type() != CV_16UC1) {
        throw SourceError(file.string() + ": a depth image must be 16-bit, one channel");
    }
    return depthFromUnits(raw, unitsPerMetre);
}

}  // namespace

std::vector<TumEntry> readTumList(const fs::path& file) {
    std::istringstream in(readListedFile(file));
    std::vector<TumEntry> entries;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == line.npos) {
            continue;
        }
        std::istringstream fields(line);
        TumEntry e;
        if (!(fields >> e.timestampS >> e.file) || !std::isfinite(e.timestampS)) {
            throw SourceError(file.string() + ", line " + std::to_string(number) +
                              ": expected 'timestamp file', got '" + line + "'");
        }
        entries.push_back(e);
    }
    std::stable_sort(entries.begin(), entries.end(), [](const TumEntry& a, const TumEntry& b) {
        return a.timestampS < b.timestampS;
    });
    return entries;
}

TumSequence::TumSequence(const SourceUri& uri)
    : folder_(uri.location), depthUnitsPerMetre_(kTumDepthUnitsPerMetre) {
    requireFolder(folder_);
    for (const char* list : {"rgb.txt", "depth.txt"}) {
        if (!fs::exists(folder_ / list)) {
            throw SourceError(folder_.string() + ": no " + list +
                              " (a TUM sequence lists its colour and depth images in rgb.txt "
                              "and depth.txt)");
        }
    }
    const auto rgb = readTumList(folder_ / "rgb.txt");
    const auto depth = readTumList(folder_ / "depth.txt");
    auto times = [](const std::vector<TumEntry>& entries) {
        std::vector<double> t;
        for (const auto& e : entries) t.push_back(e.timestampS);
        return t;
    };
    for (const auto& [c, d] : pairNearestInTime(times(rgb), times(depth), kMaxPairGapS)) {
        pairs_.push_back({rgb[c], depth[d]});
    }
    unpaired_ = rgb.size() - pairs_.size();
    if (pairs_.empty()) {
        throw SourceError(folder_.string() +
                          ": no colour image has a depth image within 20 ms of it");
    }
    intrinsics_ = tumIntrinsics(uri, folder_, depthUnitsPerMetre_);
}

std::string TumSequence::name() const {
    return "tum: " + folder_.string();
}

double TumSequence::timestampS(std::size_t index) const {
    return pairs_.at(index).rgb.timestampS - pairs_.front().rgb.timestampS;
}

std::optional<Frame> TumSequence::read(std::size_t index) {
    const TumPair& pair = pairs_.at(index);
    Frame frame;
    frame.color = readColourImage(folder_ / pair.rgb.file);
    frame.depth = readDepthPng(folder_ / pair.depth.file, depthUnitsPerMetre_);
    if (frame.color.size() != frame.depth.size()) {
        throw SourceError((folder_ / pair.depth.file).string() + ": depth image of another size " +
                          "than its colour image " + pair.rgb.file);
    }
    frame.intrinsics = intrinsics_;
    frame.intrinsics.width = frame.color.cols;
    frame.intrinsics.height = frame.color.rows;
    return frame;
}

}  // namespace lasergrasp::core
