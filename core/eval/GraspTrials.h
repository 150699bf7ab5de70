#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/ObjectKind.h"
#include "params/ParameterTable.h"
#include "sim/Scene.h"

namespace lasergrasp::core {

/// A top-down end effector at `position`: approach (+z) straight down, its x axis (from the
/// thumb across the palm) turned by yawRad about the vertical from world +x. A caregiver's
/// usual grasp of an object standing on the table.
Eigen::Isometry3d topDownHand(const Eigen::Vector3d& position, double yawRad);

/// How many of 12 turns of `object` about the vertical through its centroid (the pose estimate's
/// turn of an object may be off by any) the arm grasps it in with the end effector at
/// objectFromGrasp, reached by IK from the home pose; 0 when the unturned object is not grasped.
int graspTurnsHeld(const Scene& scene, const SceneObject& object,
                   const Eigen::Isometry3d& objectFromGrasp, const ParameterSet& params);

/// The simulated caregiver's taught grasp of `object` as placed in `scene`, in the object's
/// frame: top-down over its centroid, the hand turn and height that hold for the most turns of
/// the object (graspTurnsHeld), then for the longest run of heights (the middle of it, so a
/// pose a few millimetres off still grasps), and feasible for the planner. Throws
/// std::runtime_error when no top-down grasp succeeds.
Eigen::Isometry3d teachTopDownGrasp(const Scene& scene, const SceneObject& object,
                                    const ParameterSet& params);

/// A simpler caregiver's grasp that uses no simulated judgement: top-down through the mesh's
/// centroid, the fingers closing across the narrowest width of the object's footprint (the
/// minor axis of its vertices' spread on the table), the end effector at the centroid's height
/// or, where the hand would meet the table there, the lowest height above it that the planner
/// finds feasible. In the object's frame; throws std::runtime_error when no height is feasible.
Eigen::Isometry3d teachCentroidGrasp(const Scene& scene, const SceneObject& object,
                                     const ParameterSet& params);

/// How the simulated caregiver teaches each object's grasp.
enum class GraspTeaching {
    Judged,    ///< teachTopDownGrasp: the height and turn the simulated judgement finds best
    Centroid,  ///< teachCentroidGrasp: a fixed rule, no judgement
};

/// "judged", "centroid".
std::string teachingName(GraspTeaching teaching);

/// What `lasergrasp-cli grasp-trials` runs.
struct GraspTrialOptions {
    int trials = 30;  ///< per object
    std::uint64_t seed = 1;
    std::vector<ObjectKind> objects{kAllObjectKinds.begin(), kAllObjectKinds.end()};
    /// The camera's frame rate during the trials (sim.fps): the arm moves 1 / fps per frame, so
    /// a lower rate runs a trial in fewer pipeline frames.
    double fps = 5.0;
    int maxFramesToPlan = 40;      ///< frames from the laser's aim to a feasible plan
    int maxFramesToExecute = 150;  ///< frames from "execute" to the end of the lift
    /// The teaching modes run, each on the same placements; the first is the report's headline
    /// ("objects", "total"), every one is under "teaching".
    std::vector<GraspTeaching> teachings{GraspTeaching::Judged, GraspTeaching::Centroid};
};

/// The trials' results: JSON as the issue specifies, and a markdown table shaped like the
/// paper's Table 3.
struct GraspTrialReport {
    std::string json;
    std::string markdown;
    double secondsPerTrial = 0.0;  ///< wall time, mean over every trial
};

/// For each object of the demo scene: captures its template library once on the simulated
/// turntable (pose.capture.k views), teaches one top-down grasp on its initial placement as a
/// caregiver would (the height and turn of the hand that the simulated judgement finds best),
/// then runs `trials` grasps with the object alone on the table at a random placement (any yaw,
/// a position where the taught grasp is within the arm's reach): the laser aimed at the object,
/// the whole Pipeline with the simulated arm frame by frame until it can execute, execute, and
/// frames until the execution ends. A trial succeeds when the simulated judgement says grasped
/// and the object rose by at least 80 % of the lift height. Throws std::runtime_error when a
/// library cannot be captured or no grasp can be taught.
GraspTrialReport runGraspTrials(const GraspTrialOptions& options, const ParameterSet& params);

}  // namespace lasergrasp::core
