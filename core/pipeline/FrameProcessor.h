#pragma once

#include "params/ParameterTable.h"
#include "pipeline/FrameResult.h"

namespace lasergrasp::core {

/// The per-frame pipeline as the worker sees it. process() may throw: the worker turns the
/// exception into an error result and goes on with the next frame.
class FrameProcessor {
public:
    virtual ~FrameProcessor() = default;
    /// Runs every stage on one frame. Called on the worker thread only.
    virtual FrameResult process(const FramePtr& frame) = 0;
    /// Takes new parameter values. Called on the worker thread only, between frames.
    virtual void setParameters(const ParameterSet& /*params*/) {}
};

}  // namespace lasergrasp::core
