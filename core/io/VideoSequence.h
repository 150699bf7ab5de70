#pragma once

#include <filesystem>

#include <opencv2/videoio.hpp>

#include "io/FrameSequence.h"

namespace lasergrasp::core {

/// `video:FILE`: any video OpenCV's VideoCapture reads (avi, mp4, webm...), colour only, at the
/// video's own frame rate.
class VideoSequence : public FrameSequence {
public:
    /// Throws SourceError when the file is missing or OpenCV cannot open it.
    explicit VideoSequence(const std::filesystem::path& file);

    std::string name() const override { return "video: " + file_.string(); }
    std::size_t size() const override { return frames_; }
    double timestampS(std::size_t index) const override { return double(index) / rateHz_; }
    bool hasDepth() const override { return false; }
    std::optional<Frame> read(std::size_t index) override;

private:
    std::filesystem::path file_;
    cv::VideoCapture capture_;
    std::size_t frames_ = 0;
    double rateHz_ = 30.0;
    std::size_t nextRead_ = 0;  ///< the frame capture_ decodes next (no seek needed for it)
};

}  // namespace lasergrasp::core
