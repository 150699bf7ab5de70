#include "eval/GraspTrials.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "common/Percentiles.h"
#include "grasp/ArmMount.h"
#include "grasp/GraspOutcome.h"
#include "grasp/GraspPlanner.h"
#include "grasp/MeshProximity.h"
#include "pose/TemplateCapture.h"
#include "runtime/GraspStage.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SeedHash.h"
#include "sim/SimulatedArm.h"
#include "sim/SimulatedArmSetup.h"
#include "sim/SimulatedGraspWorld.h"
#include "sim/SimulatedSource.h"
#include "sim/SimulatedTurntable.h"

namespace lasergrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The part of the demo table the placements are drawn from (world frame, metres): in the
// camera's view and around where the demo's objects stand; a placement whose taught grasp the
// arm cannot reach from its home pose is drawn again.
constexpr double kMinX = -0.25, kMaxX = 0.25, kMinY = -0.20, kMaxY = 0.15;
constexpr int kPlacementDraws = 100;
constexpr double kLiftedShare = 0.8;  // of the lift height the object must rise

/// The plan, from the home pose, for the object at worldFromObject and a grasp in its frame,
/// with the true pose and table: what the arm can reach at all.
GraspPlan truePlan(const GraspPlanner& planner, const Scene& scene,
                   const Eigen::Isometry3d& worldFromObject,
                   const Eigen::Isometry3d& objectFromGrasp) {
    GraspRequest request;
    request.cameraFromObject = scene.worldFromCamera.inverse() * worldFromObject;
    request.objectFromGrasp = objectFromGrasp;
    request.cameraFromArmBase = cameraFromArmBase(scene);
    request.tableInCamera = tableTopInCamera(scene);
    request.current = ArmState{homePose(), {}};
    return planner.plan(request);
}

// The turns of the object about the vertical through its centroid a taught grasp is judged on:
// the pose estimate of an object whose turn is hard to see (a cup with its handle hidden) may
// be off by any of them.
constexpr int kObjectTurns = 12;

/// How many of kObjectTurns turns of the object about the vertical through its world centroid
/// `centre` the arm at `state` grasps it in; 0 when the unturned object is not grasped.
int turnsHeld(const ArmState& state, const Scene& scene, const SceneObject& object,
              const MeshProximity& proximity, const Eigen::Vector3d& centre,
              const GraspSuccessParams& success) {
    int held = 0;
    for (int t = 0; t < kObjectTurns; ++t) {
        const Eigen::Isometry3d turned =
            Eigen::Translation3d(centre) *
            Eigen::AngleAxisd(2.0 * kPi * t / kObjectTurns, Eigen::Vector3d::UnitZ()) *
            Eigen::Translation3d(-centre) * object.worldFromObject;
        if (judgeGrasp(state, scene.worldFromArmBase, proximity, turned, 0.0, success).success) {
            ++held;
        } else if (t == 0) {
            return 0;
        }
    }
    return held;
}

}  // namespace

int graspTurnsHeld(const Scene& scene, const SceneObject& object,
                   const Eigen::Isometry3d& objectFromGrasp, const ParameterSet& params) {
    const MeshProximity proximity(object.mesh);
    const IkResult ik = JacoKinematics().inverseKinematics(
        scene.worldFromArmBase.inverse() * object.worldFromObject * objectFromGrasp, homePose());
    if (!ik.ok) return 0;
    return turnsHeld(ArmState{ik.joints, {}}, scene, object, proximity,
                     object.worldFromObject * proximity.centroid(), graspSuccessParamsFrom(params));
}

Eigen::Isometry3d teachTopDownGrasp(const Scene& scene, const SceneObject& object,
                                    const ParameterSet& params) {
    const GraspPlanner planner(graspPlannerOptionsFrom(params));
    const GraspSuccessParams success = graspSuccessParamsFrom(params);
    const MeshProximity proximity(object.mesh);
    const Eigen::Vector3d centre = object.worldFromObject * proximity.centroid();
    const double top = (object.worldFromObject * proximity.bounds().max()).z();
    const JacoKinematics kinematics;
    constexpr double kStepM = 0.003;
    struct Candidate {
        int turns = 0;
        int run = 0;
        Eigen::Isometry3d worldFromHand;
    };
    std::vector<Candidate> candidates;
    for (int a = 0; a < 12; ++a) {
        const double yaw = a * kPi / 12.0;         // the hand turned over half a circle
        std::vector<std::pair<double, int>> good;  // height, turns held
        // From fingertips near the table to the palm well above the top (the end effector is
        // 3.9 cm in front of the palm).
        for (double z = kStepM; z <= top + 0.05; z += kStepM) {
            const Eigen::Isometry3d hand = topDownHand({centre.x(), centre.y(), z}, yaw);
            const IkResult ik =
                kinematics.inverseKinematics(scene.worldFromArmBase.inverse() * hand, homePose());
            if (!ik.ok) continue;
            const int held =
                turnsHeld(ArmState{ik.joints, {}}, scene, object, proximity, centre, success);
            if (held > 0) good.emplace_back(z, held);
        }
        if (good.empty()) continue;
        // The longest run of successive heights that hold for the most turns.
        const int most =
            std::max_element(good.begin(), good.end(), [](const auto& l, const auto& r) {
                return l.second < r.second;
            })->second;
        std::size_t best = 0, bestLength = 0;
        for (std::size_t i = 0; i < good.size();) {
            if (good[i].second != most) {
                ++i;
                continue;
            }
            std::size_t j = i + 1;
            while (j < good.size() && good[j].second == most &&
                   good[j].first - good[j - 1].first < 1.5 * kStepM)
                ++j;
            if (j - i > bestLength) {
                best = i;
                bestLength = j - i;
            }
            i = j;
        }
        const double z = 0.5 * (good[best].first + good[best + bestLength - 1].first);
        candidates.push_back(
            {most, int(bestLength), topDownHand({centre.x(), centre.y(), z}, yaw)});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) {
                         return a.turns != b.turns ? a.turns > b.turns : a.run > b.run;
                     });
    for (const Candidate& c : candidates) {
        const Eigen::Isometry3d objectFromGrasp =
            object.worldFromObject.inverse() * c.worldFromHand;
        if (truePlan(planner, scene, object.worldFromObject, objectFromGrasp).feasible) {
            return objectFromGrasp;
        }
    }
    throw std::runtime_error("no top-down grasp of the " + object.name +
                             " succeeds on its initial placement");
}

Eigen::Isometry3d teachCentroidGrasp(const Scene& scene, const SceneObject& object,
                                     const ParameterSet& params) {
    const MeshProximity proximity(object.mesh);
    const Eigen::Vector3d centre = object.worldFromObject * proximity.centroid();
    // The footprint's spread: the covariance of the vertices' table coordinates.
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    const auto& vertices = object.mesh->vertices;
    for (const auto& v : vertices) {
        const Eigen::Vector2d d =
            (object.worldFromObject * v.cast<double>()).head<2>() - centre.head<2>();
        covariance += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> spread(covariance);
    const Eigen::Vector2d narrowest = spread.eigenvectors().col(0);  // smallest eigenvalue first
    const double yaw = std::atan2(narrowest.y(), narrowest.x());
    // Raised from the centroid until the planner clears the table (its check, not the judge's).
    const GraspPlanner planner(graspPlannerOptionsFrom(params));
    const double top = (object.worldFromObject * proximity.bounds().max()).z();
    constexpr double kStepM = 0.003;
    for (double z = centre.z(); z <= top + 0.05; z += kStepM) {
        const Eigen::Isometry3d objectFromGrasp =
            object.worldFromObject.inverse() * topDownHand({centre.x(), centre.y(), z}, yaw);
        if (truePlan(planner, scene, object.worldFromObject, objectFromGrasp).feasible) {
            return objectFromGrasp;
        }
    }
    throw std::runtime_error("no top-down grasp of the " + object.name +
                             " through its centroid is feasible on its initial placement");
}

std::string teachingName(GraspTeaching teaching) {
    return teaching == GraspTeaching::Judged ? "judged" : "centroid";
}

namespace {

/// Short, stable failure keys for the JSON counts.
std::string refusalKey(const std::string& executeUnavailable) {
    if (executeUnavailable.rfind("the locked object's pose is a poor fit", 0) == 0)
        return "poor pose fit";
    if (executeUnavailable.rfind("not feasible: ", 0) == 0)
        return "plan " + executeUnavailable.substr(14);
    return executeUnavailable;
}

struct TrialOutcome {
    bool laserDetected = false;
    bool success = false;
    std::string failure;                 ///< empty on success
    std::string detail;                  ///< the plan's or the execution's words for it
    std::optional<double> graspErrorMm;  ///< planned grasp against the grasp on the true pose
    int redraws = 0;  ///< placements drawn again before one where the true plan was feasible
    int frames = 0;
    double seconds = 0.0;
    std::vector<double> poseEstimateMs;  ///< the pose stage's frames that estimated afresh
    std::vector<double> poseTrackingMs;  ///< ... and those that tracked
};

/// Everything the trials of one object share: its scene (the object alone), source, arm and
/// pipeline, built once.
class ObjectTrials {
public:
    ObjectTrials(const Scene& demo, const SceneObject& object, const ParameterSet& params,
                 std::shared_ptr<const TemplateLibrary> library,
                 const Eigen::Isometry3d& objectFromGrasp, const GraspTrialOptions& options)
        : scene_(aloneWith(demo, object)),
          params_(params),
          options_(options),
          objectFromGrasp_(objectFromGrasp),
          planner_(graspPlannerOptionsFrom(params)),
          source_(scene_, params, false) {
        ArmSetup setup = simulatedArmSetup(source_, params);
        arm_ = std::static_pointer_cast<SimulatedArm>(setup.driver);
        pipeline_ = std::make_unique<Pipeline>(params, std::move(setup));
        pipeline_->addTemplateLibrary(std::move(library));
        // The trials time a user who locks once the app has loaded its libraries.
        pipeline_->poseStage().waitForModels();
        id_ = object.id;
    }

    /// One trial: a placement drawn from `seed`, then the pipeline from the aim to the lift.
    TrialOutcome run(std::uint64_t seed) {
        const auto start = std::chrono::steady_clock::now();
        TrialOutcome outcome;
        const std::optional<Eigen::Isometry3d> placement = drawPlacement(seed, outcome.redraws);
        if (!placement) {
            outcome.failure = "no reachable placement";
            return outcome;
        }
        arm_->resetTo(ArmState{homePose(), {}});
        source_.setObjectPose(id_, *placement);
        pipeline_->resetTracking();
        FrameResult result;
        const auto next = [&] {
            std::optional<Frame> frame = source_.grab();
            result = pipeline_->process(std::make_shared<const Frame>(std::move(*frame)));
            outcome.laserDetected = outcome.laserDetected || result.detections.laser.has_value();
            ++outcome.frames;
            for (const StageTiming& t : result.timings) {
                if (t.stage == "pose/estimate") outcome.poseEstimateMs.push_back(t.ms);
                if (t.stage == "pose/tracking") outcome.poseTrackingMs.push_back(t.ms);
            }
        };
        // The user aims at the object: at the pixel of its body nearest its centroid's image
        // (the centroid of a spoon or a banana may lie off the body). The first frame shows
        // where the body is.
        aimAtObject(*placement);
        bool ready = false;
        for (int f = 0; f < options_.maxFramesToPlan && !ready; ++f) {
            next();
            ready = result.grasp && result.grasp->canExecute;
        }
        if (result.grasp && result.grasp->plan) {
            const Eigen::Isometry3d planned = scene_.worldFromArmBase * result.grasp->plan->grasp;
            const Eigen::Isometry3d truth = *placement * objectFromGrasp_;
            outcome.graspErrorMm = 1000.0 * (planned.translation() - truth.translation()).norm();
        }
        if (!ready) {
            outcome.failure =
                result.grasp ? refusalKey(result.grasp->executeUnavailable) : result.error;
            if (result.grasp) outcome.detail = result.grasp->planStatus;
            return finish(outcome, start);
        }
        pipeline_->executeGrasp();
        const auto ended = [&] {
            const GraspPhase p = result.grasp->phase;
            return p == GraspPhase::Done || p == GraspPhase::Failed || p == GraspPhase::Aborted ||
                   p == GraspPhase::Stopped;
        };
        // The last result is from before the execution started (its phase may be an earlier
        // trial's end): at least one frame first.
        for (int f = 0; f < options_.maxFramesToExecute; ++f) {
            next();
            if (ended()) break;
        }
        const GraspResult& grasp = *result.grasp;
        const double risen = objectPose().translation().z() - placement->translation().z();
        const double liftHeight = params_.get(param::grasp_plan_lift_height_m);
        if (!ended()) {
            outcome.failure = "execution did not end";
        } else if (grasp.phase == GraspPhase::Aborted) {
            outcome.failure = grasp.executionStatus.rfind("aborted: the object moved", 0) == 0
                                  ? "aborted: the object moved"
                                  : grasp.executionStatus;
        } else if (grasp.phase != GraspPhase::Done) {
            outcome.failure = grasp.executionStatus;
        } else if (grasp.succeeded != true) {
            outcome.failure = grasp.outcomeReason.empty() ? "not judged" : grasp.outcomeReason;
            outcome.detail = grasp.executionStatus;
        } else if (risen < kLiftedShare * liftHeight) {
            outcome.failure = "not lifted";
        } else {
            outcome.success = true;
        }
        return finish(outcome, start);
    }

private:
    static Scene aloneWith(const Scene& demo, const SceneObject& object) {
        Scene scene = demo;
        scene.objects = {object};
        return scene;
    }

    void aimAtObject(const Eigen::Isometry3d& placement) {
        const std::optional<SimulatedFrame> frame = source_.grabWithTruth();
        if (!frame) throw std::runtime_error("the simulation gave no frame");
        const Eigen::Vector3d centre = placement * objectCentroid();
        const Eigen::Vector2d c =
            source_.intrinsics().project(scene_.worldFromCamera.inverse() * centre);
        cv::Point2f aim(float(c.x()), float(c.y()));
        double best = std::numeric_limits<double>::infinity();
        for (const cv::Point& p : interiorPixels(frame->truth, id_)) {
            const double d = std::hypot(p.x - c.x(), p.y - c.y());
            if (d < best) {
                best = d;
                aim = cv::Point2f(float(p.x), float(p.y));
            }
        }
        source_.aimLaserAt(aim);
    }

    Eigen::Vector3d objectCentroid() {
        if (!centroid_) centroid_ = MeshProximity(scene_.objects.front().mesh).centroid();
        return *centroid_;
    }

    Eigen::Isometry3d objectPose() const {
        for (const auto& o : source_.placedObjects()) {
            if (o.id == id_) return o.worldFromObject;
        }
        return Eigen::Isometry3d::Identity();
    }

    /// Any yaw, a position on the drawn part of the table where the taught grasp is feasible;
    /// `redraws` counts the placements drawn again.
    std::optional<Eigen::Isometry3d> drawPlacement(std::uint64_t seed, int& redraws) const {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> x(kMinX, kMaxX), y(kMinY, kMaxY), yaw(-kPi, kPi);
        for (redraws = 0; redraws < kPlacementDraws; ++redraws) {
            const Eigen::Isometry3d placement =
                Eigen::Translation3d(x(rng), y(rng), 0.0) *
                Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ());
            if (truePlan(planner_, scene_, placement, objectFromGrasp_).feasible) return placement;
        }
        return std::nullopt;
    }

    static TrialOutcome finish(TrialOutcome outcome, std::chrono::steady_clock::time_point start) {
        outcome.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return outcome;
    }

    Scene scene_;
    ParameterSet params_;
    GraspTrialOptions options_;
    Eigen::Isometry3d objectFromGrasp_;
    GraspPlanner planner_;
    SimulatedSource source_;
    std::shared_ptr<SimulatedArm> arm_;
    std::unique_ptr<Pipeline> pipeline_;
    int id_ = 0;
    std::optional<Eigen::Vector3d> centroid_;
};

std::string percent(int part, int whole) {
    char text[16];
    std::snprintf(text, sizeof text, "%.1f%%", whole > 0 ? 100.0 * part / whole : 0.0);
    return text;
}

/// p50, p95 and the count of `ms`.
nlohmann::json timesJson(const std::vector<double>& ms) {
    return {{"p50", percentile(ms, 50.0)}, {"p95", percentile(ms, 95.0)}, {"count", ms.size()}};
}

/// One object's (or the total's) counts.
struct Tally {
    int trials = 0, successes = 0, laserDetections = 0, redraws = 0;
    std::map<std::string, int> failures;
    std::map<std::string, std::vector<std::string>> examples;  ///< a few details per failure
    std::vector<double> graspErrorsMm, seconds;
    /// The first estimate of each trial's lock, and every estimate and tracking update after.
    std::vector<double> firstPoseMs, laterPoseMs, trackingMs;

    void add(const TrialOutcome& o) {
        ++trials;
        successes += o.success ? 1 : 0;
        laserDetections += o.laserDetected ? 1 : 0;
        redraws += o.redraws;
        if (!o.success) {
            ++failures[o.failure];
            auto& list = examples[o.failure];
            if (list.size() < 3 && !o.detail.empty()) list.push_back(o.detail);
        }
        if (o.graspErrorMm) graspErrorsMm.push_back(*o.graspErrorMm);
        seconds.push_back(o.seconds);
        if (!o.poseEstimateMs.empty()) firstPoseMs.push_back(o.poseEstimateMs.front());
        laterPoseMs.insert(laterPoseMs.end(),
                           o.poseEstimateMs.begin() + (o.poseEstimateMs.empty() ? 0 : 1),
                           o.poseEstimateMs.end());
        trackingMs.insert(trackingMs.end(), o.poseTrackingMs.begin(), o.poseTrackingMs.end());
    }
    nlohmann::json toJson() const {
        nlohmann::json j = {{"trials", trials},
                            {"successes", successes},
                            {"laser_detections", laserDetections},
                            {"success_rate", trials ? double(successes) / trials : 0.0},
                            {"redraws", redraws},
                            {"failures", failures},
                            {"failure_examples", examples}};
        if (!graspErrorsMm.empty()) j["grasp_error_mm_p50"] = percentile(graspErrorsMm, 50.0);
        if (!seconds.empty()) j["seconds_per_trial_p50"] = percentile(seconds, 50.0);
        j["pose_first_estimate_ms"] = timesJson(firstPoseMs);
        j["pose_later_estimates_ms"] = timesJson(laterPoseMs);
        j["pose_tracking_ms"] = timesJson(trackingMs);
        return j;
    }
};

/// Every object's counts, and the total, of one teaching mode.
struct TeachingTally {
    std::map<std::string, Tally> objects;
    Tally total;

    nlohmann::json toJson() const {
        nlohmann::json byObject = nlohmann::json::object();
        for (const auto& [name, tally] : objects) byObject[name] = tally.toJson();
        return {{"objects", byObject}, {"total", total.toJson()}};
    }
    /// The paper's Table 3: a row per object and the total.
    void markdown(std::ostream& md) const {
        md << "| Object | Trials | Laser detected | Successes | Success rate | Redraws | Failures "
              "|\n"
           << "|---|---|---|---|---|---|---|\n";
        const auto row = [&](const std::string& name, const Tally& t) {
            std::string failures;
            for (const auto& [reason, count] : t.failures) {
                failures += (failures.empty() ? "" : "; ") + reason + " " + std::to_string(count);
            }
            md << "| " << name << " | " << t.trials << " | " << t.laserDetections << " | "
               << t.successes << " | " << percent(t.successes, t.trials) << " | " << t.redraws
               << " | " << failures << " |\n";
        };
        for (const auto& [name, tally] : objects) row(name, tally);
        row("**total**", total);
    }
};

}  // namespace

Eigen::Isometry3d topDownHand(const Eigen::Vector3d& position, double yawRad) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = Eigen::Vector3d(std::cos(yawRad), std::sin(yawRad), 0.0);
    pose.linear().col(1) = Eigen::Vector3d(std::sin(yawRad), -std::cos(yawRad), 0.0);
    pose.linear().col(2) = -Eigen::Vector3d::UnitZ();
    pose.translation() = position;
    return pose;
}

GraspTrialReport runGraspTrials(const GraspTrialOptions& options, const ParameterSet& params) {
    ParameterSet trialParams = params;
    trialParams.set(param::sim_seed, int(options.seed % 1000000000u));
    trialParams.set(param::sim_fps, options.fps);
    // Only the libraries captured here: none of the user's from the default folder.
    const std::filesystem::path libraryDir =
        std::filesystem::temp_directory_path() /
        ("lasergrasp-grasp-trials-" + std::to_string(std::random_device{}()));
    trialParams.set(param::pose_library_dir, libraryDir.string());
    const Scene demo = demoScene();

    if (options.teachings.empty()) throw std::invalid_argument("no teaching mode to run");
    std::map<GraspTeaching, TeachingTally> tallies;
    for (const ObjectKind kind : options.objects) {
        const SceneObject& object = objectOfKind(demo, kind);
        const std::string name = kindName(kind);
        SimulatedTurntable turntable(demo, object.id, trialParams);
        const TemplateLibrary library = captureTemplates(turntable, name, kind, 0, trialParams);
        for (const GraspTeaching teaching : options.teachings) {
            const Eigen::Isometry3d objectFromGrasp =
                teaching == GraspTeaching::Judged ? teachTopDownGrasp(demo, object, trialParams)
                                                  : teachCentroidGrasp(demo, object, trialParams);
            // The object frame at capture is the turntable frame at the initial template.
            auto taught = std::make_shared<TemplateLibrary>(library);
            taught->turntableFromGrasp = objectFromGrasp;
            ObjectTrials trials(demo, object, trialParams, std::move(taught), objectFromGrasp,
                                options);
            TeachingTally& tally = tallies[teaching];
            for (int t = 0; t < options.trials; ++t) {
                const TrialOutcome o = trials.run(
                    mixSeed(mixSeed(options.seed, std::uint64_t(kind)), std::uint64_t(t)));
                tally.objects[name].add(o);
                tally.total.add(o);
            }
        }
    }
    std::filesystem::remove_all(libraryDir);

    nlohmann::json teachingJson = nlohmann::json::object();
    std::vector<double> seconds;
    for (const auto& [teaching, tally] : tallies) {
        teachingJson[teachingName(teaching)] = tally.toJson();
        seconds.insert(seconds.end(), tally.total.seconds.begin(), tally.total.seconds.end());
    }
    const double secondsPerTrial =
        seconds.empty() ? 0.0
                        : std::accumulate(seconds.begin(), seconds.end(), 0.0) / seconds.size();
    const TeachingTally& headline = tallies.at(options.teachings.front());
    const nlohmann::json headlineJson = headline.toJson();
    const nlohmann::json report = {
        {"teaching_headline", teachingName(options.teachings.front())},
        {"objects", headlineJson["objects"]},
        {"total", headlineJson["total"]},
        {"teaching", teachingJson},
        {"seed", options.seed},
        {"seconds_per_trial", secondsPerTrial},
        {"params",
         {{"trials_per_object", options.trials},
          {"placement",
           "the object alone on the table, any yaw, x in [-0.25, 0.25] m, y in "
           "[-0.20, 0.15] m of the demo table, redrawn until the taught grasp is "
           "within reach"},
          {"taught_grasp",
           {{"judged",
             "top-down over the centroid, the turn and height that hold for the most of 12 "
             "turns of the object about its vertical in the simulated judgement, then the "
             "longest run of heights"},
            {"centroid",
             "top-down through the centroid, the fingers across the narrowest width of the "
             "footprint, at the centroid's height or the lowest above it the planner finds "
             "feasible; no judgement"}}},
          {"fps", options.fps},
          {"templates", trialParams.get(param::pose_capture_k)},
          {"pose_method", trialParams.get(param::pose_method)},
          {"joint_speed_fraction", trialParams.get(param::grasp_exec_joint_speed_fraction)},
          {"linear_speed_mps", trialParams.get(param::grasp_exec_linear_speed_mps)},
          {"lift_height_m", trialParams.get(param::grasp_plan_lift_height_m)},
          {"lifted_share", kLiftedShare}}}};

    std::ostringstream md;
    for (const GraspTeaching teaching : options.teachings) {
        md << "## grasp-trials: " << options.trials << " trials per object, seed " << options.seed
           << ", " << teachingName(teaching) << " teaching (the paper's Table 3)\n\n";
        tallies.at(teaching).markdown(md);
        md << "\n";
    }
    GraspTrialReport out;
    out.json = report.dump(2);
    out.markdown = md.str();
    out.secondsPerTrial = secondsPerTrial;
    return out;
}

}  // namespace lasergrasp::core
