#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// What a source says of itself, for the status bar and the reports.
struct SourceInfo {
    std::string name;              ///< as FrameSource::name()
    bool live = true;              ///< a camera or a simulation, not a recording one can seek in
    bool hasDepth = true;          ///< whether its frames carry depth
    std::uint64_t frameCount = 0;  ///< frames of a recording; 0 when unknown or endless
    std::uint64_t position = 0;    ///< index of the next frame a recording hands out
    double rateHz = 0.0;           ///< nominal frame rate; 0 when unknown
};

/// Transport controls of a recording. Every call is safe from any thread.
class PlaybackControl {
public:
    virtual ~PlaybackControl() = default;

    /// While paused, grab() waits (for step(), seek(), resume or the source's interrupt()).
    virtual void setPaused(bool paused) = 0;
    virtual bool paused() const = 0;
    /// While paused: lets exactly one more frame through.
    virtual void step() = 0;
    /// The next grab() hands out frame `index` (clamped to the last frame).
    virtual void seek(std::uint64_t index) = 0;
    /// At the end, start again from the first frame instead of ending.
    virtual void setLoop(bool loop) = 0;
    /// 1 = the recording's own timing, 2 = twice as fast, 0 = as fast as frames are taken.
    virtual void setSpeed(double factor) = 0;
};

/// Where frames come from: the simulated world, recordings, cameras.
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
    /// Name, kind, length and position. Called from any thread.
    virtual SourceInfo info() const {
        SourceInfo i;
        i.name = name();
        return i;
    }
    /// The transport controls of a recording; null for a live source.
    virtual PlaybackControl* playback() { return nullptr; }
    /// Makes a grab() that waits (a paused recording, a camera that sends nothing) return
    /// nullopt soon, now and from then on: the worker calls it when it stops. Any thread.
    virtual void interrupt() {}
    /// Aims a laser pointer at an image pixel. Only simulated sources can; they return true.
    /// Called from any thread.
    virtual bool aimLaserAt(const cv::Point2f& /*pixel*/) { return false; }
    /// Applies the parameters the source uses (e.g. "sim.*"). Called from any thread.
    virtual void setParameters(const ParameterSet& /*params*/) {}
};

}  // namespace lasergrasp::core
