#include "io/PcdFolderSequence.h"

#include <cmath>
#include <limits>

#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Dense>

#include "io/CheckedPcd.h"
#include "io/FolderFiles.h"
#include "io/SourceError.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

namespace {

/// Fits u = f * x / z + c to the valid points of one image axis by least squares; returns
/// {f, c, rms residual in pixels}, or a negative residual when fewer than 1000 points are valid.
Eigen::Vector3d fitAxis(const pcl::PointCloud<pcl::PointXYZRGBA>& cloud, bool vertical) {
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    auto visit = [&](auto&& use) {
        for (std::uint32_t v = 0; v < cloud.height; ++v) {
            for (std::uint32_t u = 0; u < cloud.width; ++u) {
                const auto& p = cloud.at(int(u), int(v));
                if (!std::isfinite(p.z) || p.z <= 0) continue;
                use((vertical ? p.y : p.x) / p.z, double(vertical ? v : u));
            }
        }
    };
    visit([&](double ratio, double pixel) {
        const Eigen::Vector2d a(ratio, 1.0);
        normal += a * a.transpose();
        rhs += a * pixel;
    });
    const Eigen::Vector2d fc = normal.ldlt().solve(rhs);
    double squares = 0.0, count = 0.0;
    visit([&](double ratio, double pixel) {
        squares += std::pow(fc[0] * ratio + fc[1] - pixel, 2);
        count += 1.0;
    });
    constexpr double kMinPoints = 1000;
    return {fc[0], fc[1], count >= kMinPoints ? std::sqrt(squares / count) : -1.0};
}

}  // namespace

bool isPcdFile(const fs::path& path) {
    return path.extension() == ".pcd";
}

Frame frameFromOrganizedPcd(const fs::path& file) {
    try {
        return frameFromOrganizedCloud(readPcdChecked(file.string(), {true, true}), file.string());
    } catch (const PcdError& e) {
        throw SourceError(e.what());
    }
}

Frame frameFromOrganizedCloud(const pcl::PCLPointCloud2& blob, const std::string& name) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    if (cloud.height <= 1) {
        throw SourceError(name + ": an unorganized cloud (" + std::to_string(cloud.size()) +
                          " points, no pixel grid) has no image; pcd: needs the organized clouds "
                          "of a depth camera");
    }
    const Eigen::Vector3d fu = fitAxis(cloud, false), fv = fitAxis(cloud, true);
    constexpr double kMaxResidualPx = 1.0;
    if (fu[2] < 0) throw SourceError(name + ": fewer than 1000 valid points to fit a camera to");
    if (!(fu[0] > 0 && fv[0] > 0) || fu[2] > kMaxResidualPx || fv[2] > kMaxResidualPx) {
        throw SourceError(name +
                          ": the points are not a pinhole projection of their pixel grid "
                          "(residual " +
                          std::to_string(std::max(fu[2], fv[2])) + " px)");
    }
    Frame frame;
    frame.intrinsics.width = int(cloud.width), frame.intrinsics.height = int(cloud.height);
    frame.intrinsics.fx = fu[0], frame.intrinsics.cx = fu[1];
    frame.intrinsics.fy = fv[0], frame.intrinsics.cy = fv[1];
    frame.color.create(int(cloud.height), int(cloud.width), CV_8UC3);
    frame.depth.create(int(cloud.height), int(cloud.width), CV_32FC1);
    for (int v = 0; v < int(cloud.height); ++v) {
        for (int u = 0; u < int(cloud.width); ++u) {
            const auto& p = cloud.at(u, v);
            frame.color.at<cv::Vec3b>(v, u) = cv::Vec3b(p.b, p.g, p.r);
            frame.depth.at<float>(v, u) =
                std::isfinite(p.z) && p.z > 0 ? p.z : std::numeric_limits<float>::quiet_NaN();
        }
    }
    return frame;
}

PcdFolderSequence::PcdFolderSequence(const fs::path& folder, double rateHz)
    : folder_(folder), files_(sortedFiles(folder, isPcdFile)), rateHz_(rateHz) {
    if (files_.empty()) throw SourceError(folder.string() + ": no .pcd files in the folder");
}

std::optional<Frame> PcdFolderSequence::read(std::size_t index) {
    return frameFromOrganizedPcd(files_.at(index));
}

}  // namespace lasergrasp::core
