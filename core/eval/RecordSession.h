#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "params/ParameterTable.h"
#include "runtime/FrameProcessor.h"
#include "sensor/FrameSource.h"

namespace lasergrasp::core {

class SimulatedSource;

/// What a recorded session wrote, and how fast.
struct RecordReport {
    std::string source;
    std::string folder;
    std::uint64_t frames = 0;     ///< frames written to the folder
    std::uint64_t dropped = 0;    ///< frames the writer refused (it fell behind)
    std::uint64_t failed = 0;     ///< frames whose files could not be written
    std::uint64_t processed = 0;  ///< frames the pipeline ran on (events.jsonl lines)
    double wallS = 0.0;
    double fps = 0.0;  ///< frames the source delivered per second of wall time
    std::string error;

    std::string toJson() const;
};

/// Records `frames` frames of `source` into `folder` (a TUM folder, see TumRecorder) with
/// session.json (app version, source, parameters) and events.jsonl (the pipeline's frames, run
/// beside the capture through the Worker as in the GUI, so it may drop frames the recording
/// keeps). When `simulation` is the source, its ground truth goes to truth/ (truth.jsonl and
/// labels/*.png), which `tum:` never reads. Throws SourceError when the folder cannot be made.
RecordReport recordSession(std::unique_ptr<FrameSource> source, SimulatedSource* simulation,
                           std::unique_ptr<FrameProcessor> processor, const ParameterSet& params,
                           const std::filesystem::path& folder, std::uint64_t frames);

}  // namespace lasergrasp::core
