#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// Where frames come from: the simulated world now; recordings and OpenNI2 cameras later.
class FrameSource {
public:
    virtual ~FrameSource() = default;

    /// Short human-readable name for the status bar ("simulation: demo").
    virtual std::string name() const = 0;
    /// Blocks until the next frame is available; nullopt when the source has ended or failed
    /// (lastError() then says why).
    virtual std::optional<Frame> grab() = 0;
    /// Why the last grab() returned nothing; empty when it did not fail.
    virtual std::string lastError() const { return {}; }
    /// Aims a laser pointer at an image pixel. Only simulated sources can; they return true.
    /// Called from any thread.
    virtual bool aimLaserAt(const cv::Point2f& /*pixel*/) { return false; }
    /// Applies the parameters the source uses (e.g. "sim.*"). Called from any thread.
    virtual void setParameters(const ParameterSet& /*params*/) {}
};

}  // namespace lasergrasp::core
