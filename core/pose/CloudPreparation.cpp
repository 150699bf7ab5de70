#include "pose/CloudPreparation.h"

#include <cmath>

#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>

namespace lasergrasp::core {

CloudXYZRGB::Ptr finitePoints(const CloudXYZRGB& in) {
    auto out = std::make_shared<CloudXYZRGB>();
    out->reserve(in.size());
    for (const auto& p : in.points) {
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out->push_back(p);
    }
    out->is_dense = true;
    return out;
}

CloudXYZRGB::Ptr voxelDownsample(const CloudXYZRGB::ConstPtr& in, double leafM) {
    auto out = std::make_shared<CloudXYZRGB>();
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    grid.setInputCloud(in);
    const auto l = float(leafM);
    grid.setLeafSize(l, l, l);
    grid.filter(*out);
    return out;
}

pcl::PointCloud<pcl::Normal>::Ptr estimateNormals(const CloudXYZRGB::ConstPtr& cloud,
                                                  double radiusM) {
    auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    pcl::NormalEstimationOMP<pcl::PointXYZRGB, pcl::Normal> ne(kStageThreads);
    ne.setInputCloud(cloud);
    ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZRGB>>());
    ne.setRadiusSearch(radiusM);
    ne.setViewPoint(0.0f, 0.0f, 0.0f);
    ne.compute(*normals);
    return normals;
}

pcl::PointCloud<pcl::FPFHSignature33>::Ptr estimateFpfh(
    const CloudXYZRGB::ConstPtr& at, const CloudXYZRGB::ConstPtr& surface,
    const pcl::PointCloud<pcl::Normal>::ConstPtr& surfaceNormals, double radiusM) {
    auto features = std::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
    pcl::FPFHEstimationOMP<pcl::PointXYZRGB, pcl::Normal, pcl::FPFHSignature33> fe(kStageThreads);
    fe.setInputCloud(at);
    fe.setSearchSurface(surface);
    fe.setInputNormals(surfaceNormals);
    fe.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZRGB>>());
    fe.setRadiusSearch(radiusM);
    fe.compute(*features);
    return features;
}

}  // namespace lasergrasp::core
