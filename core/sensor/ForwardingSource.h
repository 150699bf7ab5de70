#pragma once

#include <memory>
#include <utility>

#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// A source that wraps another and passes every call through: a wrapper (a frame limit, a
/// timer, a lockstep gate) overrides only what it changes, usually grab().
class ForwardingSource : public FrameSource {
public:
    explicit ForwardingSource(std::unique_ptr<FrameSource> inner) : inner_(std::move(inner)) {}

    std::string name() const override { return inner_->name(); }
    std::optional<Frame> grab() override { return inner_->grab(); }
    std::string lastError() const override { return inner_->lastError(); }
    SourceInfo info() const override { return inner_->info(); }
    PlaybackControl* playback() override { return inner_->playback(); }
    void interrupt() override { inner_->interrupt(); }
    bool aimLaserAt(const cv::Point2f& pixel) override { return inner_->aimLaserAt(pixel); }
    void setParameters(const ParameterSet& params) override { inner_->setParameters(params); }

protected:
    FrameSource& inner() { return *inner_; }
    const FrameSource& inner() const { return *inner_; }

private:
    std::unique_ptr<FrameSource> inner_;
};

}  // namespace lasergrasp::core
