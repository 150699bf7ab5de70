#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cloud/CloudTypes.h"
#include "common/StageTiming.h"
#include "params/ParameterTable.h"
#include "pose/CoarseMatch.h"
#include "pose/ModelRegistration.h"
#include "pose/Registration.h"
#include "pose/TemplateLibrary.h"

namespace lasergrasp::core {

/// The pose methods, from the paper's baselines to ours (pose.method selects the app's).
enum class PoseMethod {
    VfhOnly,                  ///< "vfh": the coarse template's turn, centroids aligned
    VfhKeypoints,             ///< "vfh+keypoints": SIFT3D/FPFH/Hough/SAC-IA on whole clouds
    VfhFilteredKeypoints,     ///< "vfh+filtered-keypoints": the paper's, on the overlap region
    VfhFilteredKeypointsIcp,  ///< "vfh+filtered-keypoints+icp": the paper's, then ICP
    VfhIcp,                   ///< "vfh+icp": ICP from the coarse estimate (no features)
    VfhPrerejectiveIcp,       ///< "vfh+prerejective+icp": FPFH + SampleConsensusPrerejective + ICP
    VfhModelIcp,              ///< "vfh+model-icp": ours, upright ICP onto the fused model
};

/// Every method, in the order above.
std::vector<PoseMethod> allPoseMethods();
/// The method's name as above.
std::string poseMethodName(PoseMethod method);
/// The method with that name, if any.
std::optional<PoseMethod> poseMethodFromName(const std::string& name);

/// The estimated pose of a target cloud relative to a library's initial template, and how
/// much to trust it.
struct PoseEstimate {
    PoseMethod method = PoseMethod::VfhPrerejectiveIcp;
    bool found = false;  ///< a transform came out (it may still be a poor fit)
    bool good = false;   ///< the fit passes pose.estimate.min_inlier_ratio and max_rmse_m
    /// Camera frame: takes the initial template's points onto the target (Eq. (2)).
    Eigen::Matrix4f targetFromInitial = Eigen::Matrix4f::Identity();
    int templateIndex = -1;      ///< the coarse match's template X
    CoarseMatchResult coarse;    ///< VFH distances to every template
    RegistrationResult precise;  ///< X onto the target (its fitness, counts and stage times)
    double confidence = 0.0;     ///< 0..1: the share of template points that fit the target
    /// A fit turned rivalTurnDeg about the table normal is about as good (vfh+model-icp): the
    /// object looks alike turned, so the turn is a guess.
    bool ambiguous = false;
    double rivalTurnDeg = 0.0;
    /// The free ICP refined the tilt (vfh+model-icp): the library's tilt error allowed it and
    /// the fit kept its inliers.
    bool tiltRefined = false;
    /// Ambiguous, the turn was taken from the middle of the turns that keep out of the camera's
    /// view what it did not see (vfh+model-icp: a cup's handle behind it).
    bool turnFromVisibility = false;
    /// Tracked from the last estimate of the same lock (trackPose), not estimated afresh.
    bool tracked = false;
    std::vector<StageTiming> timings;  ///< vfh, coarse match, overlap filter, registration
    double totalMs = 0.0;
    std::string status;  ///< "cup: template 2, 0.4 mm RMSE, 93% inliers", "poor fit: ..."
};

/// A library's model for the vfh+model-icp method, built once per library (buildLibraryModel).
struct LibraryModel {
    /// Every view turned back onto the initial template and merged (voxel grid
    /// pose.model.voxel_leaf_m), with normals: what the target is registered onto.
    std::shared_ptr<const ModelTarget> fused;
    /// The free (6-DoF) ICP's own tilt error on this object: the median tilt it gives each
    /// template view (upright by construction) against the model fused from the other views.
    double tiltErrorDeg = 0.0;
    /// The same for the tilt-only ICP (TiltPointToPlane: a tilt and a height change, along the
    /// directions the points hold). The tilt is refined by the free ICP where its error stays
    /// within pose.model.max_tilt_error_deg, else by the tilt-only one where its error does
    /// (a cup, whose free fit slides along its axis), else not at all.
    double tiltOnlyErrorDeg = 0.0;
};

/// Coarse-to-precise pose of a segmented target against a template library (sections 3.3-3.4):
/// VFH picks template X; the chosen registration takes X onto the target; composed with X's
/// known turn from the initial template as in Eq. (2). Never throws: an empty library, an
/// empty or tiny target or a failed registration come back with found = false and a status.
/// `model`: the library's model from buildLibraryModel(), for the vfh+model-icp method; built
/// on the fly when null (about a second: callers that estimate often keep one). `tablePlane`:
/// the table the target was segmented on (TabletopSegmentation::plane, camera frame); the
/// vfh+model-icp method keeps the object upright on it rather than on the library's capture-time
/// table, as the camera moves against the table between sessions. Without it, the library's.
PoseEstimate estimatePose(const TemplateLibrary& library, const CloudXYZRGB& target,
                          PoseMethod method, const ParameterSet& params,
                          const LibraryModel* model = nullptr,
                          const std::optional<Eigen::Vector4f>& tablePlane = std::nullopt);

/// The pose of `target`, an object estimated a moment ago as `last` (by estimatePose with
/// vfh+model-icp, or by this), tracked rather than searched afresh: the fine upright ICP onto the
/// library's `model` from the last pose moved by `shift` (how far the object's centroid moved
/// since, camera frame), scored as estimatePose scores. A few milliseconds instead of a search
/// over seeds and basins. The last estimate's turn, and whether it was ambiguous, carry over: an
/// ambiguous turn settled once by the visibility sweep stays settled for the lock. found = false
/// when the ICP fails or `last` is not such an estimate; never throws.
PoseEstimate trackPose(const TemplateLibrary& library, const CloudXYZRGB& target,
                       const PoseEstimate& last, const Eigen::Vector3f& shift,
                       const ParameterSet& params, const LibraryModel& model,
                       const std::optional<Eigen::Vector4f>& tablePlane = std::nullopt);

/// The library's fused model and the tilt errors of the free and tilt-only ICPs on it
/// (LibraryModel). Never throws: a library too small to measure them (fewer than 3 views) gets
/// infinite ones.
std::shared_ptr<const LibraryModel> buildLibraryModel(const TemplateLibrary& library,
                                                      const ParameterSet& params);

}  // namespace lasergrasp::core
