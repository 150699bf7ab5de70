#include "eval/ModelSearch.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <pcl/common/io.h>
#include <pcl/conversions.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/ClusterPixels.h"
#include "cloud/TabletopSegmenter.h"
#include "io/CheckedPcd.h"

namespace lasergrasp::core {

CloudXYZRGBConstPtr loadModelCloud(const std::string& pcdPath) {
    const pcl::PCLPointCloud2 blob = readPcdChecked(pcdPath, {false, true});
    auto model = std::make_shared<CloudXYZRGB>();
    if (pcl::getFieldIndex(blob, "rgb") >= 0 || pcl::getFieldIndex(blob, "rgba") >= 0) {
        pcl::fromPCLPointCloud2(blob, *model);
    } else {
        pcl::PointCloud<pcl::PointXYZ> xyz;  // as xyz first, so PCL does not warn of no rgb
        pcl::fromPCLPointCloud2(blob, xyz);
        pcl::copyPointCloud(xyz, *model);
    }
    std::size_t finite = 0;
    for (const auto& p : model->points) finite += std::isfinite(p.x) && std::isfinite(p.z) ? 1 : 0;
    if (finite == 0) throw std::runtime_error(pcdPath + ": no finite point in the cloud");
    return model;
}

ModelSearchResult findModelInScene(const CloudXYZRGB& model, const Frame& scene,
                                   const ParameterSet& params) {
    const auto start = std::chrono::steady_clock::now();
    ModelSearchResult result;
    const TabletopSegmentation s = TabletopSegmenter(params).segment(scene);
    result.clusters = int(s.clusters.size());
    result.modelPoints = int(model.size());
    const RegistrationSettings settings = RegistrationSettings::fromParameters(params);
    for (int i = 0; i < result.clusters; ++i) {
        const auto points = clusterPointsAtFullResolution(scene, s, i, params);
        RegistrationResult r = registerClouds(model, *points, settings);
        result.inlierRatios.push_back(r.converged ? r.inlierRatio : 0.0);
        if (r.converged && r.inlierRatio > result.registration.inlierRatio) {
            result.registration = std::move(r);
            result.cluster = i;
        }
    }
    result.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (result.cluster < 0) {
        result.status = "the model fits none of the " + std::to_string(result.clusters) +
                        " objects (" + s.status + ")";
        return result;
    }
    char text[160];
    std::snprintf(text, sizeof text, "found in object %d of %d: %s", result.cluster + 1,
                  result.clusters, fitnessText(result.registration).c_str());
    result.status = text;
    return result;
}

}  // namespace lasergrasp::core
