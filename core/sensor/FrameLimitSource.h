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
    /// The inner source's error, unless the limit ended the run (no error then). Not "unless
    /// the limit is used up": the last frame allowed may be the one the inner source failed on.
    std::string lastError() const override;

private:
    std::uint64_t remaining_;
    bool limitReached_ = false;  ///< grab() refused a frame for the limit
};

}  // namespace lasergrasp::core
