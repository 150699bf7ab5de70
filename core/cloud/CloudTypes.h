#pragma once

#include <memory>

namespace pcl {
struct PointXYZRGB;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace lasergrasp::core {

/// Coloured point cloud in the camera frame (metres); PCL is included only where it is used.
using CloudXYZRGB = pcl::PointCloud<pcl::PointXYZRGB>;
using CloudXYZRGBConstPtr = std::shared_ptr<const CloudXYZRGB>;

}  // namespace lasergrasp::core
