#include "cloud/TabletopSegmenter.h"

#include "cloud/ClusterPixels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <opencv2/imgproc.hpp>

#include "cloud/CameraGridSearch.h"
#include "cloud/ClusterFootprint.h"
#include "cloud/ConvexSplitter.h"
#include "cloud/DepthToCloud.h"
#include "common/StageThreads.h"

namespace lasergrasp::core {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZRGB>;

/// Fewer points in the working range than this: no table to fit.
constexpr std::size_t kMinWorkingPoints = 100;
constexpr const char* kNoWorkingDepth = "no valid depth in the working range";
constexpr const char* kTooFewWorkingPoints = "too few depth points in the working range";
constexpr const char* kNoPlane = "no table plane found";

/// The pass-through on z, x and y (cloud.pass.*), in place of each point it drops a NaN, so that
/// the cloud stays the camera's grid for the image-space search of the clusters (gridSample()
/// gives the kept points as a dense cloud). `kept`: how many points it keeps.
Cloud::Ptr passThroughOrganized(const Cloud& in, const ParameterSet& p, std::size_t& kept) {
    auto out = std::make_shared<Cloud>(in);
    const float zMin = float(p.get(param::cloud_pass_z_min_m));
    const float zMax = float(p.get(param::cloud_pass_z_max_m));
    const float xMax = float(p.get(param::cloud_pass_x_max_m));
    const float yMax = float(p.get(param::cloud_pass_y_max_m));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    kept = 0;
    for (auto& pt : out->points) {
        // The comparisons are false for NaN, so an invalid point stays invalid.
        if (pt.z >= zMin && pt.z <= zMax && std::abs(pt.x) <= xMax && std::abs(pt.y) <= yMax) {
            ++kept;
        } else {
            pt.x = pt.y = pt.z = nan;
        }
    }
    return out;
}

/// The valid points of every `step`-th row and column of an organized cloud, as a dense cloud:
/// step 1 every point the pass-through kept, step 2 the table's RANSAC sample (which needs no
/// more points than the voxel grid gives it).
Cloud::Ptr gridSample(const Cloud& organized, int step) {
    auto out = std::make_shared<Cloud>();
    for (std::uint32_t v = 0; v < organized.height; v += std::uint32_t(step)) {
        for (std::uint32_t u = 0; u < organized.width; u += std::uint32_t(step)) {
            const auto& pt = organized.at(int(u), int(v));
            if (std::isfinite(pt.z)) out->push_back(pt);
        }
    }
    return out;
}

Cloud::Ptr voxelize(const Cloud::Ptr& in, double leaf) {
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    grid.setInputCloud(in);
    grid.setLeafSize(leaf, leaf, leaf);
    auto out = std::make_shared<Cloud>();
    grid.filter(*out);
    return out;
}

/// A table plane and the share of the points it held when RANSAC fit it.
struct TablePlane {
    Eigen::Vector4f coefficients = Eigen::Vector4f::Zero();  ///< ax + by + cz + d = 0
    double fitInlierShare = 0.0;
};

/// The plane with its normal toward the camera, so that "above" means a positive distance.
Eigen::Vector4f towardCamera(const Eigen::Vector4f& plane) {
    return plane[3] < 0 ? Eigen::Vector4f(-plane) : plane;
}

/// RANSAC plane of `cloud`, when it holds cloud.plane.min_inlier_share of the points.
std::optional<TablePlane> fitPlane(const Cloud::Ptr& cloud, const ParameterSet& p) {
    pcl::SACSegmentation<pcl::PointXYZRGB> sac;
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(p.get(param::cloud_plane_distance_m));
    sac.setMaxIterations(p.get(param::cloud_plane_max_iterations));
    sac.setInputCloud(cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    sac.segment(inliers, coefficients);
    const double share =
        double(inliers.indices.size()) / double(std::max<std::size_t>(1, cloud->size()));
    if (coefficients.values.size() != 4 || share < p.get(param::cloud_plane_min_inlier_share)) {
        return std::nullopt;
    }
    const Eigen::Vector4f plane(coefficients.values[0], coefficients.values[1],
                                coefficients.values[2], coefficients.values[3]);
    return TablePlane{towardCamera(plane), share};
}

/// The `previous` frame's plane refined by least squares on its inliers in `cloud` (PCL's plane
/// model), while it holds at least its fit's share of the points less
/// cloud.plane.track_inlier_loss: the table of a live camera rarely moves, and the refinement
/// follows a slow drift. None when it lost more (the camera or the table moved; objects cover
/// it): then RANSAC fits again.
std::optional<TablePlane> trackPlane(const Cloud::Ptr& cloud, const TablePlane& previous,
                                     const ParameterSet& p) {
    const double loss = p.get(param::cloud_plane_track_inlier_loss);
    if (loss <= 0.0 || cloud->size() < kMinWorkingPoints) return std::nullopt;
    pcl::SampleConsensusModelPlane<pcl::PointXYZRGB> model(cloud);
    const Eigen::VectorXf coefficients = previous.coefficients;
    pcl::Indices inliers;
    model.selectWithinDistance(coefficients, p.get(param::cloud_plane_distance_m), inliers);
    const double share = double(inliers.size()) / double(cloud->size());
    if (share < previous.fitInlierShare - loss ||
        share < p.get(param::cloud_plane_min_inlier_share))
        return std::nullopt;
    Eigen::VectorXf refined;
    model.optimizeModelCoefficients(inliers, coefficients, refined);
    if (refined.size() != 4 || !refined.allFinite()) return std::nullopt;
    return TablePlane{towardCamera(refined.head<4>()), previous.fitInlierShare};
}

/// The table of `cloud`: the previous frame's while it holds, else RANSAC's; out.plane* say
/// which, out.planeFound whether there is one.
void findTable(const Cloud::Ptr& cloud, const ParameterSet& p,
               const std::optional<TablePlane>& previous, TabletopSegmentation& out) {
    std::optional<TablePlane> table = previous ? trackPlane(cloud, *previous, p) : std::nullopt;
    out.planeTracked = table.has_value();
    if (!table) table = fitPlane(cloud, p);
    out.planeFound = table.has_value();
    if (!table) return;
    out.plane = table->coefficients;
    out.planeFitInlierShare = table->fitInlierShare;
}

Cloud::Ptr removeOutliers(const Cloud::Ptr& cluster, const ParameterSet& p) {
    if (!p.get(param::cloud_outlier_enabled)) return cluster;
    pcl::StatisticalOutlierRemoval<pcl::PointXYZRGB> sor;
    sor.setInputCloud(cluster);
    sor.setMeanK(p.get(param::cloud_outlier_mean_k));
    sor.setStddevMulThresh(p.get(param::cloud_outlier_stddev));
    auto out = std::make_shared<Cloud>();
    sor.filter(*out);
    return out->empty() ? cluster : out;
}

ObjectCluster describeCluster(const Cloud::Ptr& cloud, const CameraIntrinsics& k) {
    ObjectCluster c;
    c.cloud = cloud;
    c.points = static_cast<int>(cloud->size());
    float u0 = 1e9f, v0 = 1e9f, u1 = -1e9f, v1 = -1e9f;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& pt : cloud->points) {
        sum += pt.getVector3fMap();
        const Eigen::Vector2d uv = k.project(pt.getVector3fMap().cast<double>());
        u0 = std::min(u0, float(uv.x()));
        v0 = std::min(v0, float(uv.y()));
        u1 = std::max(u1, float(uv.x()));
        v1 = std::max(v1, float(uv.y()));
    }
    c.centroid = sum / float(std::max(1, c.points));
    const cv::Rect image(0, 0, k.width, k.height);
    c.box = cv::Rect(cv::Point(int(std::floor(u0)), int(std::floor(v0))),
                     cv::Point(int(std::ceil(u1)) + 1, int(std::ceil(v1)) + 1)) &
            image;
    return c;
}

/// Euclidean clusters of `cloud`'s points, with a k-d tree; with `search`, of the points of
/// `indices` only, searched by it.
std::vector<pcl::PointIndices> euclideanClusters(
    const Cloud::Ptr& cloud, const ParameterSet& p, const pcl::IndicesPtr& indices = nullptr,
    const pcl::search::Search<pcl::PointXYZRGB>::Ptr& search = nullptr) {
    std::vector<pcl::PointIndices> clusters;
    if (indices ? indices->empty() : cloud->empty()) return clusters;
    pcl::EuclideanClusterExtraction<pcl::PointXYZRGB> ec;
    ec.setSearchMethod(search ? search : std::make_shared<pcl::search::KdTree<pcl::PointXYZRGB>>());
    ec.setClusterTolerance(p.get(param::cloud_cluster_tolerance_m));
    ec.setMinClusterSize(p.get(param::cloud_cluster_min_points));
    // No upper bound here: a region too large for an object is dropped below, and reported.
    ec.setMaxClusterSize(std::numeric_limits<int>::max());
    ec.setInputCloud(cloud);
    if (indices) ec.setIndices(indices);
    ec.extract(clusters);
    return clusters;
}

/// The indices of `cloud`'s points between the object heights above `plane`.
pcl::IndicesPtr aboveTableIndices(const Cloud& cloud, const Eigen::Vector4f& plane,
                                  const ParameterSet& p) {
    const float minH = static_cast<float>(p.get(param::cloud_object_min_height_m));
    const float maxH = static_cast<float>(p.get(param::cloud_object_max_height_m));
    auto out = std::make_shared<pcl::Indices>();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const float h = plane.head<3>().dot(cloud[i].getVector3fMap()) + plane[3];
        if (h > minH && h < maxH) out->push_back(pcl::index_t(i));  // false for NaN
    }
    return out;
}

/// Steps 1-6 of the class comment with the voxel grid (cloud.method "voxel"): the clusters'
/// point clouds and the `low` regions they may grow into, or none and out.status when there is
/// no table to stand on.
std::vector<Cloud::Ptr> voxelClusters(const Frame& frame, const ParameterSet& p,
                                      const std::optional<TablePlane>& previous,
                                      TabletopSegmentation& out, LowRegions& low) {
    Cloud::Ptr cloud = timeStage(out.timings, "pass-through", [&] {
        std::size_t kept = 0;
        return gridSample(
            *passThroughOrganized(*depthToCloud(frame, p.get(param::cloud_stride)), p, kept), 1);
    });
    if (cloud->size() < kMinWorkingPoints) {
        out.status = cloud->empty() ? kNoWorkingDepth : kTooFewWorkingPoints;
        return {};
    }
    cloud = timeStage(out.timings, "voxel",
                      [&] { return voxelize(cloud, p.get(param::cloud_voxel_leaf_m)); });
    out.filtered = cloud;
    timeStage(out.timings, "plane", [&] { findTable(cloud, p, previous, out); });
    if (!out.planeFound) {
        out.status = kNoPlane;
        return {};
    }
    low =
        timeStage(out.timings, "low regions", [&] { return findLowRegions(frame, out.plane, p); });
    return timeStage(out.timings, "clusters", [&] {
        auto objects = std::make_shared<Cloud>(*cloud, *aboveTableIndices(*cloud, out.plane, p));
        std::vector<Cloud::Ptr> clusters;
        for (const auto& indices : euclideanClusters(objects, p))
            clusters.push_back(std::make_shared<Cloud>(*objects, indices.indices));
        return clusters;
    });
}

/// Drops from `indices` the points of the organized `cloud` (every `stride`-th pixel) whose
/// pixel lies in one of `boxes`.
void dropInside(pcl::Indices& indices, const Cloud& cloud, int stride,
                const std::vector<cv::Rect>& boxes) {
    if (boxes.empty()) return;
    const auto inAnyBox = [&](pcl::index_t i) {
        const cv::Point pixel(int(std::size_t(i) % cloud.width) * stride,
                              int(std::size_t(i) / cloud.width) * stride);
        return std::any_of(boxes.begin(), boxes.end(),
                           [&](const cv::Rect& box) { return box.contains(pixel); });
    };
    indices.erase(std::remove_if(indices.begin(), indices.end(), inAnyBox), indices.end());
}

/// The same in the camera's image grid (cloud.method "organized"): RANSAC on the points of
/// every second row and column of the grid, the Euclidean clusters searched among the grid's
/// neighbours (CameraGridSearch: no voxel grid of the whole cloud, no k-d tree), each cluster
/// then voxel sampled as the voxel path's are, so that the stages after it see the density they
/// are tuned for. The `low` regions are found on the second core meanwhile: the search of the
/// clusters runs on one thread. The points in the boxes of the `kept` clusters are left out of
/// the search; a table fit again (the camera moved) keeps none of them.
std::vector<Cloud::Ptr> organizedClusters(const Frame& frame, const ParameterSet& p,
                                          const std::optional<TablePlane>& previous,
                                          std::vector<ObjectCluster>& kept,
                                          TabletopSegmentation& out, LowRegions& low) {
    std::size_t working = 0;
    const int stride = p.get(param::cloud_stride);
    const Cloud::Ptr cloud = timeStage(out.timings, "pass-through", [&] {
        return passThroughOrganized(*depthToCloud(frame, stride), p, working);
    });
    if (working < kMinWorkingPoints) {
        out.status = working == 0 ? kNoWorkingDepth : kTooFewWorkingPoints;
        return {};
    }
    const Cloud::Ptr sample = timeStage(out.timings, "sample", [&] {
        out.filtered = gridSample(*cloud, 1);
        return gridSample(*cloud, 2);
    });
    timeStage(out.timings, "plane", [&] { findTable(sample, p, previous, out); });
    if (!out.planeFound) {
        out.status = kNoPlane;
        return {};
    }
    if (!out.planeTracked) kept.clear();
    return timeStage(out.timings, "clusters", [&] {
        const double leaf = p.get(param::cloud_voxel_leaf_m);
        const int minPoints = p.get(param::cloud_cluster_min_points);
        const auto search = std::make_shared<CameraGridSearch>(frame.intrinsics, stride);
        std::vector<cv::Rect> keptBoxes;
        for (const ObjectCluster& c : kept) keptBoxes.push_back(c.box);
        std::vector<pcl::PointIndices> found;
        concurrently(
            [&] {
                const pcl::IndicesPtr above = aboveTableIndices(*cloud, out.plane, p);
                dropInside(*above, *cloud, stride, keptBoxes);
                found = euclideanClusters(cloud, p, above, search);
            },
            [&] { low = findLowRegions(frame, out.plane, p); });
        std::vector<Cloud::Ptr> clusters;
        for (auto& cluster : inParallel(found.size(), [&](std::size_t i) {
                 return voxelize(std::make_shared<Cloud>(*cloud, found[i].indices), leaf);
             })) {
            // cloud.cluster.min_points counts voxels, as in the voxel path.
            if (int(cluster->size()) >= minPoints) clusters.push_back(std::move(cluster));
        }
        return clusters;
    });
}

/// Side of the blocks whose mean depth tells whether the scene moved: 256 pixels average the
/// sensor's noise (a few millimetres per pixel) well below a moved object's centimetres.
constexpr int kChangeBlockPx = 16;
/// A block whose share of valid pixels changed by more than this moved (an arm or a hand came
/// in, or left).
constexpr double kChangedValidShare = 0.25;

DepthBlocks depthBlocks(const cv::Mat& depth) {
    DepthBlocks out;
    if (depth.empty() || depth.type() != CV_32F) return out;
    const cv::Mat valid = (depth == depth) & (depth > 0.0f);  // NaN == NaN is false
    cv::Mat filled = cv::Mat::zeros(depth.size(), CV_32F);
    depth.copyTo(filled, valid);
    cv::Mat validF;
    valid.convertTo(validF, CV_32F, 1.0 / 255.0);
    const cv::Size blocks(depth.cols / kChangeBlockPx, depth.rows / kChangeBlockPx);
    cv::Mat sums;
    cv::resize(filled, sums, blocks, 0, 0, cv::INTER_AREA);
    cv::resize(validF, out.validShare, blocks, 0, 0, cv::INTER_AREA);
    cv::divide(sums, cv::max(out.validShare, 1e-6), out.meanDepth);
    return out;
}

/// The blocks (CV_8U, non-zero) whose mean depth moved by more than `maxChangeM` between
/// `then` and `now`, or whose valid share changed by more than kChangedValidShare; an empty
/// mask when the two cannot be compared (no blocks, different sizes, or a maxChangeM of 0):
/// then everything may have moved.
cv::Mat movedBlocks(const DepthBlocks& now, const DepthBlocks& then, double maxChangeM) {
    if (maxChangeM <= 0.0 || now.meanDepth.empty() || now.meanDepth.size() != then.meanDepth.size())
        return {};
    const cv::Mat bothValid = (now.validShare > 0.5) & (then.validShare > 0.5);
    const cv::Mat moved = (cv::abs(now.meanDepth - then.meanDepth) > maxChangeM) & bothValid;
    return moved | (cv::abs(now.validShare - then.validShare) > kChangedValidShare);
}

/// The clusters of `previous` whose box, grown by a block, meets no block of `moved`.
std::vector<ObjectCluster> clustersAwayFrom(const std::vector<ObjectCluster>& previous,
                                            const cv::Mat& moved) {
    std::vector<ObjectCluster> away;
    const cv::Rect blocks(0, 0, moved.cols, moved.rows);
    for (const ObjectCluster& c : previous) {
        const cv::Point first(c.box.x / kChangeBlockPx - 1, c.box.y / kChangeBlockPx - 1);
        const cv::Point last((c.box.br().x - 1) / kChangeBlockPx + 1,
                             (c.box.br().y - 1) / kChangeBlockPx + 1);
        const cv::Rect near = cv::Rect(first, last + cv::Point(1, 1)) & blocks;
        if (near.empty() || cv::countNonZero(moved(near)) == 0) away.push_back(c);
    }
    return away;
}

/// `then` with the `moved` blocks taken from `now`: the depth each block's clusters were found
/// in when only those were searched again. Each block keeps its own reference, so a slow drift
/// is measured from where its objects were found and never hides in small steps.
DepthBlocks withMovedBlocks(const DepthBlocks& then, const DepthBlocks& now, const cv::Mat& moved) {
    DepthBlocks out{then.meanDepth.clone(), then.validShare.clone()};
    now.meanDepth.copyTo(out.meanDepth, moved);
    now.validShare.copyTo(out.validShare, moved);
    return out;
}

/// Joins to each of the first `count` of out.clusters the low parts of its object that its
/// height threshold cut off; the others (kept from an earlier frame) have theirs already, but
/// take part so that no low region they touch is given to a neighbour.
void growLowParts(const Frame& frame, const ParameterSet& params, const LowRegions& low,
                  std::size_t count, TabletopSegmentation& out) {
    const auto lowParts = findLowParts(frame, out.plane, params, out.clusters, low);
    for (std::size_t i = 0; i < std::min(count, lowParts.size()); ++i) {
        if (!lowParts[i].points || lowParts[i].points->empty()) continue;
        auto merged = std::make_shared<Cloud>(*out.clusters[i].cloud);
        *merged += *lowParts[i].points;
        const cv::Rect box = out.clusters[i].box | lowParts[i].box;
        out.clusters[i] = describeCluster(voxelize(merged, params.get(param::cloud_voxel_leaf_m)),
                                          frame.intrinsics);
        out.clusters[i].box |= box;
    }
}

/// Steps 1-9 of the class comment: the table, from `previous` while it holds, and the objects
/// on it beside the `kept` ones (cloud.method "organized"), largest first, or out.status saying
/// why there are none.
void findObjects(const Frame& frame, const ParameterSet& params,
                 const std::optional<TablePlane>& previous, std::vector<ObjectCluster> kept,
                 TabletopSegmentation& out) {
    LowRegions low;
    const std::vector<Cloud::Ptr> clusters =
        params.get(param::cloud_method) == "voxel"
            ? voxelClusters(frame, params, previous, out, low)
            : organizedClusters(frame, params, previous, kept, out, low);
    if (!out.planeFound) return;
    const int maxPoints = params.get(param::cloud_cluster_max_points);
    int tooLarge = 0;
    std::vector<Cloud::Ptr> parts;
    // Each cluster's split and outliers are its own: on the stage threads.
    timeStage(out.timings, "concave split", [&] {
        const auto splits = inParallel(clusters.size(), [&](std::size_t i) {
            return int(clusters[i]->size()) > maxPoints ? std::vector<Cloud::Ptr>()
                                                        : splitConvex(clusters[i], params);
        });
        for (std::size_t i = 0; i < clusters.size(); ++i) {
            tooLarge += int(clusters[i]->size()) > maxPoints ? 1 : 0;
            parts.insert(parts.end(), splits[i].begin(), splits[i].end());
        }
    });
    timeStage(out.timings, "outliers", [&] {
        out.clusters = inParallel(parts.size(), [&](std::size_t i) {
            return describeCluster(removeOutliers(parts[i], params), frame.intrinsics);
        });
    });
    const std::size_t found = out.clusters.size();
    out.clusters.insert(out.clusters.end(), kept.begin(), kept.end());
    out.keptClusters = int(kept.size());
    timeStage(out.timings, "low parts", [&] { growLowParts(frame, params, low, found, out); });
    std::stable_sort(
        out.clusters.begin(), out.clusters.end(),
        [](const ObjectCluster& a, const ObjectCluster& b) { return a.points > b.points; });
    out.status = out.clusters.empty()
                     ? "table found, no objects on it"
                     : std::to_string(out.clusters.size()) + " objects on the table";
    if (tooLarge > 0) {
        out.status += "; " + std::to_string(tooLarge) + (tooLarge == 1 ? " region" : " regions") +
                      " above the table too large for an object ignored (cloud.cluster.max_points)";
    }
}

}  // namespace

TabletopSegmenter::TabletopSegmenter(const ParameterSet& params) : params_(params) {}

TabletopSegmentation TabletopSegmenter::segment(const Frame& frame,
                                                const std::optional<LaserLight>& laser,
                                                const TabletopSegmentation* previous) const {
    TabletopSegmentation out;
    if (!frame.isValid() || !frame.hasDepth()) {
        out.status = "no depth image";
        return out;
    }
    const bool comparable = previous && previous->planeFound;
    DepthBlocks now;
    cv::Mat moved;
    timeStage(out.timings, "unchanged", [&] {
        now = depthBlocks(frame.depth);
        if (comparable)
            moved = movedBlocks(now, previous->objectsDepth,
                                params_.get(param::cloud_keep_max_change_m));
    });
    if (!moved.empty() && cv::countNonZero(moved) == 0) {
        std::vector<StageTiming> timings = std::move(out.timings);
        out = *previous;
        out.timings = std::move(timings);
        out.objectsKept = out.planeTracked = true;
        out.keptClusters = int(out.clusters.size());
    } else {
        std::optional<TablePlane> table;
        std::vector<ObjectCluster> kept;
        if (comparable) {
            table = TablePlane{previous->plane, previous->planeFitInlierShare};
            // The voxel path is the reference: it searches the whole frame.
            if (!moved.empty() && params_.get(param::cloud_method) != "voxel")
                kept = clustersAwayFrom(previous->clusters, moved);
        }
        findObjects(frame, params_, table, std::move(kept), out);
        out.objectsDepth =
            out.keptClusters > 0 ? withMovedBlocks(previous->objectsDepth, now, moved) : now;
    }
    timeStage(out.timings, "outline boxes", [&] {
        for (std::size_t i = 0; i < out.clusters.size(); ++i)
            out.clusters[i].outlineBox = fullResolutionBox(frame, out, int(i), params_, laser);
    });
    return out;
}

}  // namespace lasergrasp::core
