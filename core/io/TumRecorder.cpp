#include "io/TumRecorder.h"

#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/DepthImage.h"
#include "io/SourceError.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

namespace {

/// The fastest PNG that still compresses: zlib level 1 with run-length matching. Measured on
/// a recorded 640x480 simulated pair (colour + 16-bit depth): 21.5 ms and 597 KB, against
/// 25.1 ms / 674 KB for level 1 alone and 43 ms / 649 KB for level 3.
const std::vector<int> kPngFast = {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                                   cv::IMWRITE_PNG_STRATEGY_RLE};

std::ofstream openList(const fs::path& file, const char* header) {
    std::ofstream out(file);
    if (!out) throw SourceError(file.string() + ": cannot write the file");
    out << "# " << header << "\n# timestamp filename\n";
    return out;
}

}  // namespace

TumRecorder::TumRecorder(const fs::path& folder, std::size_t queueFrames)
    : folder_(folder), queueFrames_(queueFrames) {
    std::error_code error;
    if (fs::exists(folder, error) && !fs::is_empty(folder, error)) {
        throw SourceError(folder.string() +
                          ": the folder is not empty (a recording needs a "
                          "new or empty folder)");
    }
    fs::create_directories(folder / "rgb", error);
    fs::create_directories(folder / "depth", error);
    if (error)
        throw SourceError(folder.string() + ": cannot create the folder: " + error.message());
    rgbList_ = openList(folder / "rgb.txt", "color images");
    depthList_ = openList(folder / "depth.txt", "depth maps (16-bit PNG, 5000 per metre)");
    associations_ = openList(folder / "associations.txt", "colour and depth pairs");
    writer_ = std::thread(&TumRecorder::writeLoop, this);
}

TumRecorder::~TumRecorder() {
    finish();
}

bool TumRecorder::add(FramePtr frame) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (finishing_ || queue_.size() >= queueFrames_) {
            ++stats_.dropped;
            return false;
        }
        queue_.push_back(std::move(frame));
    }
    wake_.notify_one();
    return true;
}

void TumRecorder::addWaiting(FramePtr frame) {
    {
        std::unique_lock<std::mutex> lock(mutex_);
        written_.wait(lock, [&] { return finishing_ || queue_.size() < queueFrames_; });
    }
    add(std::move(frame));
}

RecordingStats TumRecorder::finish() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        finishing_ = true;
    }
    wake_.notify_one();
    if (writer_.joinable()) writer_.join();
    rgbList_.close();
    depthList_.close();
    associations_.close();
    return stats();
}

RecordingStats TumRecorder::stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
}

void TumRecorder::writeLoop() {
    for (;;) {
        FramePtr frame;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return finishing_ || !queue_.empty(); });
            if (queue_.empty()) return;
            frame = queue_.front();
        }
        try {
            write(*frame);
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex_);
            ++stats_.failed;
            if (stats_.error.empty()) stats_.error = e.what();
        }
        {
            std::lock_guard<std::mutex> lock(mutex_);
            queue_.pop_front();  // only now: a full queue counts the frame being written
        }
        written_.notify_all();
    }
}

void TumRecorder::write(const Frame& frame) {
    // TUM names files by their time; a source whose clock stands still still gets unique names.
    const double t = frame.timestampS > lastTimestampS_ ? frame.timestampS : lastTimestampS_ + 1e-6;
    lastTimestampS_ = t;
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%.6f", t);
    const std::string rgb = std::string("rgb/") + stamp + ".png";
    if (!cv::imwrite((folder_ / rgb).string(), frame.color, kPngFast)) {
        throw SourceError((folder_ / rgb).string() + ": cannot write the image");
    }
    rgbList_ << stamp << ' ' << rgb << '\n';
    if (frame.hasDepth()) {
        const std::string depth = std::string("depth/") + stamp + ".png";
        if (!cv::imwrite((folder_ / depth).string(),
                         depthToUnits(frame.depth, kTumDepthUnitsPerMetre), kPngFast)) {
            throw SourceError((folder_ / depth).string() + ": cannot write the image");
        }
        depthList_ << stamp << ' ' << depth << '\n';
        associations_ << stamp << ' ' << rgb << ' ' << stamp << ' ' << depth << '\n';
    }
    if (!intrinsicsWritten_) {
        const CameraIntrinsics& c = frame.intrinsics;
        const nlohmann::json j = {{"fx", c.fx},
                                  {"fy", c.fy},
                                  {"cx", c.cx},
                                  {"cy", c.cy},
                                  {"width", c.width},
                                  {"height", c.height},
                                  {"depth_units_per_metre", kTumDepthUnitsPerMetre}};
        std::ofstream out(folder_ / "intrinsics.json");
        out << j.dump(2) << '\n';
        intrinsicsWritten_ = true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.frames;
}

}  // namespace lasergrasp::core
