#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// A person's label of one frame of a recording: is the dot there, and where.
struct LaserLabel {
    bool visible = false;
    cv::Point2f pixel;
    std::optional<int> object;  ///< the object the user means (its id), when labelled
};

/// labels.csv: a header `frame,visible,x,y[,object]`, then one line per labelled frame (frame
/// = the source's frame index from 0; visible 0/1; x, y in pixels, ignored when not visible).
/// Throws std::runtime_error naming the file and line of the first bad line.
std::map<std::uint64_t, LaserLabel> readLaserLabels(const std::filesystem::path& file);
/// Writes labels in the same format (the labelling aid saves with it).
void writeLaserLabels(const std::filesystem::path& file,
                      const std::map<std::uint64_t, LaserLabel>& labels);

/// Laser figures of the pipeline on labelled footage, every frame in sequence as live.
struct FootageScore {
    std::string source;
    int frames = 0;                  ///< frames the source gave
    int labelled = 0;                ///< ... with a label
    int visible = 0;                 ///< labelled with the dot
    int dotless = 0;                 ///< labelled without it
    int detections = 0;              ///< detections on labelled frames
    int hits4 = 0, hits8 = 0;        ///< detections within 4 (8) px of the labelled dot: the frames
                                     ///< the dot is found in, and the correct detections
    int falseOnDotless = 0;          ///< detections on dot-less frames
    std::vector<double> pxErrors;    ///< per visible frame with a detection
    std::vector<double> msPerFrame;  ///< pre-processing + laser, per frame
    std::string error;               ///< why the source stopped early, if it did

    /// {"laser_recall", "laser_precision" (4 px), "laser_recall_8px", "laser_precision_8px",
    /// "fp_rate", "px_error_p50", "ms_per_frame_p50", "ms_per_frame_p95", counts...}.
    std::string toJson() const;
};

/// Runs the app's pipeline on every frame of `source` in order (no frame dropped) and scores
/// its laser detections against `labels`.
FootageScore evaluateFootage(FrameSource& source, const std::map<std::uint64_t, LaserLabel>& labels,
                             const ParameterSet& params);

}  // namespace lasergrasp::core
