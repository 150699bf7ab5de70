#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

struct ObjectCluster;

/// Height of every pixel above the table plane (metres, CV_32F) after a 5x5 median, which
/// removes the depth noise but keeps edges and thin parts; pixels without depth count as table.
cv::Mat smoothedHeightAboveTable(const Frame& frame, const Eigen::Vector4f& plane);

/// The low, flat parts of one cluster's object that its height threshold cut off.
struct LowPart {
    cv::Rect box;  ///< image box of the part (empty when there is none)
    std::shared_ptr<CloudXYZRGB>
        points;  ///< its points under the object height threshold (camera frame)
};

/// Finds, for each cluster, the low, flat parts of its object that the cluster's height
/// threshold cut off (a fork handle lies within millimetres of the table): a hysteresis
/// threshold, with the cluster's points as seeds and the smoothed height map above
/// cloud.object.grow_height_m as the region they may grow into. A low region touched by more
/// than one cluster is left alone, so that neighbouring objects never merge. One entry per
/// cluster; all empty when cloud.object.grow_enabled is off.
std::vector<LowPart> findLowParts(const Frame& frame, const Eigen::Vector4f& plane,
                                  const ParameterSet& params,
                                  const std::vector<ObjectCluster>& clusters);

}  // namespace lasergrasp::core
