#include "cloud/ClusterPixels.h"

#include <algorithm>
#include <cmath>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

namespace {

/// Labels the pixels of `area` that belong to the clusters listed (indices), as described at
/// clusterLabelImage(); `visit(u, v, p, index)` is called for each labelled pixel.
template <typename Visit>
void labelPixels(const Frame& frame, const TabletopSegmentation& s,
                 const std::vector<int>& clusters, const std::vector<cv::Rect>& areas,
                 float minHeight, const ParameterSet& params, Visit visit) {
    auto all = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<int> owner;
    for (const int i : clusters) {
        for (const auto& p : s.clusters[std::size_t(i)].cloud->points) {
            all->push_back({p.x, p.y, p.z});
            owner.push_back(i);
        }
    }
    if (all->empty() || !s.planeFound) return;
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(all);
    const double leaf = params.getDouble("cloud.voxel_leaf_m");
    const float reach2 = float(2.25 * leaf * leaf);
    std::vector<int> index(1);
    std::vector<float> distance2(1);
    for (const cv::Rect& area : areas) {
        for (int v = area.y; v < area.y + area.height; ++v) {
            for (int u = area.x; u < area.x + area.width; ++u) {
                const float z = frame.depth.at<float>(v, u);
                if (!std::isfinite(z) || z <= 0.0f) continue;
                const Eigen::Vector3f p = frame.intrinsics.unproject(u, v, z).cast<float>();
                if (s.plane.head<3>().dot(p) + s.plane[3] < minHeight) continue;
                if (tree.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, index, distance2) ==
                        1 &&
                    distance2[0] <= reach2) {
                    visit(u, v, p, owner[std::size_t(index[0])]);
                }
            }
        }
    }
}

/// `box` grown by `margin` pixels on every side, within the image.
cv::Rect grown(const cv::Rect& box, int margin, const cv::Size& image) {
    return cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin,
                    box.height + 2 * margin) &
           cv::Rect(cv::Point(), image);
}

/// The four strips of `outer` that lie outside `inner` (inner within outer; empty ones dropped).
std::vector<cv::Rect> ring(const cv::Rect& outer, const cv::Rect& inner) {
    std::vector<cv::Rect> strips = {
        {outer.x, outer.y, outer.width, inner.y - outer.y},
        {outer.x, inner.br().y, outer.width, outer.br().y - inner.br().y},
        {outer.x, inner.y, inner.x - outer.x, inner.height},
        {inner.br().x, inner.y, outer.br().x - inner.br().x, inner.height}};
    strips.erase(std::remove_if(strips.begin(), strips.end(),
                                [](const cv::Rect& r) { return r.width <= 0 || r.height <= 0; }),
                 strips.end());
    return strips;
}

}  // namespace

cv::Mat clusterLabelImage(const Frame& frame, const TabletopSegmentation& segmentation,
                          const ParameterSet& params) {
    cv::Mat labels(frame.depth.size(), CV_32SC1, cv::Scalar(0));
    std::vector<int> all;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) all.push_back(int(i));
    labelPixels(frame, segmentation, all, {cv::Rect(cv::Point(), frame.depth.size())},
                float(params.getDouble("cloud.object.grow_height_m")), params,
                [&](int u, int v, const Eigen::Vector3f&, int i) { labels.at<int>(v, u) = i + 1; });
    return labels;
}

CloudXYZRGBConstPtr clusterPointsAtFullResolution(const Frame& frame,
                                                  const TabletopSegmentation& segmentation,
                                                  int cluster, const ParameterSet& params) {
    auto points = std::make_shared<CloudXYZRGB>();
    if (cluster < 0 || std::size_t(cluster) >= segmentation.clusters.size()) return points;
    // The cluster's box, grown by a few pixels: its points are voxel centroids of every second
    // pixel, so the outermost pixels of the object may lie just outside it.
    constexpr int kMargin = 4;
    const cv::Rect area =
        grown(segmentation.clusters[std::size_t(cluster)].box, kMargin, frame.depth.size());
    labelPixels(frame, segmentation, {cluster}, {area},
                float(params.getDouble("pose.target.min_height_m")), params,
                [&](int u, int v, const Eigen::Vector3f& p, int) {
                    const cv::Vec3b bgr = frame.color.at<cv::Vec3b>(v, u);
                    pcl::PointXYZRGB q(bgr[2], bgr[1], bgr[0]);
                    q.x = p.x(), q.y = p.y(), q.z = p.z();
                    points->push_back(q);
                });
    points->is_dense = true;
    return points;
}

cv::Rect fullResolutionBox(const Frame& frame, const TabletopSegmentation& segmentation,
                           int cluster, const ParameterSet& params) {
    const cv::Rect box = segmentation.clusters[std::size_t(cluster)].box;
    const int band = params.getInt("cloud.box.band_px");
    const cv::Rect inner = grown(box, -band, frame.depth.size());
    if (inner.width <= 0 || inner.height <= 0) return box;
    const cv::Rect outer = grown(box, band, frame.depth.size());
    cv::Rect refined = inner;
    labelPixels(
        frame, segmentation, {cluster}, ring(outer, inner),
        float(params.getDouble("cloud.box.min_height_m")), params,
        [&](int u, int v, const Eigen::Vector3f&, int) { refined |= cv::Rect(u, v, 1, 1); });
    return refined;
}

}  // namespace lasergrasp::core
