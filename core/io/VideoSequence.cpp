#include "io/VideoSequence.h"

#include "io/DepthImage.h"
#include "io/SourceError.h"

namespace lasergrasp::core {

VideoSequence::VideoSequence(const std::filesystem::path& file) : file_(file) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(file, error)) {
        throw SourceError(file.string() + ": no such video file");
    }
    // FFmpeg reads every common container; the other backends (GStreamer, image sequences)
    // would only add their own complaints about a file that is not a video.
    if (!capture_.open(file.string(), cv::CAP_FFMPEG)) {
        throw SourceError(file.string() +
                          ": OpenCV cannot open this video (not a video, or a codec it lacks)");
    }
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    if (fps > 0 && fps < 1000) rateHz_ = fps;
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (count > 0) {
        frames_ = std::size_t(count);
    } else {  // a stream without a count: count by decoding once, then start again
        while (capture_.grab()) ++frames_;
        capture_.open(file.string(), cv::CAP_FFMPEG);
    }
    if (frames_ == 0) throw SourceError(file.string() + ": the video has no frames");
}

std::optional<Frame> VideoSequence::read(std::size_t index) {
    if (index != nextRead_) capture_.set(cv::CAP_PROP_POS_FRAMES, double(index));
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
        nextRead_ = frames_;
        return std::nullopt;  // containers may count a frame or two more than they hold
    }
    nextRead_ = index + 1;
    Frame frame;
    frame.color = toBgr8(image);
    if (frame.color.empty()) throw SourceError(file_.string() + ": frames of an unknown type");
    frame.intrinsics = CameraIntrinsics::nominal(frame.color.cols, frame.color.rows);
    return frame;
}

}  // namespace lasergrasp::core
