#include "cloud/ObjectDetermination.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

namespace {

std::string describe(const ObjectCluster& c, int index, std::size_t count, double distance) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "object: cluster %d of %zu (%d points) at (%.3f, %.3f, %.3f) m, Eq. (1) "
                  "distance %.3f",
                  index + 1, count, c.points, c.centroid.x(), c.centroid.y(), c.centroid.z(),
                  distance);
    return text;
}

}  // namespace

ObjectDetermination determineObject(const cv::Rect2f& lockedBox,
                                    const TabletopSegmentation& segmentation,
                                    const CameraIntrinsics& k, double threshold) {
    ObjectDetermination out;
    if (segmentation.clusters.empty()) {
        out.status = "no object under the laser: " + segmentation.status;
        return out;
    }
    const double boxX = (lockedBox.x + 0.5 * lockedBox.width - k.cx) / k.fx;
    const double boxY = (lockedBox.y + 0.5 * lockedBox.height - k.cy) / k.fy;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) {
        const Eigen::Vector3f& c = segmentation.clusters[i].centroid;
        const double d = c.z() > 0.0f ? std::hypot(c.x() / c.z() - boxX, c.y() / c.z() - boxY)
                                      : INFINITY;  // a centroid behind the camera never matches
        out.distances.push_back(d);
        if (d < threshold && (out.cluster < 0 || d < out.distance)) {
            out.cluster = static_cast<int>(i);
            out.distance = d;
        }
    }
    if (!out.found()) {
        char text[120];
        std::snprintf(text, sizeof text,
                      "no object under the laser: no cluster centroid within %.3f of the "
                      "locked box (nearest %.3f)",
                      threshold, *std::min_element(out.distances.begin(), out.distances.end()));
        out.status = text;
        return out;
    }
    out.status = describe(segmentation.clusters[std::size_t(out.cluster)], out.cluster,
                          segmentation.clusters.size(), out.distance);
    return out;
}

std::optional<Eigen::Vector3f> surfacePointAt(const Frame& frame, cv::Point2f pixel, int radiusPx) {
    if (!frame.hasDepth()) return std::nullopt;
    const cv::Point centre(int(std::lround(pixel.x)), int(std::lround(pixel.y)));
    const cv::Rect window =
        cv::Rect(centre.x - radiusPx, centre.y - radiusPx, 2 * radiusPx + 1, 2 * radiusPx + 1) &
        cv::Rect(0, 0, frame.depth.cols, frame.depth.rows);
    std::vector<float> depths;
    for (int v = window.y; v < window.br().y; ++v) {
        for (int u = window.x; u < window.br().x; ++u) {
            const float z = frame.depth.at<float>(v, u);
            if (std::isfinite(z) && z > 0.0f) depths.push_back(z);
        }
    }
    if (depths.empty()) return std::nullopt;
    const auto middle = depths.begin() + std::ptrdiff_t(depths.size() / 2);
    std::nth_element(depths.begin(), middle, depths.end());
    return frame.intrinsics.unproject(pixel.x, pixel.y, *middle).cast<float>();
}

int clusterHoldingPoint(const TabletopSegmentation& segmentation, const Eigen::Vector3f& point,
                        float maxDistanceM) {
    int best = -1;
    float bestSquared = maxDistanceM * maxDistanceM;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) {
        const auto& cloud = segmentation.clusters[i].cloud;
        if (!cloud) continue;
        for (const auto& p : cloud->points) {
            const float d = (p.getVector3fMap() - point).squaredNorm();
            if (d <= bestSquared) {
                bestSquared = d;
                best = int(i);
            }
        }
    }
    return best;
}

}  // namespace lasergrasp::core
