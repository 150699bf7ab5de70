#pragma once

#include "pipeline/FrameProcessor.h"

namespace lasergrasp::core {

/// The per-frame pipeline of the app. Today: frame check and display cloud; detection, lock,
/// segmentation and pose join as their stages land.
class Pipeline : public FrameProcessor {
public:
    Pipeline() = default;
    explicit Pipeline(const ParameterSet& params) : params_(params) {}

    FrameResult process(const FramePtr& frame) override;
    void setParameters(const ParameterSet& params) override { params_ = params; }

private:
    ParameterSet params_;
};

}  // namespace lasergrasp::core
