#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <functional>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "sim/Scene.h"
#include "sim/SimulatedSource.h"
#include "vision/LockTracker.h"

namespace lasergrasp::core {

/// The hard cases of the detection benchmark, each an episode of consecutive frames.
enum class LaserCase { ObjectInterior, ObjectEdge, Table, Absent, Sweep };

/// Name of a case in the JSON report ("object_interior", ...).
std::string laserCaseName(LaserCase c);

/// One detector configuration to compare: a name and the parameter values that make it.
struct DetectorVariant {
    std::string name;
    ParameterSet params;
    /// Set vision.laser.color to each episode's pointer colour, as a user sets it to the
    /// pointer's (false: keep the variant's own colour, e.g. "auto").
    bool followPointerColor = true;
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
    /// A colour camera and pointer drawn per episode (sim.camera.*, sim.laser.power) instead of
    /// the parameters' ideal camera.
    bool randomCamera = false;
    std::vector<DetectorVariant> variants;
    std::string defaultVariant;
    std::string missesDir;  ///< when set, the default variant's laser misses are saved here
};

/// Lock figures over a set of frames, against the ideal lock (the same LockTracker fed the true
/// boxes and the true dot). "Right" is the object the ideal lock holds or the dot is on.
struct LockCounts {
    int frames = 0;
    int locked = 0;               ///< frames our lock holds an object
    int lockedRight = 0;          ///< ... and it is the right one
    int idealOn = 0;              ///< frames the ideal lock holds an object
    int idealOnSame = 0;          ///< ... and ours holds the same object
    int idealOff = 0;             ///< frames the ideal lock holds none
    int lockedWhileIdealOff = 0;  ///< ... and ours holds one
    int agreeForgiven = 0;        ///< ours equals the ideal, both off included (the old figure)

    LockCounts& operator+=(const LockCounts& o);
};

/// The object a lock holds, as the ground truth's object whose box best overlaps the locked box
/// (IoU at least 0.3); 0 when nothing is locked or no box overlaps enough.
int lockedId(const LockState& lock, const GroundTruth& truth);

/// Adds one frame: `predicted` is the object our lock holds, `idealId` the ideal lock's, `dotOn`
/// the object the dot is on (0: none).
void countLock(LockCounts& c, int predicted, int idealId, int dotOn);

/// The strict lock figures (lock_precision, lock_recall, false_lock_rate), the frame counts and
/// the forgiving agreement the benchmark used to report (both locks off counted as correct).
nlohmann::json lockJson(const LockCounts& c);

/// A colour camera and pointer drawn for one episode (DetectionEvalOptions::randomCamera): each
/// of the real camera's effects (sim.camera.*) on in about half the episodes, at a strength
/// drawn within what webcams and RGB-D cameras show, and the pointer's power and halo from a
/// weak to a strong one.
void randomiseCamera(ParameterSet& params, cv::RNG& rng);

/// The dot's stay on one object, for the time to lock: from the first frame the dot is seen on
/// the object to the first frame our lock holds it. Stays the ideal lock never locks (too short
/// for any lock) are not counted.
struct LockArrival {
    int objectId = 0;  ///< 0: the dot is on no object now
    double startS = 0.0;
    bool idealLocked = false;
    std::optional<double> lockedAfterS;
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
    LockCounts lock;
    std::map<std::string, LockCounts> lockByCase;
    LockArrival arrival;               ///< the stay in progress
    std::vector<double> timeToLockMs;  ///< over the stays our lock took
    int arrivals = 0;                  ///< stays the ideal lock locked
    int arrivalsMissed = 0;            ///< ... and ours never did during the stay
    /// The whole detection path the variant uses (pre-processing, laser, object boxes: CNN or
    /// depth proposals, lock), and each of its stages apart.
    std::vector<double> msPerFrame;
    std::map<std::string, std::vector<double>> stageMs;
    std::map<std::string, std::pair<int, int>> laserRecallByCase;  ///< case -> (found, visible)
};

/// One frame of the benchmark's episodes.
struct EvaluationFrame {
    int index = 0;
    LaserCase laserCase{};
    const SimulatedFrame& simulated;
    std::string pointerColor;  ///< the episode's sim.laser.color: "red" or "green"
};

/// Generates the benchmark's frames: scripted laser episodes of options.episodeFrames frames,
/// the hard cases in their stated shares, the camera drawn per episode when
/// options.randomCamera, all from options.seed; hands each frame to `visit` in order.
void forEachEvaluationFrame(const Scene& scene, const ParameterSet& simParams,
                            const DetectionEvalOptions& options,
                            const std::function<void(const EvaluationFrame&)>& visit);

/// Whether a camera can see the dot: visible and adding at least `minObservableLevels`.
bool laserObservable(const LaserTruth& laser, double minObservableLevels);

/// Runs every variant on the same simulated frames along scripted laser episodes, with hard
/// cases in fixed proportions, and returns the JSON report
/// {"default", "frames", "seed", "cases", "detectors": {NAME: {...}}}.
std::string runDetectionEvaluation(const Scene& scene, const ParameterSet& simParams,
                                   const DetectionEvalOptions& options);

}  // namespace lasergrasp::core
