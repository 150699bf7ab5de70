#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cloud/CloudTypes.h"
#include "params/ParameterTable.h"
#include "pose/Registration.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// Where a model was found in a scene, and how well it fits there.
struct ModelSearchResult {
    /// The table-top cluster the model was found in; -1 when it fits none well enough to defend
    /// (see findModelInScene).
    int cluster = -1;
    int bestCluster = -1;  ///< the cluster it fits best, accepted or not; -1: it fits none
    int clusters = 0;
    int modelPoints = 0;
    RegistrationResult registration;   ///< model onto bestCluster (camera frame)
    std::vector<double> inlierRatios;  ///< of the model on every cluster, in cluster order
    double ms = 0.0;                   ///< segmentation and every registration
    std::string status;
};

/// A model cloud from a PCD file (x, y, z, with or without colour; ASCII, binary or compressed).
/// Throws std::runtime_error naming the file when it is missing, unreadable or holds no finite
/// point.
CloudXYZRGBConstPtr loadModelCloud(const std::string& pcdPath);

/// Finds a model cloud (e.g. PCL's milk carton) among the objects of a real scene: the scene is
/// segmented as the app segments a frame (table plane, clusters), each cluster's points are
/// taken at full resolution, the model is registered onto each with registerClouds() (FPFH,
/// SampleConsensusPrerejective, ICP), and the cluster with the largest inlier ratio is the best.
/// It is reported as found only when the fit can be defended (pose.search.*): an inlier ratio
/// and RMSE within the limits and a margin over the runner-up, because a model in a frame of
/// its own also fits a wrong object partly (a third of its points) and a wrong object reported
/// as found sends the arm to it. The registration draws with std::rand: seed it for
/// reproducible figures. Never throws.
ModelSearchResult findModelInScene(const CloudXYZRGB& model, const Frame& scene,
                                   const ParameterSet& params);

}  // namespace lasergrasp::core
