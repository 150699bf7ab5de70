#include "cloud/ClusterFootprint.h"

#include <algorithm>
#include <cmath>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <opencv2/imgproc.hpp>

#include "cloud/TabletopSegmenter.h"

namespace lasergrasp::core {

namespace {

constexpr int kUnowned = -1;
constexpr int kShared = -2;

/// For each connected low region, the one cluster whose points fall in it, or kUnowned/kShared.
std::vector<int> regionOwners(const cv::Mat& regions, int regionCount,
                              const std::vector<ObjectCluster>& clusters,
                              const CameraIntrinsics& k) {
    std::vector<int> owner(static_cast<std::size_t>(regionCount), kUnowned);
    const cv::Rect image(0, 0, regions.cols, regions.rows);
    for (int i = 0; i < static_cast<int>(clusters.size()); ++i) {
        if (!clusters[i].cloud) continue;
        for (const auto& pt : clusters[i].cloud->points) {
            const Eigen::Vector2d uv = k.project(pt.getVector3fMap().cast<double>());
            const cv::Point pixel(int(std::lround(uv.x())), int(std::lround(uv.y())));
            if (!image.contains(pixel)) continue;
            const int region = regions.at<int>(pixel);
            if (region == 0) continue;
            int& o = owner[static_cast<std::size_t>(region)];
            o = (o == kUnowned || o == i) ? i : kShared;
        }
    }
    return owner;
}

/// The growth threshold is at least this many times the table's own height noise.
constexpr double kNoiseSigmas = 5.0;

/// Robust spread (1.4826 x median absolute height) of the smoothed height over the table's
/// pixels, sampled on a grid: a real sensor's table is noisier and less flat than the simulated
/// one, and growing into its noise would swallow the table around every object.
double tableNoiseSigma(const cv::Mat& height, const ParameterSet& params) {
    const float inlier = float(params.get(param::cloud_plane_distance_m));
    std::vector<float> absolute;
    for (int v = 0; v < height.rows; v += 4) {
        const float* row = height.ptr<float>(v);
        for (int u = 0; u < height.cols; u += 4) {
            if (row[u] != 0.0f && std::abs(row[u]) < inlier) absolute.push_back(std::abs(row[u]));
        }
    }
    if (absolute.empty()) return 0.0;
    auto middle = absolute.begin() + std::ptrdiff_t(absolute.size() / 2);
    std::nth_element(absolute.begin(), middle, absolute.end());
    return 1.4826 * double(*middle);
}

/// Height of every pixel above the table plane (metres, CV_32F) after a 5x5 median; pixels
/// without depth count as table.
cv::Mat smoothedHeightAboveTable(const Frame& frame, const Eigen::Vector4f& plane) {
    const auto& k = frame.intrinsics;
    // A pixel's height is (n . ray) z + d, with ray = ((u - cx) / fx, (v - cy) / fy, 1).
    std::vector<float> rayX(std::size_t(frame.depth.cols));
    for (int u = 0; u < frame.depth.cols; ++u)
        rayX[std::size_t(u)] = plane[0] * float((u - k.cx) / k.fx);
    cv::Mat height(frame.depth.size(), CV_32F, cv::Scalar(0));
    for (int v = 0; v < frame.depth.rows; ++v) {
        const float* depthRow = frame.depth.ptr<float>(v);
        float* heightRow = height.ptr<float>(v);
        const float rayYZ = plane[1] * float((v - k.cy) / k.fy) + plane[2];
        for (int u = 0; u < frame.depth.cols; ++u) {
            const float z = depthRow[u];
            if (std::isfinite(z) && z > 0.0f)
                heightRow[u] = (rayX[std::size_t(u)] + rayYZ) * z + plane[3];
        }
    }
    cv::Mat smoothed;
    cv::medianBlur(height, smoothed, 5);
    return smoothed;
}

}  // namespace

LowRegions findLowRegions(const Frame& frame, const Eigen::Vector4f& plane,
                          const ParameterSet& params) {
    LowRegions out;
    if (!params.get(param::cloud_object_grow_enabled)) return out;
    const cv::Mat height = smoothedHeightAboveTable(frame, plane);
    const double threshold = std::max(params.get(param::cloud_object_grow_height_m),
                                      kNoiseSigmas * tableNoiseSigma(height, params));
    cv::Mat low = (height > threshold) & (height < params.get(param::cloud_object_max_height_m));
    cv::morphologyEx(low, low, cv::MORPH_OPEN, cv::Mat());  // drops single noisy pixels
    cv::Mat centroids;
    out.count = cv::connectedComponentsWithStats(low, out.labels, out.stats, centroids, 8, CV_32S);
    return out;
}

std::vector<LowPart> findLowParts(const Frame& frame, const Eigen::Vector4f& plane,
                                  const ParameterSet& params,
                                  const std::vector<ObjectCluster>& clusters,
                                  const LowRegions& low) {
    std::vector<LowPart> parts(clusters.size());
    if (low.count < 2 || clusters.empty()) return parts;
    const cv::Mat& regions = low.labels;
    const cv::Mat& stats = low.stats;
    const int count = low.count;
    const std::vector<int> owner = regionOwners(regions, count, clusters, frame.intrinsics);
    const int stride = std::max(1, params.get(param::cloud_stride));
    const float minHeight = float(params.get(param::cloud_object_min_height_m));
    const auto& k = frame.intrinsics;
    for (int region = 1; region < count; ++region) {
        const int o = owner[static_cast<std::size_t>(region)];
        if (o < 0) continue;
        const cv::Rect box(
            stats.at<int>(region, cv::CC_STAT_LEFT), stats.at<int>(region, cv::CC_STAT_TOP),
            stats.at<int>(region, cv::CC_STAT_WIDTH), stats.at<int>(region, cv::CC_STAT_HEIGHT));
        LowPart& part = parts[static_cast<std::size_t>(o)];
        part.box |= box;
        if (!part.points) part.points = std::make_shared<CloudXYZRGB>();
        // The cluster already has the points above the object threshold; add the ones below it,
        // on the cloud stage's pixel grid.
        for (int v = box.y - box.y % stride; v < box.y + box.height; v += stride) {
            for (int u = box.x - box.x % stride; u < box.x + box.width; u += stride) {
                if (v < box.y || u < box.x || regions.at<int>(v, u) != region) continue;
                const float z = frame.depth.at<float>(v, u);
                if (!std::isfinite(z) || z <= 0.0f) continue;
                const Eigen::Vector3d p = k.unproject(u, v, z);
                if (plane.head<3>().dot(p.cast<float>()) + plane[3] >= minHeight) continue;
                pcl::PointXYZRGB point;
                point.getVector3fMap() = p.cast<float>();
                const cv::Vec3b bgr = frame.color.at<cv::Vec3b>(v, u);
                point.r = bgr[2];
                point.g = bgr[1];
                point.b = bgr[0];
                part.points->push_back(point);
            }
        }
    }
    return parts;
}

}  // namespace lasergrasp::core
