#include "cloud/ClusterPixels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>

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
        const auto& cloud = s.clusters[std::size_t(i)].cloud;
        if (!cloud) continue;  // a cluster without points labels nothing
        for (const auto& p : cloud->points) {
            all->push_back({p.x, p.y, p.z});
            owner.push_back(i);
        }
    }
    if (all->empty() || !s.planeFound) return;
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(all);
    const double leaf = params.get(param::cloud_voxel_leaf_m);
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

constexpr int kLaserHaloPx = 3;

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

/// An sRGB pixel (BGR order, as OpenCV keeps it) as linear light in 0..1 (IEC 61966-2-1).
cv::Vec3f linearLight(const cv::Vec3b& bgr) {
    static const std::array<float, 256> lut = [] {
        std::array<float, 256> l{};
        for (int i = 0; i < 256; ++i) {
            const double s = i / 255.0;
            l[std::size_t(i)] =
                float(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
        }
        return l;
    }();
    return {lut[bgr[0]], lut[bgr[1]], lut[bgr[2]]};
}

/// Distance in linear light from `c` to colour `sample` under any light from `darkest` to
/// `brightest` times the sample's: the shadow model of Horprasert et al. (1999), in which shade
/// scales a colour but keeps its hue.
float distanceInAnyLight(const cv::Vec3f& c, const cv::Vec3f& sample, float darkest,
                         float brightest) {
    const float brightness = c.dot(sample) / std::max(sample.dot(sample), 1e-9f);
    return float(cv::norm(c - std::clamp(brightness, darkest, brightest) * sample));
}

/// Whether `c` is object colour `o` in some light rather than table colour `t` in its light or
/// in shadow down to `darkest`, and not a colour unlike both (nearer `o` than half the way to
/// `t`); false when `o` and `t` lie less than `contrast` apart.
bool objectColoured(const cv::Vec3f& c, const cv::Vec3f& o, const cv::Vec3f& t, float contrast,
                    float darkest) {
    constexpr float kAnyBrightness = std::numeric_limits<float>::infinity();
    const float separation = distanceInAnyLight(o, t, darkest, kAnyBrightness);
    const float offObject = distanceInAnyLight(c, o, 0.0f, kAnyBrightness);
    return separation >= contrast && offObject < 0.5f * separation &&
           offObject < distanceInAnyLight(c, t, darkest, kAnyBrightness);
}

/// The set pixel of `mask` nearest to `farEnd` on the line from there in direction -`out`.
std::optional<cv::Point> outermostPixel(const cv::Mat& mask, cv::Point farEnd, cv::Point out) {
    const cv::Rect image(cv::Point(), mask.size());
    for (cv::Point p = farEnd; image.contains(p); p -= out) {
        if (mask.at<std::uint8_t>(p)) return p;
    }
    return std::nullopt;
}

/// Where an object meets the table, its last pixels lie within the table's depth noise of it
/// and only their colour tells them from the table. Steps each side of `object` (a mask of
/// `colour`'s size) outward, line by line from the outermost object pixel, by up to
/// cloud.box.colour_px pixels while the next pixel is `allowed` and its colour is that object
/// pixel's in some light (shading and highlights vary a lot on an object) rather than the
/// table's, sampled cloud.box.colour_px + 1 pixels beyond, in its light or in the object's
/// shadow down to cloud.box.shadow_brightness. Lines whose object and table colours lie less
/// than cloud.box.colour_contrast apart are left alone. Within `laserLit` (the laser dot and
/// its halo) the laser's colour channel is left out of the comparison. Written by hand: a test
/// of a few pixels per line costs microseconds where a colour segmentation such as
/// cv::grabCut() would cost milliseconds per object.
template <typename Allowed>
void extendByColour(const cv::Mat& colour, cv::Mat& object, const cv::Rect& laserLit,
                    int laserChannel, const ParameterSet& params, Allowed allowed) {
    const int steps = params.get(param::cloud_box_colour_px);
    const float contrast = float(params.get(param::cloud_box_colour_contrast));
    const float darkest = float(params.get(param::cloud_box_shadow_brightness));
    const cv::Rect image(cv::Point(), colour.size());
    const auto at = [&](cv::Point p) { return linearLight(colour.at<cv::Vec3b>(p)); };
    // Within `laserLit` the laser adds light of its own colour: colours are compared without
    // that channel there, so the dot's halo on the table is not taken for a red object.
    cv::Vec3f withoutLaser(1.0f, 1.0f, 1.0f);
    withoutLaser[laserChannel] = 0.0f;
    const auto weights = [&](cv::Point p) {
        return laserLit.contains(p) ? withoutLaser : cv::Vec3f(1.0f, 1.0f, 1.0f);
    };
    const cv::Mat found = object.clone();  // extensions never feed each other
    // Each side: the direction outward and the direction along it.
    const std::pair<cv::Point, cv::Point> sides[] = {
        {{0, 1}, {1, 0}}, {{0, -1}, {1, 0}}, {{1, 0}, {0, 1}}, {{-1, 0}, {0, 1}}};
    for (const auto& [out, along] : sides) {
        const int lines = along.x != 0 ? colour.cols : colour.rows;
        const int depth = out.x != 0 ? colour.cols : colour.rows;
        const cv::Point farSide = out.x + out.y > 0 ? out * (depth - 1) : cv::Point();
        for (int line = 0; line < lines; ++line) {
            const auto edge = outermostPixel(found, along * line + farSide, out);
            if (!edge) continue;
            const cv::Point tableSample = *edge + out * (steps + 1);
            if (!image.contains(tableSample)) continue;
            const cv::Vec3f objectColour = at(*edge), tableColour = at(tableSample);
            for (cv::Point p = *edge + out; p != tableSample && allowed(p); p += out) {
                const cv::Vec3f w = weights(p);
                if (!objectColoured(at(p).mul(w), objectColour.mul(w), tableColour.mul(w), contrast,
                                    darkest))
                    break;
                object.at<std::uint8_t>(p) = 1;
            }
        }
    }
}

}  // namespace

cv::Mat clusterLabelImage(const Frame& frame, const TabletopSegmentation& segmentation,
                          const ParameterSet& params) {
    cv::Mat labels(frame.depth.size(), CV_32SC1, cv::Scalar(0));
    std::vector<int> all;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) all.push_back(int(i));
    labelPixels(frame, segmentation, all, cv::Rect(cv::Point(), frame.depth.size()),
                float(params.get(param::cloud_object_grow_height_m)), params,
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
                float(params.get(param::pose_target_min_height_m)), params,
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
                           int cluster, const ParameterSet& params,
                           const std::optional<LaserLight>& laser) {
    const ObjectCluster& c = segmentation.clusters[std::size_t(cluster)];
    const int band = params.get(param::cloud_box_band_px);
    const cv::Rect inner = grown(c.box, -band, frame.depth.size());
    if (inner.width <= 0 || inner.height <= 0 || !c.cloud || c.cloud->empty()) return c.box;
    const cv::Rect outer = grown(c.box, band, frame.depth.size());
    // Near the cluster: within 1.5 voxel leaves of its points, as clusterLabelImage() says, here
    // taken as a square in the image (at the cluster's nearest depth) and a range of depth,
    // which costs a morphological filter instead of a nearest-neighbour search per pixel.
    const float reach = float(1.5 * params.get(param::cloud_voxel_leaf_m));
    float nearest = std::numeric_limits<float>::infinity();
    for (const auto& p : c.cloud->points) nearest = std::min(nearest, p.z);
    const int radius = int(std::ceil(reach * frame.intrinsics.fx / std::max(nearest, 0.1f)));
    // Not a structured binding: C++17 lambdas cannot capture one (GCC allows it, clang not).
    const auto range = depthRangeNear(*c.cloud, frame.intrinsics, outer, radius);
    const cv::Mat& nearZ = range.first;
    const cv::Mat& farZ = range.second;
    const auto nearCluster = [&](int u, int v) {
        const float z = frame.depth.at<float>(v, u);
        const cv::Point local(u - outer.x, v - outer.y);
        return std::isfinite(z) && z > 0.0f && z >= nearZ.at<float>(local) - reach &&
               z <= farZ.at<float>(local) + reach;
    };
    const float minHeight = float(params.get(param::cloud_box_min_height_m));
    const Eigen::Vector4f& plane = segmentation.plane;
    cv::Mat object(outer.size(), CV_8UC1, cv::Scalar(0));
    object(cv::Rect(inner.tl() - outer.tl(), inner.size())) = 1;
    for (const cv::Rect& strip : ring(outer, inner)) {
        for (int v = strip.y; v < strip.br().y; ++v) {
            for (int u = strip.x; u < strip.br().x; ++u) {
                if (!nearCluster(u, v)) continue;
                const Eigen::Vector3f p =
                    frame.intrinsics.unproject(u, v, frame.depth.at<float>(v, u)).cast<float>();
                if (plane.head<3>().dot(p) + plane[3] >= minHeight)
                    object.at<std::uint8_t>(v - outer.y, u - outer.x) = 1;
            }
        }
    }
    if (frame.color.size() != frame.depth.size() || frame.color.type() != CV_8UC3)
        return cv::boundingRect(object) + outer.tl();
    // The dot's halo reaches a few pixels past its box.
    const cv::Rect laserLit =
        laser ? grown(cv::Rect(laser->box), kLaserHaloPx, frame.depth.size()) : cv::Rect();
    const int laserChannel = laser ? laser->channel : 0;  // any: laserLit is empty without one
    extendByColour(frame.color(outer), object, laserLit - outer.tl(), laserChannel, params,
                   [&](cv::Point local) {
                       // A silhouette seen at a grazing angle often has no depth: then colour alone
                       // decides.
                       const float z = frame.depth.at<float>(local + outer.tl());
                       return !(std::isfinite(z) && z > 0.0f) ||
                              nearCluster(local.x + outer.x, local.y + outer.y);
                   });
    return cv::boundingRect(object) + outer.tl();
}

}  // namespace lasergrasp::core
