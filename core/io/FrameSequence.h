#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "sensor/Frame.h"

namespace lasergrasp::core {

/// A recording as an indexed list of frames (a video, a folder, a TUM sequence, a bag): what
/// Playback needs to pace, seek and loop it. Read from one thread at a time.
class FrameSequence {
public:
    virtual ~FrameSequence() = default;

    /// "tum: /data/fr1_desk", for the status bar.
    virtual std::string name() const = 0;
    /// Number of frames (a video's own count, which may be a little too high: see read()).
    virtual std::size_t size() const = 0;
    /// Seconds of frame `index` after the first frame.
    virtual double timestampS(std::size_t index) const = 0;
    /// Whether the frames carry depth.
    virtual bool hasDepth() const = 0;
    /// Frame `index` (< size()), with `sequence` and `timestampS` left to the caller; nullopt
    /// when the recording ends before it. Throws SourceError naming the file and the problem.
    virtual std::optional<Frame> read(std::size_t index) = 0;
};

}  // namespace lasergrasp::core
