#include "runtime/ObservedObstacles.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace lasergrasp::core {

void ObservedObstacles::setOptions(const ObstacleMapOptions& options) {
    options_ = options;
    built_.reset();
    map_.reset();
}

std::shared_ptr<const ObstacleMap> ObservedObstacles::update(
    const TabletopSegmentation* segmentation, int target, const Eigen::Isometry3d& baseFromCamera,
    const ArmState& armNow, const std::optional<Eigen::Vector4d>& tableInBase) {
    if (!options_.enabled || !segmentation) return nullptr;
    Source source;
    source.target = target;
    for (const ObjectCluster& cluster : segmentation->clusters) {
        source.clouds.push_back(cluster.cloud.get());
    }
    if (built_ && *built_ == source) return map_;
    std::vector<Eigen::Vector3d> points;
    for (std::size_t k = 0; k < segmentation->clusters.size(); ++k) {
        const CloudXYZRGBConstPtr& cloud = segmentation->clusters[k].cloud;
        if (int(k) == target || !cloud) continue;
        for (const pcl::PointXYZRGB& p : cloud->points) {
            points.push_back(baseFromCamera * p.getVector3fMap().cast<double>());
        }
    }
    map_ = std::make_shared<const ObstacleMap>(points, options_, armNow, tableInBase);
    built_ = std::move(source);
    return map_;
}

}  // namespace lasergrasp::core
