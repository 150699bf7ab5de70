#pragma once

#include <filesystem>
#include <vector>

#include <pcl/PCLPointCloud2.h>

#include "io/FrameSequence.h"

namespace lasergrasp::core {

/// `pcd:DIR`: a folder of organized XYZRGB(A) PCD files (a depth camera's clouds, as PCL and
/// mOSD save them), sorted by name, as colour + depth frames at `rateHz`. The intrinsics are
/// fitted to each cloud's points (a pinhole through its pixel grid). Unorganized clouds have
/// no image: reading one fails and says so.
class PcdFolderSequence : public FrameSequence {
public:
    /// Throws SourceError when the folder is missing or holds no PCD file.
    explicit PcdFolderSequence(const std::filesystem::path& folder, double rateHz = 30.0);

    std::string name() const override { return "pcd: " + folder_.string(); }
    std::size_t size() const override { return files_.size(); }
    double timestampS(std::size_t index) const override { return double(index) / rateHz_; }
    bool hasDepth() const override { return true; }
    std::optional<Frame> read(std::size_t index) override;

private:
    std::filesystem::path folder_;
    std::vector<std::filesystem::path> files_;
    double rateHz_;
};

/// Whether `path` names a PCD file (".pcd").
bool isPcdFile(const std::filesystem::path& path);

/// The frame of an organized cloud file: colour, depth (z) and fitted intrinsics. Throws
/// SourceError naming the file (unreadable, unorganized, or not a pinhole projection).
Frame frameFromOrganizedPcd(const std::filesystem::path& file);
/// The same for a cloud already read (readPcdChecked with rgb); `name` names it in errors.
Frame frameFromOrganizedCloud(const pcl::PCLPointCloud2& cloud, const std::string& name);

}  // namespace lasergrasp::core
