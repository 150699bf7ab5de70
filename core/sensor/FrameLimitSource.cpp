#include "sensor/FrameLimitSource.h"

namespace lasergrasp::core {

FrameLimitSource::FrameLimitSource(std::unique_ptr<FrameSource> inner, std::uint64_t frames)
    : ForwardingSource(std::move(inner)), remaining_(frames) {}

std::optional<Frame> FrameLimitSource::grab() {
    if (remaining_ == 0) {
        limitReached_ = true;
        return std::nullopt;
    }
    --remaining_;
    return inner().grab();
}

std::string FrameLimitSource::lastError() const {
    return limitReached_ ? std::string() : inner().lastError();
}

}  // namespace lasergrasp::core
