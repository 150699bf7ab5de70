#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "runtime/FrameProcessor.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// Figures of one headless run of a source and the pipeline through the Worker.
struct HeadlessRunReport {
    std::string source;
    std::uint64_t frames = 0;   ///< frames the pipeline processed
    std::uint64_t grabbed = 0;  ///< frames the source delivered
    std::uint64_t dropped = 0;  ///< frames replaced by newer ones before processing
    std::uint64_t errors = 0;   ///< frames whose pipeline failed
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
    std::uint64_t lockedFrames = 0;      ///< processed frames with an object locked
    std::uint64_t determinedFrames = 0;  ///< ... whose locked object's cluster was found (Eq. (1))
    std::string lastStatus;
    std::string lastError;

    /// The report as a JSON object (keys in snake_case).
    std::string toJson() const;
};

/// Runs `source` for `frames` frames through the Worker (as the GUI does) and reports. With
/// `lockstep` every frame is processed (a recording played as fast as the pipeline takes it);
/// without, frames the pipeline is too slow for are dropped, as from a live camera.
HeadlessRunReport runHeadless(std::unique_ptr<FrameSource> source,
                              std::unique_ptr<FrameProcessor> processor, std::uint64_t frames,
                              bool lockstep = false);

}  // namespace lasergrasp::core
