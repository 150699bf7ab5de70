#include "eval/ModelSearch.h"

#include <algorithm>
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

namespace {

/// Why the best fit cannot be defended (pose.search.*), or empty.
std::string acceptanceProblem(const ModelSearchResult& r, const ParameterSet& params) {
    double runnerUp = 0.0;
    for (int i = 0; i < int(r.inlierRatios.size()); ++i) {
        if (i != r.bestCluster) runnerUp = std::max(runnerUp, r.inlierRatios[std::size_t(i)]);
    }
    const double ratio = r.registration.inlierRatio;
    const double minRatio = params.get(param::pose_search_min_inlier_ratio);
    const double maxRmse = params.get(param::pose_search_max_rmse_m);
    const double minMargin = params.get(param::pose_search_min_margin);
    char text[200];
    if (ratio < minRatio) {
        std::snprintf(text, sizeof text,
                      "the best fit, object %d, has an inlier ratio of %.2f (at least %.2f needed)",
                      r.bestCluster + 1, ratio, minRatio);
    } else if (r.registration.inlierRmseM > maxRmse) {
        std::snprintf(text, sizeof text,
                      "the best fit, object %d, has an inlier RMSE of %.1f mm (at most %.1f mm)",
                      r.bestCluster + 1, r.registration.inlierRmseM * 1e3, maxRmse * 1e3);
    } else if (ratio - runnerUp < minMargin) {
        std::snprintf(text, sizeof text,
                      "object %d (inlier ratio %.2f) fits hardly better than another (%.2f; a "
                      "margin of %.2f needed)",
                      r.bestCluster + 1, ratio, runnerUp, minMargin);
    } else {
        return {};
    }
    return text;
}

}  // namespace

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
            result.bestCluster = i;
        }
    }
    result.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (result.bestCluster < 0) {
        result.status = "not found: the model fits none of the " + std::to_string(result.clusters) +
                        " objects (" + s.status + ")";
        return result;
    }
    const std::string why = acceptanceProblem(result, params);
    if (!why.empty()) {
        result.status = "not found: " + why;
        return result;
    }
    result.cluster = result.bestCluster;
    char text[160];
    std::snprintf(text, sizeof text, "found in object %d of %d: %s", result.cluster + 1,
                  result.clusters, fitnessText(result.registration).c_str());
    result.status = text;
    return result;
}

}  // namespace lasergrasp::core
