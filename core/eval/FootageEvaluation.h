#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/LaserLabels.h"
#include "params/ParameterTable.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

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
