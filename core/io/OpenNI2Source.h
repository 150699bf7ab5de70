#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "sensor/FrameSource.h"

namespace lasergrasp::core {

/// One camera OpenNI2 can open.
struct CameraDevice {
    std::string uri;   ///< what `openni2:URI` takes
    std::string name;  ///< vendor and model
};

/// The OpenNI2 cameras connected now (none is not an error); throws SourceError when OpenNI2
/// itself cannot start.
std::vector<CameraDevice> listOpenNI2Devices();

/// `openni2:[URI]`: a live OpenNI2 camera (ASUS Xtion, Kinect v1 and their kin; a `.oni`
/// recording opens the same way), colour and depth at 640x480 and 30 Hz, depth registered to
/// colour and the streams synchronised where the device offers it.
class OpenNI2Source : public FrameSource {
public:
    /// Longest wait for a frame before the camera counts as gone (unplugged, stalled).
    static constexpr int kTimeoutMs = 2000;

    /// Opens `uri` (empty: the first device). Throws SourceError with the reason: no device,
    /// the device failed to open, a stream it lacks.
    explicit OpenNI2Source(const std::string& uri);
    ~OpenNI2Source() override;

    std::string name() const override { return name_; }
    std::optional<Frame> grab() override;
    std::string lastError() const override { return lastError_; }
    SourceInfo info() const override;
    void interrupt() override { interrupted_ = true; }

private:
    struct Streams;  ///< the OpenNI2 objects, kept out of this header
    std::unique_ptr<Streams> streams_;
    std::string name_;
    std::string lastError_;  ///< written and read on the capture thread
    std::atomic<bool> interrupted_{false};
    std::uint64_t sequence_ = 0;
};

}  // namespace lasergrasp::core
