#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eval/FootageEvaluation.h"
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// A real still photo with its labelled points, as a row group of the photo labels file.
struct LaserPhoto {
    std::filesystem::path file;     ///< absolute (the labels' paths are relative to the data root)
    std::string color;              ///< the pointer's colour: "red" or "green"; "" for no pointer
    double scale = 1.0;             ///< the photo is shrunk by this before detection (a 4K phone
                                    ///< photo seen at about the resolution of a table camera)
    std::vector<cv::Point2f> dots;  ///< laser dots, in the file's own pixels
    std::vector<cv::Point2f> distractors;  ///< red discs and the like that are not a laser
};

/// Reads the photo labels CSV: a header `file,color,scale,kind,x,y`, then one row per point
/// (kind `laser` or `distractor`) or per photo without any (kind `none`, x and y empty). Rows of
/// one file are one photo. `file` is relative to `dataRoot`. Throws std::runtime_error naming
/// the file and line of the first bad row.
std::vector<LaserPhoto> readLaserPhotos(const std::filesystem::path& csv,
                                        const std::filesystem::path& dataRoot);

/// A plain HSV threshold and blob-size rule for the pointer's colour, as a newcomer would write
/// it (hue within 12 of the colour's, saturation >= 80, value >= 200, the largest 8-connected
/// blob of 3 to 400 px): the benchmark's comparison, never the product's detector.
std::optional<cv::Point2f> hsvBaselineDot(const cv::Mat& bgr, const std::string& color);

/// Which detectors the photo benchmark runs.
struct LaserPhotoOptions {
    std::vector<std::string> dotlessSources;  ///< recordings without a pointer (e.g. pcd:mOSD),
                                              ///< scored with a red pointer's settings
    double tilePx = 320.0;                    ///< dot-less tiles cut from each shrunk photo
};

/// Scores of one run of the photo benchmark: per detector a FootageScore over the photos (one
/// frame each, the detector fresh, as stills have no sequence) and dot-less frames: tiles of
/// the shrunk photos away from every dot (distractors kept), and every frame of the dot-less
/// sources.
struct LaserPhotoReport {
    FootageScore pointerColour;  ///< the parameters' detector, vision.laser.color the pointer's
    FootageScore autoColour;     ///< the parameters' detector with vision.laser.color = auto
    FootageScore otherPointerColour;  ///< the other vision.laser.detector, the pointer's colour
    FootageScore otherAutoColour;     ///< the other vision.laser.detector, colour auto
    FootageScore hsvBaseline;         ///< hsvBaselineDot() with the pointer's colour
    /// {"laser_photos": {"pointer_colour", "auto_colour", "other_pointer_colour",
    /// "other_auto_colour", "hsv_baseline" (each a FootageScore, "source" naming it),
    /// "frames_with_a_dot_or_a_detection": [frame, size, dots, distractors, each detector's
    /// detection]}}: a detection on a distractor is a false positive to look at.
    std::string toJson() const;
    std::vector<std::string> perPhotoJson;  ///< one JSON object per frame with a dot or a detection
};

/// Runs the benchmark on `photos` with the detector's parameters `params`.
LaserPhotoReport evaluateLaserPhotos(const std::vector<LaserPhoto>& photos,
                                     const ParameterSet& params, const LaserPhotoOptions& options);

}  // namespace lasergrasp::core
