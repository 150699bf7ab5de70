#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

struct ObjectCluster;

/// The low, flat parts of one cluster's object that its height threshold cut off.
struct LowPart {
    cv::Rect box;  ///< image box of the part (empty when there is none)
    std::shared_ptr<CloudXYZRGB>
        points;  ///< its points under the object height threshold (camera frame)
};

/// The regions of the frame a cluster may grow into: connected pixels whose smoothed height
/// above the table (a 5x5 median, which removes the depth noise but keeps edges and thin parts)
/// lies between cloud.object.grow_height_m (at least 5 times the table's own noise) and the
/// object height. They depend on the frame and the plane alone, so they are found while the
/// clusters are searched.
struct LowRegions {
    cv::Mat labels;  ///< CV_32S, a region's number per pixel, 0 none
    cv::Mat stats;   ///< each region's box and area (cv::connectedComponentsWithStats)
    int count = 0;   ///< regions + 1: label 0 is the background
};

/// The low regions of `frame` above `plane`; none when cloud.object.grow_enabled is off.
LowRegions findLowRegions(const Frame& frame, const Eigen::Vector4f& plane,
                          const ParameterSet& params);

/// Finds, for each cluster, the low, flat parts of its object that the cluster's height
/// threshold cut off (a fork handle lies within millimetres of the table): a hysteresis
/// threshold, with the cluster's points as seeds and the `regions` as what they may grow into.
/// A low region touched by more than one cluster is left alone, so that neighbouring objects
/// never merge. One entry per cluster; all empty when there are no regions.
std::vector<LowPart> findLowParts(const Frame& frame, const Eigen::Vector4f& plane,
                                  const ParameterSet& params,
                                  const std::vector<ObjectCluster>& clusters,
                                  const LowRegions& regions);

}  // namespace lasergrasp::core
