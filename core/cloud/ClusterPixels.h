#pragma once

#include <opencv2/core.hpp>

#include "cloud/CloudTypes.h"
#include "cloud/TabletopSegmenter.h"
#include "params/ParameterTable.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// Which cluster each pixel of the frame shows (CV_32S: cluster index + 1, 0 none): the pixel's
/// point lies cloud.object.grow_height_m above the table and within 1.5 voxel leaves of a point
/// of that cluster. The clusters are voxel-sampled; this takes them back to pixels.
cv::Mat clusterLabelImage(const Frame& frame, const TabletopSegmentation& segmentation,
                          const ParameterSet& params);

/// The image box of cluster `cluster` (an index) from its pixels at full resolution: the cluster
/// holds voxel centroids of every second pixel, whose box lies a pixel or two inside the object's
/// outline. Within cloud.box.band_px of that box, a pixel counts when its point lies
/// cloud.box.min_height_m above the table (over the table's depth noise) and near the cluster
/// (its points within 1.5 voxel leaves across the image and in depth); the box's interior is
/// kept as it is. Where the object meets the table, its last pixels stand within the depth
/// noise of it: each side then grows by up to cloud.box.colour_px pixels whose colour is the
/// object's rather than the table's, in light or in the object's shadow; near the `laser` dot
/// (whose light is neither) without the laser's colour channel.
cv::Rect fullResolutionBox(const Frame& frame, const TabletopSegmentation& segmentation,
                           int cluster, const ParameterSet& params,
                           const std::optional<LaserLight>& laser = std::nullopt);

/// Every pixel's point of cluster `cluster` (an index) at the camera's full resolution, at least
/// pose.target.min_height_m above the table (above the table's noise, whose points would not move
/// with the object and would hold a registration back), where
/// the cluster itself holds one point per 5 mm voxel of every second pixel: the pose stage
/// registers these. Empty when the index is out of range or the table plane was not found.
CloudXYZRGBConstPtr clusterPointsAtFullResolution(const Frame& frame,
                                                  const TabletopSegmentation& segmentation,
                                                  int cluster, const ParameterSet& params);

}  // namespace lasergrasp::core
