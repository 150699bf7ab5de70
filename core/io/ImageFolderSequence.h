#pragma once

#include <filesystem>
#include <vector>

#include "io/FolderFiles.h"
#include "io/FrameSequence.h"

namespace lasergrasp::core {

/// `images:DIR`: the PNG, JPEG, BMP and TIFF files of a folder, sorted by name, as colour-only
/// frames at `rateHz`. Every image must have the size of the first.
class ImageFolderSequence : public FrameSequence {
public:
    /// Throws SourceError when the folder is missing or holds no image.
    explicit ImageFolderSequence(const std::filesystem::path& folder, double rateHz = 30.0);

    std::string name() const override;
    std::size_t size() const override { return files_.size(); }
    double timestampS(std::size_t index) const override { return double(index) / rateHz_; }
    bool hasDepth() const override { return false; }
    std::optional<Frame> read(std::size_t index) override;

private:
    std::filesystem::path folder_;
    std::vector<std::filesystem::path> files_;
    double rateHz_;
    cv::Size size_;  ///< of the first image read
};

/// Whether `path` has an image extension the image folders read (case-insensitive).
bool isImageFile(const std::filesystem::path& path);
/// Reads a colour image as CV_8UC3; throws SourceError naming the file when it cannot.
cv::Mat readColourImage(const std::filesystem::path& file);

}  // namespace lasergrasp::core
