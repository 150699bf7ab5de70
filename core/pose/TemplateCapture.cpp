#include "pose/TemplateCapture.h"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/ClusterPixels.h"
#include "pose/CoarseMatch.h"

namespace lasergrasp::core {

namespace {

/// "2026-12-14T09:30:00Z": when a library was captured.
std::string nowUtc() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

std::string viewName(int index, int k) {
    return "view " + std::to_string(index + 1) + " of " + std::to_string(k);
}

}  // namespace

int clusterOnAxis(const TabletopSegmentation& segmentation,
                  const Eigen::Isometry3d& cameraFromTurntable, double maxDistanceM) {
    const Eigen::Vector3d origin = cameraFromTurntable.translation();
    const Eigen::Vector3d axis = cameraFromTurntable.linear().col(2);
    int best = -1;
    double bestDistance = maxDistanceM;
    for (std::size_t i = 0; i < segmentation.clusters.size(); ++i) {
        const Eigen::Vector3d offset = segmentation.clusters[i].centroid.cast<double>() - origin;
        const double distance = (offset - offset.dot(axis) * axis).norm();
        if (distance <= bestDistance) {
            best = int(i);
            bestDistance = distance;
        }
    }
    return best;
}

TemplateView makeView(const Frame& frame, const TabletopSegmentation& segmentation, int cluster,
                      int index, double yawRad, const ParameterSet& params) {
    TemplateView view;
    view.index = index;
    view.yawRad = yawRad;
    view.cloud = clusterPointsAtFullResolution(frame, segmentation, cluster, params);
    view.vfh = computeVfh(*view.cloud, VfhSettings::fromParameters(params));
    return view;
}

CapturedView captureView(const Frame& frame, const Eigen::Isometry3d& cameraFromTurntable,
                         int index, int k, const ParameterSet& params) {
    const TabletopSegmentation segmentation = TabletopSegmenter(params).segment(frame);
    const double maxDistance = params.get(param::pose_capture_max_axis_distance_m);
    const int cluster = clusterOnAxis(segmentation, cameraFromTurntable, maxDistance);
    if (cluster < 0) {
        return {std::nullopt, viewName(index, k) + ": no object within " +
                                  std::to_string(int(std::lround(maxDistance * 1000))) +
                                  " mm of the turntable axis (" + segmentation.status + ")"};
    }
    TemplateView view =
        makeView(frame, segmentation, cluster, index, 2.0 * M_PI * index / k, params);
    return {view, viewName(index, k) + ": " + std::to_string(view.cloud->size()) + " points"};
}

CapturedView captureTurntableView(TurntableSource& source, int index, int k, int take,
                                  const ParameterSet& params, Frame* shown) {
    try {
        const double yaw = 2.0 * M_PI * index / k;
        const Eigen::Isometry3d turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
        Frame frame = source.frame(turn, take);
        CapturedView captured = captureView(frame, source.cameraFromTurntable(), index, k, params);
        if (shown) *shown = std::move(frame);
        return captured;
    } catch (const std::exception& e) {
        return {std::nullopt, viewName(index, k) + ": " + e.what()};
    }
}

TemplateLibrary assembleLibrary(const std::string& name, ObjectKind kind,
                                const std::string& sourceName,
                                const Eigen::Isometry3d& cameraFromTurntable,
                                std::vector<TemplateView> views, const ParameterSet& params) {
    TemplateLibrary library;
    library.name = name;
    library.kind = kind;
    library.k = int(views.size());
    library.capture = {sourceName, nowUtc(), params.get(param::cloud_voxel_leaf_m)};
    library.cameraFromTurntable = cameraFromTurntable;
    library.views = std::move(views);
    return library;
}

TemplateLibrary captureTemplates(TurntableSource& source, const std::string& name, ObjectKind kind,
                                 int k, const ParameterSet& params,
                                 const CaptureProgress& progress) {
    const int views = k > 0 ? k : params.get(param::pose_capture_k);
    std::vector<TemplateView> captured;
    for (int i = 0; i < views; ++i) {
        CapturedView view = captureTurntableView(source, i, views, i, params);
        if (!view.view) throw std::runtime_error(view.status);
        captured.push_back(std::move(*view.view));
        if (progress && !progress(i + 1, views)) throw std::runtime_error("capture cancelled");
    }
    return assembleLibrary(name, kind, source.name(), source.cameraFromTurntable(),
                           std::move(captured), params);
}

}  // namespace lasergrasp::core
