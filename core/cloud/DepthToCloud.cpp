#include "cloud/DepthToCloud.h"

#include <cmath>
#include <limits>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

CloudXYZRGBConstPtr depthToCloud(const Frame& frame, int stride) {
    stride = std::max(1, stride);
    const auto& k = frame.intrinsics;
    auto cloud = std::make_shared<CloudXYZRGB>();
    cloud->width = static_cast<std::uint32_t>((frame.depth.cols + stride - 1) / stride);
    cloud->height = static_cast<std::uint32_t>((frame.depth.rows + stride - 1) / stride);
    cloud->is_dense = false;
    cloud->points.resize(std::size_t(cloud->width) * cloud->height);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::size_t i = 0;
    for (int v = 0; v < frame.depth.rows; v += stride) {
        const float* depthRow = frame.depth.ptr<float>(v);
        const cv::Vec3b* colorRow = frame.color.ptr<cv::Vec3b>(v);
        for (int u = 0; u < frame.depth.cols; u += stride, ++i) {
            pcl::PointXYZRGB& p = cloud->points[i];
            const float z = depthRow[u];
            const cv::Vec3b bgr = colorRow[u];
            p.r = bgr[2];
            p.g = bgr[1];
            p.b = bgr[0];
            if (!std::isfinite(z) || z <= 0.0f) {
                p.x = p.y = p.z = nan;
                continue;
            }
            p.x = static_cast<float>((u - k.cx) * z / k.fx);
            p.y = static_cast<float>((v - k.cy) * z / k.fy);
            p.z = z;
        }
    }
    return cloud;
}

}  // namespace lasergrasp::core
