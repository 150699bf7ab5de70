#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "params/ParameterTable.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// The hard cases of the detection benchmark, each an episode of consecutive frames.
enum class LaserCase { ObjectInterior, ObjectEdge, Table, Absent, Sweep };

/// Name of a case in the JSON report ("object_interior", ...).
std::string laserCaseName(LaserCase c);

/// One detector configuration to compare: a name and the parameter values that make it.
struct DetectorVariant {
    std::string name;
    ParameterSet params;
};

/// What the benchmark generates and runs.
struct DetectionEvalOptions {
    int frames = 1000;
    std::uint64_t seed = 1;
    int episodeFrames = 20;         ///< frames per scripted case
    double laserHitRadiusPx = 4.0;  ///< a detection this close to the true dot is correct
    /// A dot that adds less light than this to every pixel (B + G + R, see
    /// LaserTruth::addedLevels) is drowned in a clipped highlight: no camera sees it, so it is
    /// left out of the recall and counted apart (laser_drowned_frames).
    double minObservableLevels = 30.0;
    std::vector<DetectorVariant> variants;
    std::string defaultVariant;
    std::string missesDir;  ///< when set, the default variant's laser misses are saved here
};

/// Figures of one detector over the benchmark (see toJson for the keys).
struct DetectorScore {
    int frames = 0;
    int visibleLaserFrames = 0;  ///< visible and not drowned
    int drownedLaserFrames = 0;
    int laserFoundVisible = 0;  ///< correct detections in those visible frames
    int laserDetections = 0;
    int laserCorrect = 0;
    std::vector<double> laserPxErrors;
    int lockCorrect = 0;
    int falseLocks = 0;
    std::vector<double> msPerFrame;  ///< preprocess + laser + CNN objects (when used) + lock
    std::vector<double> proposalMs;  ///< depth proposals, timed on their own
    std::map<std::string, std::pair<int, int>> laserRecallByCase;  ///< case -> (found, visible)
    std::map<std::string, std::pair<int, int>> lockByCase;         ///< case -> (correct, frames)
};

/// Runs every variant on the same simulated frames along scripted laser episodes, with hard
/// cases in fixed proportions, and returns the JSON report
/// {"default", "frames", "seed", "cases", "detectors": {NAME: {...}}}.
std::string runDetectionEvaluation(const Scene& scene, const ParameterSet& simParams,
                                   const DetectionEvalOptions& options);

}  // namespace lasergrasp::core
