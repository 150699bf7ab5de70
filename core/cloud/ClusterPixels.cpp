#include "cloud/ClusterPixels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

namespace {

/// Labels the pixels of `area` that belong to the clusters listed (indices), as described at
/// clusterLabelImage(); `visit(u, v, p, index)` is called for each labelled pixel.
template <typename Visit>
void labelPixels(const Frame& frame, const TabletopSegmentation& s,
                 const std::vector<int>& clusters, const cv::Rect& area, float minHeight,
                 const ParameterSet& params, Visit visit) {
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
    for (int v = area.y; v < area.y + area.height; ++v) {
        for (int u = area.x; u < area.x + area.width; ++u) {
            const float z = frame.depth.at<float>(v, u);
            if (!std::isfinite(z) || z <= 0.0f) continue;
            const Eigen::Vector3f p = frame.intrinsics.unproject(u, v, z).cast<float>();
            if (s.plane.head<3>().dot(p) + s.plane[3] < minHeight) continue;
            if (tree.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, index, distance2) == 1 &&
                distance2[0] <= reach2) {
                visit(u, v, p, owner[std::size_t(index[0])]);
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

/// The depth range of cluster `points` near each pixel of `area`: per pixel the nearest and
/// farthest depth of the points projected within `radius` px (+inf and -inf where none is).
std::pair<cv::Mat, cv::Mat> depthRangeNear(const CloudXYZRGB& points, const CameraIntrinsics& k,
                                           const cv::Rect& area, int radius) {
    cv::Mat nearZ(area.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
    cv::Mat farZ(area.size(), CV_32FC1, cv::Scalar(-std::numeric_limits<float>::infinity()));
    for (const auto& p : points) {
        const Eigen::Vector2d uv = k.project(p.getVector3fMap().cast<double>());
        const cv::Point pixel(int(std::lround(uv.x())) - area.x, int(std::lround(uv.y())) - area.y);
        if (pixel.x < 0 || pixel.y < 0 || pixel.x >= area.width || pixel.y >= area.height) continue;
        nearZ.at<float>(pixel) = std::min(nearZ.at<float>(pixel), p.z);
        farZ.at<float>(pixel) = std::max(farZ.at<float>(pixel), p.z);
    }
    const cv::Mat square =
        cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1});
    cv::erode(nearZ, nearZ, square);  // the minimum over the square
    cv::dilate(farZ, farZ, square);   // the maximum
    return {nearZ, farZ};
}

}  // namespace

cv::Mat clusterLabelImage(const Frame& frame, const TabletopSegmentation& segmentation,
                          const ParameterSet& params) {
    cv::Mat labels(frame.depth.size(), CV_32SC1, cv::Scalar(0));
    std::vector<int> all;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) all.push_back(int(i));
    labelPixels(frame, segmentation, all, cv::Rect(cv::Point(), frame.depth.size()),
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
    labelPixels(frame, segmentation, {cluster}, area,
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
    const ObjectCluster& c = segmentation.clusters[std::size_t(cluster)];
    const int band = params.getInt("cloud.box.band_px");
    const cv::Rect inner = grown(c.box, -band, frame.depth.size());
    if (inner.width <= 0 || inner.height <= 0 || !c.cloud || c.cloud->empty()) return c.box;
    const cv::Rect outer = grown(c.box, band, frame.depth.size());
    // Near the cluster: within 1.5 voxel leaves of its points, as clusterLabelImage() says, here
    // taken as a square in the image (at the cluster's nearest depth) and a range of depth,
    // which costs a morphological filter instead of a nearest-neighbour search per pixel.
    const float reach = float(1.5 * params.getDouble("cloud.voxel_leaf_m"));
    float nearest = std::numeric_limits<float>::infinity();
    for (const auto& p : c.cloud->points) nearest = std::min(nearest, p.z);
    const int radius = int(std::ceil(reach * frame.intrinsics.fx / std::max(nearest, 0.1f)));
    const auto [nearZ, farZ] = depthRangeNear(*c.cloud, frame.intrinsics, outer, radius);
    const float minHeight = float(params.getDouble("cloud.box.min_height_m"));
    const Eigen::Vector4f& plane = segmentation.plane;
    cv::Rect refined = inner;
    for (const cv::Rect& strip : ring(outer, inner)) {
        for (int v = strip.y; v < strip.br().y; ++v) {
            const float* depth = frame.depth.ptr<float>(v);
            for (int u = strip.x; u < strip.br().x; ++u) {
                const float z = depth[u];
                if (!std::isfinite(z) || z <= 0.0f) continue;
                const cv::Point local(u - outer.x, v - outer.y);
                if (z < nearZ.at<float>(local) - reach || z > farZ.at<float>(local) + reach)
                    continue;
                const Eigen::Vector3f p = frame.intrinsics.unproject(u, v, z).cast<float>();
                if (plane.head<3>().dot(p) + plane[3] < minHeight) continue;
                refined |= cv::Rect(u, v, 1, 1);
            }
        }
    }
    return refined;
}

}  // namespace lasergrasp::core
