#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cloud/TabletopSegmenter.h"
#include "sensor/CameraIntrinsics.h"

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

}  // namespace lasergrasp::core
