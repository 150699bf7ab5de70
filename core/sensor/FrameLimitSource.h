#pragma once

#include <cstdint>
#include <memory>

#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// Passes through the first N frames of another source, then ends (scripted runs, screenshots).
class FrameLimitSource : public FrameSource {
public:
    FrameLimitSource(std::unique_ptr<FrameSource> inner, std::uint64_t frames);

    std::string name() const override { return inner_->name(); }
    std::optional<Frame> grab() override;
    std::string lastError() const override;
    bool aimLaserAt(const cv::Point2f& pixel) override { return inner_->aimLaserAt(pixel); }
    void setParameters(const ParameterSet& params) override { inner_->setParameters(params); }

private:
    std::unique_ptr<FrameSource> inner_;
    std::uint64_t remaining_;
};

}  // namespace lasergrasp::core
