#include "cloud/ObjectDetermination.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

}  // namespace lasergrasp::core
