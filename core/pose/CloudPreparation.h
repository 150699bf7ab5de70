#pragma once

// Internal to core/pose: the cloud preparation every pose stage starts with. Includes PCL, so
// only pose .cpp files include it (PCL headers stay out of widely included headers).

#include <cmath>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "cloud/CloudTypes.h"
#include "common/StageThreads.h"
#include "pose/Registration.h"

namespace lasergrasp::core {


/// The finite points of `in` only. Checked point by point because pcl::removeNaNFromPointCloud
/// trusts is_dense, and a cloud from outside may claim to be dense while holding NaN or infinite
/// coordinates.
CloudXYZRGB::Ptr finitePoints(const CloudXYZRGB& in);

/// `in` on a voxel grid of cubic cells `leafM` wide (one centroid per occupied cell).
CloudXYZRGB::Ptr voxelDownsample(const CloudXYZRGB::ConstPtr& in, double leafM);

/// Surface normals and curvature of `cloud` from its neighbours within `radiusM`, oriented
/// towards the camera origin (the camera frame's viewpoint), on kStageThreads threads.
pcl::PointCloud<pcl::Normal>::Ptr estimateNormals(const CloudXYZRGB::ConstPtr& cloud,
                                                  double radiusM);

/// FPFH features at the points of `at`, from the neighbours within `radiusM` in `surface` (with
/// `surfaceNormals`), on kStageThreads threads. `at` may be `surface` itself or keypoints of it.
pcl::PointCloud<pcl::FPFHSignature33>::Ptr estimateFpfh(
    const CloudXYZRGB::ConstPtr& at, const CloudXYZRGB::ConstPtr& surface,
    const pcl::PointCloud<pcl::Normal>::ConstPtr& surfaceNormals, double radiusM);

/// Inlier RMSE and ratio of `source` (already transformed) against the target's k-d tree: a
/// source point is an inlier when its nearest target point lies within `inlierM`.
template <typename PointT>
void fitnessAgainstTree(const pcl::PointCloud<PointT>& source,
                        const pcl::search::KdTree<PointT>& tree, double inlierM,
                        RegistrationResult& r) {
    std::vector<int> index(1);
    std::vector<float> sqDist(1);
    double sum = 0.0;
    int inliers = 0;
    const double inlierSq = inlierM * inlierM;
    for (const auto& p : source.points) {
        if (tree.nearestKSearch(p, 1, index, sqDist) == 1 && sqDist[0] <= inlierSq) {
            sum += sqDist[0];
            ++inliers;
        }
    }
    r.inlierRatio = source.empty() ? 0.0 : double(inliers) / double(source.size());
    r.inlierRmseM = inliers > 0 ? std::sqrt(sum / inliers) : 0.0;
}

}  // namespace lasergrasp::core
