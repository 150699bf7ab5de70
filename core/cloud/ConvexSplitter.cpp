#include "cloud/ConvexSplitter.h"

#include <algorithm>
#include <map>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

namespace lasergrasp::core {

std::vector<std::shared_ptr<CloudXYZRGB>> splitConvex(const std::shared_ptr<CloudXYZRGB>& cluster,
                                                      const ParameterSet& params) {
    const int minPoints = params.get(param::cloud_cluster_min_points);
    const int minCluster =
        std::max(2 * minPoints, params.get(param::cloud_split_min_cluster_points));
    if (!params.get(param::cloud_split_enabled) || int(cluster->size()) < minCluster) {
        return {cluster};
    }
    const float voxel = float(params.get(param::cloud_voxel_leaf_m));
    const float seed = float(params.get(param::cloud_split_seed_m));
    pcl::SupervoxelClustering<pcl::PointXYZRGB> supervoxels(voxel, seed);
    supervoxels.setUseSingleCameraTransform(false);  // the cluster is not an organized cloud
    supervoxels.setInputCloud(cluster);
    supervoxels.setColorImportance(0.0f);  // shape only: printed boxes are many colours
    supervoxels.setSpatialImportance(1.0f);
    supervoxels.setNormalImportance(4.0f);
    std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZRGB>::Ptr> parts;
    supervoxels.extract(parts);
    if (parts.size() < 2) return {cluster};
    std::multimap<std::uint32_t, std::uint32_t> adjacency;
    supervoxels.getSupervoxelAdjacency(adjacency);

    pcl::LCCPSegmentation<pcl::PointXYZRGB> lccp;
    lccp.setConcavityToleranceThreshold(float(params.get(param::cloud_split_concavity_deg)));
    lccp.setSanityCheck(true);
    lccp.setSmoothnessCheck(true, voxel, seed, 0.1f);
    lccp.setKFactor(0);
    lccp.setMinSegmentSize(std::uint32_t(params.get(param::cloud_split_min_segment_supervoxels)));
    lccp.setInputSupervoxels(parts, adjacency);
    lccp.segment();
    auto labelled = supervoxels.getLabeledCloud();
    lccp.relabelCloud(*labelled);

    // getLabeledCloud() keeps the input's point order, so labels index the cluster's points.
    std::map<std::uint32_t, std::shared_ptr<CloudXYZRGB>> byLabel;
    for (std::size_t i = 0; i < labelled->size() && i < cluster->size(); ++i) {
        auto& part = byLabel[labelled->points[i].label];
        if (!part) part = std::make_shared<CloudXYZRGB>();
        part->push_back(cluster->points[i]);
    }
    std::vector<std::shared_ptr<CloudXYZRGB>> out;
    for (auto& [label, part] : byLabel) {
        if (label != 0 && int(part->size()) >= minPoints) out.push_back(part);
    }
    return out.size() >= 2 ? out : std::vector<std::shared_ptr<CloudXYZRGB>>{cluster};
}

}  // namespace lasergrasp::core
