#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cloud/CloudTypes.h"
#include "common/StageTiming.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// What the pipeline made of one frame. Immutable once published by the worker.
struct FrameResult {
    FramePtr frame;
    CloudXYZRGBConstPtr cloud;  ///< display cloud of the frame (may be decimated)
    std::vector<StageTiming> timings;
    double pipelineMs = 0.0;  ///< time spent in the pipeline
    double latencyMs = 0.0;   ///< from the end of grab() to publication
    std::string status;       ///< what happened, for the user ("cloud: 76800 points")
    std::string error;        ///< why the pipeline stopped on this frame; empty when it did not

    bool ok() const { return error.empty(); }
};

using FrameResultPtr = std::shared_ptr<const FrameResult>;

}  // namespace lasergrasp::core
