#pragma once

#include <cstdint>
#include <memory>

#include "sensor/ForwardingSource.h"

namespace lasergrasp::core {

/// Passes through the first N frames of another source, then ends (scripted runs, screenshots).
class FrameLimitSource : public ForwardingSource {
public:
    FrameLimitSource(std::unique_ptr<FrameSource> inner, std::uint64_t frames);

    std::optional<Frame> grab() override;
    std::string lastError() const override;

private:
    std::uint64_t remaining_;
};

}  // namespace lasergrasp::core
