#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <opencv2/core.hpp>

#include "cloud/TabletopSegmenter.h"
#include "sensor/CameraIntrinsics.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// Which table-top cluster is the locked object, by the paper's Eq. (1), and why (not).
struct ObjectDetermination {
    int cluster = -1;               ///< index into TabletopSegmentation::clusters; -1: none
    double distance = 0.0;          ///< Eq. (1) distance of that cluster (normalised image units)
    std::vector<double> distances;  ///< Eq. (1) distance of every cluster, in cluster order
    std::string status;  ///< "object: cluster 2 of 5 (412 points) ...", "no object under ..."

    /// Whether a cluster was chosen.
    bool found() const { return cluster >= 0; }
};

/// The paper's Eq. (1): the locked box's centre in normalised image coordinates
/// ((u - cx) / fx, (v - cy) / fy) against each cluster centroid's (X / Z, Y / Z); the nearest
/// cluster wins when its distance is under `threshold`, otherwise there is no object under the
/// laser. Normalised coordinates make the threshold independent of the image size.
ObjectDetermination determineObject(const cv::Rect2f& lockedBox,
                                    const TabletopSegmentation& segmentation,
                                    const CameraIntrinsics& intrinsics, double threshold);

/// The surface the camera sees at `pixel`: the median of the valid depths within `radiusPx`,
/// unprojected (camera frame, metres); nullopt where none is valid. The laser's light does not
/// reach the depth camera's infrared, so the depth under the dot is the object's.
std::optional<Eigen::Vector3f> surfacePointAt(const Frame& frame, cv::Point2f pixel, int radiusPx);

/// The cluster with a point within `maxDistanceM` of `point`, the nearest such; -1 when none.
/// Where object boxes nest (a box on another, one behind another), it tells which object the
/// dot is on, where the smallest box containing it need not be.
int clusterHoldingPoint(const TabletopSegmentation& segmentation, const Eigen::Vector3f& point,
                        float maxDistanceM);

}  // namespace lasergrasp::core
