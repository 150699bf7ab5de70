#include "io/ImageFolderSequence.h"

#include <algorithm>
#include <cctype>

#include <opencv2/imgcodecs.hpp>

#include "io/DepthImage.h"
#include "io/SourceError.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

bool isImageFile(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
           ext == ".tiff";
}

cv::Mat readColourImage(const fs::path& file) {
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (image.empty()) throw SourceError(file.string() + ": not an image OpenCV can read");
    cv::Mat bgr = toBgr8(image);
    if (bgr.empty()) {
        throw SourceError(file.string() + ": an image of " + std::to_string(image.channels()) +
                          " channels of a depth this reader does not know");
    }
    return bgr;
}

ImageFolderSequence::ImageFolderSequence(const fs::path& folder, double rateHz)
    : folder_(folder), files_(sortedFiles(folder, isImageFile)), rateHz_(rateHz) {
    if (files_.empty()) {
        throw SourceError(folder.string() + ": no PNG, JPEG, BMP or TIFF images in the folder");
    }
    if (!(rateHz_ > 0)) throw SourceError(folder.string() + ": the frame rate must be positive");
}

std::string ImageFolderSequence::name() const {
    return "images: " + folder_.string();
}

std::optional<Frame> ImageFolderSequence::read(std::size_t index) {
    Frame frame;
    frame.color = readColourImage(files_.at(index));
    if (size_.empty()) size_ = frame.color.size();
    if (frame.color.size() != size_) {
        throw SourceError(files_[index].string() + ": " + std::to_string(frame.color.cols) + "x" +
                          std::to_string(frame.color.rows) + ", but the first image is " +
                          std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                          " (every image of a folder must have one size)");
    }
    frame.intrinsics = CameraIntrinsics::nominal(size_.width, size_.height);
    return frame;
}

}  // namespace lasergrasp::core
