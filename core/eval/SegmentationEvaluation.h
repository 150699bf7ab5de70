#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// One scene of the segmentation benchmark: a frame and its ground-truth object per pixel.
struct LabelledScene {
    std::string name;
    Frame frame;
    cv::Mat objectIds;  ///< CV_32SC1, the object id of each pixel; 0 = table, background, invalid
};

/// Reads an organized labelled cloud of the mOSD format (fields label, x, y, z, rgba; label 0
/// invalid, 1-9 table, object id = label / 10) into a frame: depth from z, colour from rgba, and
/// the intrinsics fitted to the points by least squares (the files do not state them). Throws
/// std::runtime_error naming the file and the problem.
LabelledScene loadMosdScene(const std::string& pcdPath);

/// The ground-truth object (objectIds, CV_32SC1) holding at least half the pixels labelled
/// `cluster` in `clusterLabels` (CV_32SC1, clusterLabelImage()); 0 when none does.
int majorityObjectOf(const cv::Mat& objectIds, const cv::Mat& clusterLabels, int cluster);

/// The mOSD scenes (*.pcd) of a folder, sorted by name; throws when there are none.
std::vector<std::string> mosdScenePaths(const std::string& folder);

/// The OSD category of a scene named like the mOSD files ("learn17" -> "stacked", "test50" ->
/// "mixed"); "other" for any other name.
std::string mosdCategory(const std::string& sceneName);

/// How many simulated scenes to make and how to lock objects in them.
struct SimSegmentationOptions {
    int scenes = 20;
    std::uint64_t seed = 1;
    int framesPerAim = 6;   ///< frames the laser stays on one object (the lock needs its dwell)
    std::string imagesDir;  ///< when set, each scene's clusters are drawn into a PNG here
};

/// Runs the table-top segmentation on every scene and returns the JSON report
/// {"overall": {mean_iou, ms_per_frame_p50, ms_per_frame_p95, objects, clusters,
///  over_segmented, under_segmented, failed_scenes}, "categories": {NAME: {...}},
///  "scenes": [...], "failed_scenes": [{name, error}], "stages_ms_p50": {...}}. A scene that
/// cannot be read or is not organized is listed under failed_scenes; the rest go on.
/// mean_iou is the mean over ground-truth objects of the best-matching cluster's pixel IoU.
/// With `imagesDir`, each scene's colour image with its clusters tinted and the ground-truth
/// outlines drawn is written there as <scene>.png, to see where a segmentation went wrong.
std::string runMosdSegmentationEvaluation(const std::vector<std::string>& pcdPaths,
                                          const ParameterSet& params,
                                          const std::string& imagesDir = "");

/// The same on random simulated table-tops, plus the paper's object determination: in each
/// scene the laser is aimed at every object in turn, and each locked frame is checked for
/// whether Eq. (1) chose the cluster of the object under the laser ("determination").
std::string runSimSegmentationEvaluation(const SimSegmentationOptions& options,
                                         const ParameterSet& params);

}  // namespace lasergrasp::core
