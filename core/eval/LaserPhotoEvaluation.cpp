#include "eval/LaserPhotoEvaluation.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/WholeFile.h"
#include "io/ImageFolderSequence.h"
#include "io/LaserLabels.h"
#include "io/OpenSource.h"
#include "vision/LearnedLaserDetector.h"

namespace lasergrasp::core {

namespace {

double number(const std::string& text, const std::string& where) {
    std::size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(value)) {
        throw std::runtime_error(where + ": '" + text + "' is not a number");
    }
    return value;
}

/// One frame the benchmark shows a detector: a shrunk photo or a dot-less tile or frame.
struct PhotoFrame {
    std::string name;
    cv::Mat bgr;
    std::string color;                     ///< the pointer's ("" on dot-less frames: red settings)
    std::vector<cv::Point2f> dots;         ///< in bgr's pixels; empty: dot-less
    std::vector<cv::Point2f> distractors;  ///< in bgr's pixels: to see a detection taken there
};

/// The points of `points` inside `area`, in its own pixels.
std::vector<cv::Point2f> pointsIn(const std::vector<cv::Point2f>& points, const cv::Rect& area) {
    std::vector<cv::Point2f> inside;
    for (const cv::Point2f& p : points) {
        if (cv::Rect2f(area).contains(p)) inside.push_back(p - cv::Point2f(area.tl()));
    }
    return inside;
}

cv::Mat shrink(const cv::Mat& image, double scale) {
    if (scale == 1.0) return image;
    cv::Mat out;
    cv::resize(image, out, {}, scale, scale, cv::INTER_AREA);
    return out;
}

/// The photo shrunk, and its tiles that lie at least a dot's reach away from every dot.
void addPhotoFrames(const LaserPhoto& photo, double tilePx, std::vector<PhotoFrame>& frames) {
    const cv::Mat bgr = shrink(readColourImage(photo.file), photo.scale);
    std::vector<cv::Point2f> dots, distractors;
    for (const cv::Point2f& d : photo.dots) dots.push_back(d * float(photo.scale));
    for (const cv::Point2f& d : photo.distractors) distractors.push_back(d * float(photo.scale));
    const std::string name = photo.file.filename().string();
    frames.push_back({name, bgr, photo.color, dots, distractors});
    if (dots.empty()) return;
    constexpr float kDotReachPx = 16.0f;
    const int tile = int(tilePx);
    for (int y = 0; y + tile <= bgr.rows; y += tile) {
        for (int x = 0; x + tile <= bgr.cols; x += tile) {
            const cv::Rect2f reach(float(x) - kDotReachPx, float(y) - kDotReachPx,
                                   float(tile) + 2 * kDotReachPx, float(tile) + 2 * kDotReachPx);
            const bool clear = std::none_of(
                dots.begin(), dots.end(), [&](const cv::Point2f& d) { return reach.contains(d); });
            if (!clear) continue;
            const cv::Rect area(x, y, tile, tile);
            frames.push_back({name + " tile " + std::to_string(x) + "," + std::to_string(y),
                              bgr(area).clone(),
                              photo.color,
                              {},
                              pointsIn(distractors, area)});
        }
    }
}

void addSourceFrames(const std::string& uri, std::vector<PhotoFrame>& frames) {
    const auto source = openSource(SourceUri::parse(uri), PlaybackOptions{});
    while (const auto frame = source->grab()) {
        frames.push_back(
            {uri + " #" + std::to_string(frame->sequence), frame->color.clone(), "", {}, {}});
    }
    if (!source->lastError().empty()) {
        throw std::runtime_error(uri + ": " + source->lastError());
    }
}

using DotFinder = std::function<std::optional<cv::Point2f>(const PhotoFrame&)>;

/// Adds one frame's outcome to a score, and returns the detection (for the per-photo table).
std::optional<cv::Point2f> scoreFrame(const PhotoFrame& frame, const DotFinder& find,
                                      FootageScore& score) {
    const auto start = std::chrono::steady_clock::now();
    const auto found = find(frame);
    score.msPerFrame.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    ++score.frames;
    ++score.labelled;
    score.detections += found ? 1 : 0;
    if (frame.dots.empty()) {
        ++score.dotless;
        score.falseOnDotless += found ? 1 : 0;
        return found;
    }
    ++score.visible;
    if (!found) return found;
    double error = 1e9;
    for (const cv::Point2f& d : frame.dots) error = std::min(error, double(cv::norm(*found - d)));
    score.pxErrors.push_back(error);
    score.hits4 += error <= 4.0 ? 1 : 0;
    score.hits8 += error <= 8.0 ? 1 : 0;
    return found;
}

/// The detector of `params` with vision.laser.color from `colourOf(frame)`, fresh per frame.
DotFinder detectorFinder(const ParameterSet& params,
                         std::function<std::string(const PhotoFrame&)> colourOf) {
    auto detectors = std::make_shared<std::map<std::string, std::unique_ptr<LaserDetectorStage>>>();
    return [=](const PhotoFrame& frame) -> std::optional<cv::Point2f> {
        const std::string colour = colourOf(frame);
        auto it = detectors->find(colour);
        if (it == detectors->end()) {
            ParameterSet p = params;
            p.set(param::vision_laser_color, colour);
            it = detectors->emplace(colour, makeLaserDetector(p)).first;
        }
        it->second->reset();
        const LaserResult r = it->second->detect(frame.bgr);
        if (!r.laser) return std::nullopt;
        return r.laser->centre();
    };
}

nlohmann::json pointJson(const std::optional<cv::Point2f>& p) {
    if (!p) return nullptr;
    return {std::round(p->x * 10.0) / 10.0, std::round(p->y * 10.0) / 10.0};
}

}  // namespace

std::vector<LaserPhoto> readLaserPhotos(const std::filesystem::path& csv,
                                        const std::filesystem::path& dataRoot) {
    std::istringstream in;
    try {
        in.str(readWholeFile(csv));
    } catch (const WholeFileError& e) {
        throw std::runtime_error(csv.string() + ": cannot read the photo labels: " + e.what());
    }
    std::vector<LaserPhoto> photos;
    std::map<std::string, std::size_t> index;
    std::string line;
    bool header = true;
    for (int lineNo = 1; std::getline(in, line); ++lineNo) {
        if (line.empty() || line[0] == '#') continue;
        const std::string where = csv.string() + ":" + std::to_string(lineNo);
        const auto c = splitCsvRow(line);
        if (header) {
            if (line != "file,color,scale,kind,x,y") {
                throw std::runtime_error(where + ": the header must be file,color,scale,kind,x,y");
            }
            header = false;
            continue;
        }
        if (c.size() != 6) throw std::runtime_error(where + ": expected 6 cells");
        if (c[1] != "" && c[1] != "red" && c[1] != "green") {
            throw std::runtime_error(where + ": colour '" + c[1] + "' is not red, green or empty");
        }
        const double scale = number(c[2], where);
        if (!(scale > 0.0 && scale <= 1.0))
            throw std::runtime_error(where + ": scale not in (0, 1]");
        auto [it, added] = index.emplace(c[0], photos.size());
        if (added) {
            std::error_code ec;
            if (!std::filesystem::is_regular_file(dataRoot / c[0], ec))
                throw std::runtime_error(where + ": " + (dataRoot / c[0]).string() + " not found");
            photos.push_back({dataRoot / c[0], c[1], scale, {}, {}});
        }
        LaserPhoto& photo = photos[it->second];
        if (photo.color != c[1] || photo.scale != scale) {
            throw std::runtime_error(where + ": colour or scale differ from the file's first row");
        }
        if (c[3] == "none") continue;
        const cv::Point2f p(labelCoordinate(c[4], where, "x"), labelCoordinate(c[5], where, "y"));
        if (c[3] == "laser") {
            photo.dots.push_back(p);
        } else if (c[3] == "distractor") {
            photo.distractors.push_back(p);
        } else {
            throw std::runtime_error(where + ": kind '" + c[3] +
                                     "' is not laser, distractor or none");
        }
    }
    if (header) throw std::runtime_error(csv.string() + ": no header row");
    if (photos.empty()) throw std::runtime_error(csv.string() + ": no photo is labelled");
    return photos;
}

std::optional<cv::Point2f> hsvBaselineDot(const cv::Mat& bgr, const std::string& color) {
    cv::Mat hsv, mask, lowHues;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    // OpenCV's hue runs 0..180: red sits at both ends, green at 60.
    if (color == "green") {
        cv::inRange(hsv, cv::Scalar(48, 80, 200), cv::Scalar(72, 255, 255), mask);
    } else {
        cv::inRange(hsv, cv::Scalar(0, 80, 200), cv::Scalar(12, 255, 255), lowHues);
        cv::inRange(hsv, cv::Scalar(168, 80, 200), cv::Scalar(180, 255, 255), mask);
        mask |= lowHues;
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
    int best = 0, bestArea = 0;
    for (int i = 1; i < n; ++i) {
        const int area = stats.at<int>(i, cv::CC_STAT_AREA);
        if (area >= 3 && area <= 400 && area > bestArea) {
            best = i;
            bestArea = area;
        }
    }
    if (best == 0) return std::nullopt;
    return cv::Point2f(float(centroids.at<double>(best, 0)), float(centroids.at<double>(best, 1)));
}

LaserPhotoReport evaluateLaserPhotos(const std::vector<LaserPhoto>& photos,
                                     const ParameterSet& params, const LaserPhotoOptions& options) {
    std::vector<PhotoFrame> frames;
    for (const LaserPhoto& photo : photos) addPhotoFrames(photo, options.tilePx, frames);
    for (const std::string& uri : options.dotlessSources) addSourceFrames(uri, frames);

    const auto pointerColour = [](const PhotoFrame& f) {
        return f.color.empty() ? "red" : f.color;
    };
    const auto autoColour = [](const PhotoFrame&) { return "auto"; };
    const std::string own = params.get(param::vision_laser_detector);
    ParameterSet otherParams = params;
    const std::string other = own == "classic" ? "learned" : "classic";
    otherParams.set(param::vision_laser_detector, other);
    const DotFinder set = detectorFinder(params, pointerColour);
    const DotFinder automatic = detectorFinder(params, autoColour);
    const DotFinder otherSet = detectorFinder(otherParams, pointerColour);
    const DotFinder otherAutomatic = detectorFinder(otherParams, autoColour);
    const DotFinder hsv = [&](const PhotoFrame& f) {
        return hsvBaselineDot(f.bgr, pointerColour(f));
    };

    LaserPhotoReport report;
    report.pointerColour.source = "LaserGrasp (" + own + "), colour set to the pointer's";
    report.autoColour.source = "LaserGrasp (" + own + "), colour auto";
    report.otherPointerColour.source = "LaserGrasp (" + other + "), colour set to the pointer's";
    report.otherAutoColour.source = "LaserGrasp (" + other + "), colour auto";
    report.hsvBaseline.source = "HSV threshold + blob size (baseline)";
    for (const PhotoFrame& frame : frames) {
        const auto a = scoreFrame(frame, set, report.pointerColour);
        const auto b = scoreFrame(frame, automatic, report.autoColour);
        const auto c = scoreFrame(frame, hsv, report.hsvBaseline);
        const auto d = scoreFrame(frame, otherSet, report.otherPointerColour);
        const auto e = scoreFrame(frame, otherAutomatic, report.otherAutoColour);
        if (frame.dots.empty() && frame.distractors.empty() && !(a || b || c || d || e)) continue;
        const auto pointsJson = [](const std::vector<cv::Point2f>& points) {
            nlohmann::json list = nlohmann::json::array();
            for (const cv::Point2f& p : points) list.push_back(pointJson(p));
            return list;
        };
        report.perPhotoJson.push_back(nlohmann::json{
            {"frame", frame.name},
            {"size", {frame.bgr.cols, frame.bgr.rows}},
            {"dots", pointsJson(frame.dots)},
            {"distractors", pointsJson(frame.distractors)},
            {"pointer_colour", pointJson(a)},
            {"auto_colour", pointJson(b)},
            {"other_pointer_colour", pointJson(d)},
            {"other_auto_colour", pointJson(e)},
            {"hsv_baseline",
             pointJson(c)}}.dump());
    }
    return report;
}

std::string LaserPhotoReport::toJson() const {
    nlohmann::json frames = nlohmann::json::array();
    for (const std::string& f : perPhotoJson) frames.push_back(nlohmann::json::parse(f));
    const nlohmann::json j = {
        {"laser_photos",
         {{"pointer_colour", nlohmann::json::parse(pointerColour.toJson())},
          {"auto_colour", nlohmann::json::parse(autoColour.toJson())},
          {"other_pointer_colour", nlohmann::json::parse(otherPointerColour.toJson())},
          {"other_auto_colour", nlohmann::json::parse(otherAutoColour.toJson())},
          {"hsv_baseline", nlohmann::json::parse(hsvBaseline.toJson())},
          {"frames_with_a_dot_or_a_detection", frames}}}};
    return j.dump(2);
}

}  // namespace lasergrasp::core
