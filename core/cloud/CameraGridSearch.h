#pragma once

#include <pcl/point_types.h>
#include <pcl/search/organized.h>

#include "sensor/CameraIntrinsics.h"

namespace lasergrasp::core {

/// PCL's neighbour search in the image grid of an organized cloud (search::OrganizedNeighbor:
/// a radius search visits the pixels the sphere projects onto), with the projection taken from
/// the camera's intrinsics. PCL estimates the projection from the cloud's points, and of the
/// given indices only: for the few hundred points above a table that is a handful of samples,
/// the estimate fails, and every search then finds nothing.
class CameraGridSearch : public pcl::search::OrganizedNeighbor<pcl::PointXYZRGB> {
public:
    /// `intrinsics`: the camera's; `stride`: the cloud keeps every stride-th pixel of it.
    CameraGridSearch(const CameraIntrinsics& intrinsics, int stride);

    void setInputCloud(const PointCloudConstPtr& cloud,
                       const pcl::IndicesConstPtr& indices = pcl::IndicesConstPtr()) override;

private:
    Eigen::Matrix3f gridCamera_;  ///< the intrinsics of the stride-th pixels
};

}  // namespace lasergrasp::core
