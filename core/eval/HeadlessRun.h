#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "runtime/FrameProcessor.h"
#include "sensor/FrameSource.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::core {

/// Figures of one headless run of a source and the pipeline through the Worker.
struct HeadlessRunReport {
    std::string source;
    std::uint64_t frames = 0;   ///< frames the pipeline processed
    std::uint64_t grabbed = 0;  ///< frames the source delivered
    std::uint64_t dropped = 0;  ///< frames replaced by newer ones before processing
    std::uint64_t errors = 0;   ///< frames whose pipeline failed
    std::uint64_t late = 0;     ///< frames over the source's frame period (FrameResult::late)
    double wallS = 0.0;
    double fps = 0.0;            ///< processed frames per second of wall time
    double sourceFps = 0.0;      ///< delivered frames per second of wall time
    double msPerFrameP50 = 0.0;  ///< pipeline time per processed frame
    double msPerFrameP95 = 0.0;
    double sourceMsP50 = 0.0;  ///< time of one grab() (simulation: render, noise, laser)
    double sourceMsP95 = 0.0;
    double latencyMsP50 = 0.0;  ///< from the end of grab() to the result
    double latencyMsP95 = 0.0;
    /// stage -> {p50, p95}; the segmentation's own steps as "segmentation/STEP"
    std::map<std::string, std::pair<double, double>> stageMs;
    /// Resident memory (MB, /proc/self/statm) a minute into the run (0 for a shorter run), at
    /// its end and at its largest, sampled every second: a run must not grow.
    double rssMbAtMinute = 0.0;
    double rssMbEnd = 0.0;
    double rssMbMax = 0.0;
    std::uint64_t lockedFrames = 0;      ///< processed frames with an object locked
    std::uint64_t determinedFrames = 0;  ///< ... whose locked object's cluster was found (Eq. (1))
    /// Processed frames before the first locked one, and the seconds from the start of the run
    /// to it (the laser settling, then the lock's dwell); -1 and 0 when nothing was locked.
    std::int64_t firstLockFrame = -1;
    double firstLockS = 0.0;
    /// With the simulation's truth (runHeadless's `simulation`): processed frames whose dot had
    /// rested on one object for kLockSettleS, and of those the ones locked on that object with
    /// its cluster found. The strict figure: a sweep or a switched-off pointer expects no lock.
    std::uint64_t restingFrames = 0;
    std::uint64_t lockedWhileResting = 0;
    std::string lastStatus;
    std::string lastError;
    std::string sourceError;  ///< why the source stopped, when on an error (WorkerStats)

    /// The report as a JSON object (keys in snake_case).
    std::string toJson() const;
};

/// The process's resident memory in MB; 0 where /proc/self/statm cannot be read.
double residentMemoryMb();

/// Runs `source` for `frames` frames through the Worker (as the GUI does) and reports. With
/// `lockstep` every frame is processed (a recording played as fast as the pipeline takes it);
/// without, frames the pipeline is too slow for are dropped, as from a live camera. The timing
/// percentiles of a run longer than kTimingSamples frames come from a uniform sample of that
/// many frames, so that a 30-minute run's own figures do not grow its memory.
constexpr std::size_t kTimingSamples = 20000;

/// How long the dot must have rested on one object before a frame expects it locked: the
/// lock's dwell (vision.lock.dwell_frames, 3) at 15-30 processed frames per second.
constexpr double kLockSettleS = 0.2;

/// `simulation`: the simulation `source` is, when it is one; its laser truth then scores the
/// lock (HeadlessRunReport::restingFrames).
HeadlessRunReport runHeadless(std::unique_ptr<FrameSource> source,
                              std::unique_ptr<FrameProcessor> processor, std::uint64_t frames,
                              bool lockstep = false, SimulatedSource* simulation = nullptr);

}  // namespace lasergrasp::core
