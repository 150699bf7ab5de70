#include "pose/PoseEstimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "common/Percentiles.h"
#include "pose/CloudPreparation.h"
#include "pose/KeypointRegistration.h"
#include "pose/ModelRegistration.h"
#include "pose/OverlapFilter.h"
#include "common/StageThreads.h"

namespace lasergrasp::core {

namespace {

struct MethodName {
    PoseMethod method;
    const char* name;
};

constexpr MethodName kMethodNames[] = {
    {PoseMethod::VfhOnly, "vfh"},
    {PoseMethod::VfhKeypoints, "vfh+keypoints"},
    {PoseMethod::VfhFilteredKeypoints, "vfh+filtered-keypoints"},
    {PoseMethod::VfhFilteredKeypointsIcp, "vfh+filtered-keypoints+icp"},
    {PoseMethod::VfhIcp, "vfh+icp"},
    {PoseMethod::VfhPrerejectiveIcp, "vfh+prerejective+icp"},
    {PoseMethod::VfhModelIcp, "vfh+model-icp"},
};

/// The centroid of `cloud`.
Eigen::Vector3f centroidOf(const CloudXYZRGB& cloud) {
    Eigen::Vector4f c;
    pcl::compute3DCentroid(cloud, c);
    return c.head<3>();
}

/// The translation taking the centroid of `source` onto that of `target`.
Eigen::Matrix4f centroidAlignment(const CloudXYZRGB& source, const CloudXYZRGB& target) {
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<3, 1>(0, 3) = centroidOf(target) - centroidOf(source);
    return m;
}

/// The templates in order of VFH distance, nearest first (unusable ones last).
std::vector<int> templatesByDistance(const CoarseMatchResult& coarse) {
    std::vector<int> order(coarse.distances.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    const auto key = [&](int i) {
        const double d = coarse.distances[std::size_t(i)];
        return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
    };
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
    return order;
}

/// A source cloud centred at `s` turned by `yaw` about z through its centroid, then shifted in x
/// and y onto the target's centroid `t`: an ICP seed for an object standing on the table (clouds
/// in the table frame).
Eigen::Matrix4f uprightSeed(const Eigen::Vector3f& s, const Eigen::Vector3f& t, double yaw) {
    const Eigen::Vector3f shift(t.x(), t.y(), s.z());
    const Eigen::Affine3f seed = Eigen::Translation3f(shift) *
                                 Eigen::AngleAxisf(float(yaw), Eigen::Vector3f::UnitZ()) *
                                 Eigen::Translation3f(-s);
    return seed.matrix();
}

/// `cloud` in the turntable frame, whose z is the table normal.
CloudXYZRGB inTableFrame(const CloudXYZRGB& cloud, const Eigen::Matrix4f& tableFromCamera) {
    CloudXYZRGB out;
    pcl::transformPointCloud(cloud, out, tableFromCamera);
    return out;
}

Eigen::Matrix4f turnAboutZ(double yaw) {
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<3, 3>(0, 0) = Eigen::AngleAxisf(float(yaw), Eigen::Vector3f::UnitZ()).matrix();
    return m;
}

/// The turn about z of a rigid motion whose axis stays near z (table frame).
double yawOf(const Eigen::Matrix4f& m) {
    return std::atan2(double(m(1, 0)), double(m(0, 0)));
}

/// The tunables of the model method (pose.model.* and pose.registration.*). Every value comes
/// from the parameter table, which holds the defaults.
struct ModelSettings {
    RegistrationSettings rough, fine, free, tiltOnly, settle;
    double modelLeafM;
    int templates, turns, keep;
    bool freeRefinement;
    double minTiltRad, maxTiltRad;
    double freeInlierLoss, smallTiltInlierGain;
    double maxTiltErrorDeg;
    double ambiguityMargin;
    double visibilityStepRad, visibilityRayRad, visibilityExplainM;
    double visibilityTolerance;
    double retryInlierRatio, seedTiltRad;
    int tiltRounds;

    explicit ModelSettings(const ParameterSet& p)
        : rough(RegistrationSettings::fromParameters(p)),
          fine(rough),
          free(rough),
          tiltOnly(rough),
          settle(rough) {
        rough.icpPlanar = fine.icpPlanar = true;
        rough.icpMinEigenvalue = fine.icpMinEigenvalue =
            p.get(param::pose_model_planar_min_eigenvalue);
        rough.icpOutlineM = fine.icpOutlineM = p.get(param::pose_model_voxel_leaf_m);
        rough.icpMaxDistanceM = p.get(param::pose_model_coarse_distance_m);
        rough.icpIterations = p.get(param::pose_model_coarse_iterations);
        fine.icpStartDistanceM = rough.icpMaxDistanceM;
        fine.voxelLeafM = p.get(param::pose_model_fine_voxel_leaf_m);
        free.icpStartDistanceM = free.icpMaxDistanceM;  // it starts from a fine fit
        free.voxelLeafM = p.get(param::pose_model_free_voxel_leaf_m);
        tiltOnly = free;
        tiltOnly.icpTiltOnly = true;
        tiltOnly.icpMinEigenvalue = p.get(param::pose_model_tilt_min_eigenvalue);
        settle = fine;
        settle.voxelLeafM = free.voxelLeafM;
        settle.icpStartDistanceM = settle.icpMaxDistanceM;
        settle.icpIterations = p.get(param::pose_model_settle_iterations);
        modelLeafM = p.get(param::pose_model_voxel_leaf_m);
        templates = p.get(param::pose_model_templates);
        turns = p.get(param::pose_model_turns);
        keep = p.get(param::pose_model_keep);
        freeRefinement = p.get(param::pose_model_free_refinement);
        minTiltRad = p.get(param::pose_model_min_tilt_deg) * M_PI / 180.0;
        maxTiltRad = p.get(param::pose_model_max_tilt_deg) * M_PI / 180.0;
        freeInlierLoss = p.get(param::pose_model_free_inlier_loss);
        smallTiltInlierGain = p.get(param::pose_model_small_tilt_inlier_gain);
        maxTiltErrorDeg = p.get(param::pose_model_max_tilt_error_deg);
        ambiguityMargin = p.get(param::pose_model_ambiguity_margin);
        visibilityStepRad = p.get(param::pose_model_visibility_step_deg) * M_PI / 180.0;
        visibilityRayRad = p.get(param::pose_model_visibility_ray_rad);
        visibilityExplainM = p.get(param::pose_model_visibility_explain_m);
        visibilityTolerance = p.get(param::pose_model_visibility_tolerance);
        retryInlierRatio = p.get(param::pose_model_retry_inlier_ratio);
        seedTiltRad = p.get(param::pose_model_seed_tilt_deg) * M_PI / 180.0;
        tiltRounds = p.get(param::pose_model_tilt_rounds);
    }
};

/// View `i` of the library turned back onto the initial template (table frame).
CloudXYZRGB viewAtInitial(const TemplateLibrary& library, std::size_t i,
                          const Eigen::Matrix4f& tableFromCamera) {
    const TemplateView& view = library.views[i];
    CloudXYZRGB turned;
    pcl::transformPointCloud(*view.cloud, turned, turnAboutZ(-view.yawRad) * tableFromCamera);
    return turned;
}

/// Every view of the library but `except` (if any) turned back onto the initial template and
/// merged (table frame): the object from all around, where each view alone shows one side.
CloudXYZRGB fusedModel(const TemplateLibrary& library, const Eigen::Matrix4f& tableFromCamera,
                       double leafM, std::optional<std::size_t> except = std::nullopt) {
    auto merged = std::make_shared<CloudXYZRGB>();
    for (std::size_t i = 0; i < library.views.size(); ++i) {
        if (i != except) *merged += viewAtInitial(library, i, tableFromCamera);
    }
    return *voxelDownsample(merged, leafM);
}

/// How far a rotation tilts the z axis, in radians.
double tiltOf(const Eigen::Matrix3f& rotation) {
    return std::acos(std::clamp(double(rotation(2, 2)), -1.0, 1.0));
}

/// LibraryModel::tiltErrorDeg and tiltOnlyErrorDeg, one per solver of `solvers` (the free and
/// the tilt-only ICP's settings): each view (upright) fitted upright, then by the solver, onto
/// the model fused from the others; the median tilt. Infinite with fewer than 3 views or no fit.
std::vector<double> tiltErrorsDeg(const TemplateLibrary& library,
                                  const Eigen::Matrix4f& tableFromCamera, const ModelSettings& s,
                                  const std::vector<const RegistrationSettings*>& solvers,
                                  double normalRadiusM) {
    std::vector<std::vector<double>> tilts(solvers.size());
    for (std::size_t i = 0; library.views.size() >= 3 && i < library.views.size(); ++i) {
        const ModelTarget others(fusedModel(library, tableFromCamera, s.modelLeafM, i),
                                 normalRadiusM);
        const CloudXYZRGB view = viewAtInitial(library, i, tableFromCamera);
        const RegistrationResult upright = others.refine(view, Eigen::Matrix4f::Identity(), s.fine);
        if (!upright.converged) continue;
        for (std::size_t j = 0; j < solvers.size(); ++j) {
            const RegistrationResult free = others.refine(view, upright.transform, *solvers[j]);
            if (free.converged)
                tilts[j].push_back(tiltOf(free.transform.block<3, 3>(0, 0)) * 180.0 / M_PI);
        }
    }
    std::vector<double> medians;
    for (const auto& t : tilts)
        medians.push_back(t.empty() ? std::numeric_limits<double>::infinity() : percentile(t, 50));
    return medians;
}

/// The turn about z between two motions, in [0, pi].
double turnBetween(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b) {
    return std::abs(std::remainder(yawOf(a) - yawOf(b), 2.0 * M_PI));
}

/// Up to `keep` of the hypotheses, best first (most inliers), each turned more than `minTurn`
/// from every one kept before it: distinct basins, not one basin several times.
std::vector<RegistrationResult> distinctBest(std::vector<RegistrationResult> hypotheses, int keep,
                                             double minTurn) {
    std::stable_sort(hypotheses.begin(), hypotheses.end(),
                     [](const auto& a, const auto& b) { return a.inlierRatio > b.inlierRatio; });
    std::vector<RegistrationResult> kept;
    for (auto& h : hypotheses) {
        if (int(kept.size()) >= keep) break;
        const bool distinct = std::all_of(kept.begin(), kept.end(), [&](const auto& k) {
            return turnBetween(h.transform, k.transform) > minTurn;
        });
        if (distinct) kept.push_back(std::move(h));
    }
    return kept;
}

/// The tilt of the upright fit `upright` (observed -> model, table frame; or a fit seeded tilted,
/// which the planar ICP keeps so) refined by `solver`
/// (the free 6-DoF ICP, or the tilt-only one followed by an upright-motion fit) on denser points
/// (pose.model.free_voxel_leaf_m: a tilt of a few degrees moves points by a millimetre or two,
/// which 5 mm voxels average away). The upright fit of a tilted object is off in its shift too (by
/// 8 mm for a banana tilted 5 deg), which this corrects. Kept when the object ends up tilted by
/// pose.model.min_tilt_deg (less is the free fit's own noise: the object stays upright, unless
/// the tilt gains pose.model.small_tilt_inlier_gain of the inlier share: a 19 cm fork tilted 2 deg
/// raises its end by 7 mm) to pose.model.max_tilt_deg and loses at most
/// pose.model.free_inlier_loss of the inlier share: where the data hardly hold the tilt (a cup
/// whose handle is out of sight), a free ICP can slide off along the object instead, keeping a
/// low RMSE on a third of the points.
std::optional<RegistrationResult> tiltRefinement(const ModelTarget& model,
                                                 const CloudXYZRGB& observed,
                                                 const RegistrationResult& upright,
                                                 const RegistrationSettings& solver,
                                                 const ModelSettings& s) {
    // The tilt-only fit leaves the turn and the shift along the table where the upright fit had
    // them; an upright-motion fit from the tilted pose settles them. They take turns
    // (pose.model.tilt_rounds): a spoon's roll and its sideways shift trade for one another, and
    // one round of each can stop at the roll's wrong sign. A round that moves the object by less
    // than kSettledM and kSettledRad ends them.
    constexpr float kSettledM = 1e-4f;
    constexpr double kSettledRad = 0.05 * M_PI / 180.0;
    RegistrationResult free = model.refine(observed, upright.transform, solver);
    for (int round = 1; solver.icpTiltOnly && free.converged; ++round) {
        free = model.refine(observed, free.transform, s.settle);
        if (round >= s.tiltRounds || !free.converged) break;
        const Eigen::Matrix4f settled = free.transform;
        free = model.refine(observed, free.transform, solver);
        const Eigen::Matrix4f step = free.transform * settled.inverse();
        if (step.block<3, 1>(0, 3).norm() < kSettledM &&
            Eigen::AngleAxisf(step.block<3, 3>(0, 0)).angle() < kSettledRad)
            break;
    }
    const double tilt = tiltOf(free.transform.block<3, 3>(0, 0));
    const bool seen =
        tilt >= s.minTiltRad || free.inlierRatio >= upright.inlierRatio + s.smallTiltInlierGain;
    const bool kept = free.converged && seen && tilt <= s.maxTiltRad &&
                      free.inlierRatio >= upright.inlierRatio - s.freeInlierLoss;
    return kept ? std::optional(std::move(free)) : std::nullopt;
}

/// The middle of the longest run of consecutive `kept` entries, going round (index; 0 when every
/// entry is kept: no run starts anywhere). `kept` is not empty.
std::size_t middleOfLongestRun(const std::vector<bool>& kept) {
    const std::size_t n = kept.size();
    std::size_t bestStart = 0, bestLength = 0;
    for (std::size_t start = 0; start < n; ++start) {
        if (!kept[start] || kept[(start + n - 1) % n]) continue;  // not where a run starts
        std::size_t length = 0;
        while (length < n && kept[(start + length) % n]) ++length;
        if (length > bestLength) bestStart = start, bestLength = length;
    }
    return (bestStart + bestLength / 2) % n;
}

/// `fit` (observed -> model, table frame) turned about the model's axis into the middle of the
/// turns whose view of the model the camera's points explain as well as the best one does
/// (ModelTarget::unexplainedShares within pose.model.visibility_tolerance), and its fitness
/// measured there. Where an object looks alike turned, a cup with its handle behind it, ICP
/// settles anywhere, often where the handle would be in view; no points were seen there, so that
/// turn is wrong. The middle of the turns that hide it is the smallest worst-case error. Not
/// refined by ICP there: nothing holds the turn, and ICP slid a cup 40 deg off the middle, back
/// to where its handle shows. nullopt when the turned fit loses more than
/// pose.model.ambiguity_margin of the inlier share.
std::optional<RegistrationResult> turnFromVisibility(
    const ModelTarget& model, const CloudXYZRGB& observed, const CloudXYZRGB& target,
    const RegistrationResult& fit, const Eigen::Matrix4f& cameraFromTable, const ModelSettings& s) {
    const int steps = std::max(1, int(std::lround(2.0 * M_PI / s.visibilityStepRad)));
    std::vector<Eigen::Matrix4f> placements;
    for (int i = 0; i < steps; ++i)
        placements.push_back(cameraFromTable *
                             (turnAboutZ(2.0 * M_PI * i / steps) * fit.transform).inverse());
    const std::vector<double> unexplained =
        model.unexplainedShares(placements, target, s.visibilityRayRad, s.visibilityExplainM);
    const double least = *std::min_element(unexplained.begin(), unexplained.end());
    std::vector<bool> kept;
    for (const double u : unexplained) kept.push_back(u <= least + s.visibilityTolerance);
    const std::size_t middle = middleOfLongestRun(kept);
    if (middle == 0) return std::nullopt;  // the fit is where it belongs
    RegistrationResult turned = model.fitness(
        observed, turnAboutZ(2.0 * M_PI * double(middle) / steps) * fit.transform, s.fine);
    if (!turned.converged || turned.inlierRatio < fit.inlierRatio - s.ambiguityMargin)
        return std::nullopt;
    return turned;
}

/// A basin's final fit, and whether its tilt was refined.
struct BasinFit {
    RegistrationResult fit;
    bool tilted = false;
};

/// `fits` sorted best first: most inliers.
void sortByInliers(std::vector<BasinFit>& fits) {
    std::stable_sort(fits.begin(), fits.end(), [](const auto& a, const auto& b) {
        return a.fit.inlierRatio > b.fit.inlierRatio;
    });
}

/// The basin `start` falls into: the fine upright fit from it and, with a `tiltSolver`,
/// tiltRefinement; nullopt when the fine fit does not converge.
std::optional<BasinFit> basinFit(const ModelTarget& model, const CloudXYZRGB& observed,
                                 const Eigen::Matrix4f& start,
                                 const RegistrationSettings* tiltSolver, const ModelSettings& s) {
    BasinFit f{model.refine(observed, start, s.fine)};
    if (!f.fit.converged) return std::nullopt;
    if (tiltSolver) {
        if (auto tilted = tiltRefinement(model, observed, f.fit, *tiltSolver, s))
            f = {std::move(*tilted), true};
    }
    return f;
}

/// The fits of the pose.model.keep best distinct basins that the `seeds` (observed -> model,
/// table frame) fall into, best first (most inliers): a few coarse upright iterations from each
/// seed, then basinFit. Seeds and basins are refined on the pose threads. With `mustTilt`
/// (the seeds were tilted), a basin whose tilt refinement fails is left out: its tilt is the
/// seed's guess.
std::vector<BasinFit> basinFits(const ModelTarget& model, const CloudXYZRGB& observed,
                                const std::vector<Eigen::Matrix4f>& seeds,
                                const RegistrationSettings* tiltSolver, double step,
                                const ModelSettings& s, bool mustTilt, PoseEstimate& e) {
    const auto rough =
        timeStage(e.timings, mustTilt ? "model icp: tilted seeds" : "model icp: seeds", [&] {
            return inParallel(seeds.size(), [&](std::size_t i) {
                return model.refine(observed, seeds[i], s.rough);
            });
        });
    std::vector<RegistrationResult> hypotheses;
    for (const RegistrationResult& r : rough) {
        if (r.converged) hypotheses.push_back(r);
    }
    const std::vector<RegistrationResult> starts =
        distinctBest(std::move(hypotheses), s.keep, step / 2.0);
    const auto fits =
        timeStage(e.timings, mustTilt ? "model icp: tilted basins" : "model icp: basins", [&] {
            return inParallel(starts.size(), [&](std::size_t i) {
                return basinFit(model, observed, starts[i].transform, tiltSolver, s);
            });
        });
    std::vector<BasinFit> finals;
    for (const std::optional<BasinFit>& f : fits) {
        if (f && (f->tilted || !mustTilt)) finals.push_back(*f);
    }
    sortByInliers(finals);
    return finals;
}

/// Each seed (observed -> model, table frame) tilted by `tiltRad` about the model's own x and y
/// axes, both ways, through the observed centroid `centroid`: where no upright seed reaches a
/// tilted object's basin (a spoon whose bowl end is raised 1 cm fits better reversed), a tilted
/// one can.
std::vector<Eigen::Matrix4f> tiltedSeeds(const std::vector<Eigen::Matrix4f>& seeds,
                                         const Eigen::Vector3f& centroid, double tiltRad) {
    std::vector<Eigen::Matrix4f> tilted;
    for (const Eigen::Matrix4f& seed : seeds) {
        const Eigen::Vector3f c = (seed * centroid.homogeneous()).head<3>();
        for (const Eigen::Vector3f axis : {Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY()}) {
            for (const double sign : {1.0, -1.0}) {
                const Eigen::Affine3f turn = Eigen::Translation3f(c) *
                                             Eigen::AngleAxisf(float(sign * tiltRad), axis) *
                                             Eigen::Translation3f(-c);
                tilted.push_back(turn.matrix() * seed);
            }
        }
    }
    return tilted;
}

/// `fit` (observed -> model, table frame `cameraFromTable`) as the motion taking template X onto
/// the target (camera frame), X being the template nearest to the fit's turn (`templateIndex`).
RegistrationResult templateOntoTarget(const TemplateLibrary& library, RegistrationResult fit,
                                      const Eigen::Matrix4f& cameraFromTable, int& templateIndex) {
    const Eigen::Matrix4f libraryTableFromCamera =
        library.cameraFromTurntable.matrix().cast<float>().inverse();
    const Eigen::Matrix4f initialToObserved = fit.transform.inverse();
    const double step = 2.0 * M_PI / library.k;
    templateIndex =
        int(std::lround(yawOf(initialToObserved) / step) % library.k + library.k) % library.k;
    fit.transform = cameraFromTable * initialToObserved *
                    turnAboutZ(-library.views[std::size_t(templateIndex)].yawRad) *
                    libraryTableFromCamera;
    fit.coarseTransform = fit.transform;
    return fit;
}

/// Ours. Registering one template view to the target is biased: each sees parts of the object
/// the other does not, and ICP settles up to 6 degrees towards the template's own turn half-way
/// between templates. So the target is registered onto the fused model of all views instead,
/// where every observed point has its counterpart. The object stands on the table: its motion is
/// a turn about the table normal and a shift along the table, so ICP is restricted to that
/// (PCL's 2D transformation estimation in the table frame), seeded from each of the VFH-nearest
/// pose.model.templates templates turned by pose.model.turns seeds over one template step. Every
/// seed gets a few coarse iterations; the pose.model.keep best of distinct basins are refined
/// to the end and the one fitting most observed points wins; a rival basin fitting within
/// pose.model.ambiguity_margin makes the estimate ambiguous. Each basin's tilt is refined
/// (tiltRefinement) before they compare, by the free ICP or else the tilt-only one, where the
/// library's tilt error for it allows. A best fit with fewer than pose.model.retry_inlier_ratio
/// inliers is searched again from the seeds tilted (tiltedSeeds). An ambiguous turn is then
/// taken by turnFromVisibility.
/// `templateIndex` becomes the template nearest to the estimated turn; the result takes that
/// template onto the target (camera frame).
/// The table is the live one (`cameraFromTable`, liveTableFrame()); the model and the templates
/// stay in the library's.
RegistrationResult modelIcp(const TemplateLibrary& library, const LibraryModel& model,
                            const CloudXYZRGB& target, const Eigen::Matrix4f& cameraFromTable,
                            const ParameterSet& params, PoseEstimate& e) {
    const ModelTarget& fused = *model.fused;
    const CoarseMatchResult& coarse = e.coarse;
    int& templateIndex = e.templateIndex;
    const ModelSettings s(params);
    const Eigen::Matrix4f libraryTableFromCamera =
        library.cameraFromTurntable.matrix().cast<float>().inverse();
    const CloudXYZRGB observed = inTableFrame(target, cameraFromTable.inverse());
    const std::vector<int> order = templatesByDistance(coarse);
    const double step = 2.0 * M_PI / library.k;
    const Eigen::Vector3f observedCentroid = centroidOf(observed);
    std::vector<Eigen::Matrix4f> seeds;
    for (int c = 0; c < std::min(int(order.size()), s.templates); ++c) {
        const TemplateView& view = library.views[std::size_t(order[std::size_t(c)])];
        const Eigen::Vector3f viewCentroid =
            centroidOf(inTableFrame(*view.cloud, libraryTableFromCamera));
        for (int j = 0; j < s.turns; ++j) {
            // Seeds at 0, +-step/turns, +-2 step/turns, ...: nearest the template's own turn first.
            const double yaw = ((j + 1) / 2) * (j % 2 ? 1.0 : -1.0) * step / s.turns;
            seeds.push_back(
                (uprightSeed(viewCentroid, observedCentroid, yaw) * turnAboutZ(view.yawRad))
                    .inverse());
        }
    }
    // Each basin's tilt is refined before they compare: upright, the wrong turn of a tilted fork
    // fits more points than the right one.
    const RegistrationSettings* tiltSolver = nullptr;
    if (s.freeRefinement && model.tiltErrorDeg <= s.maxTiltErrorDeg)
        tiltSolver = &s.free;
    else if (s.freeRefinement && model.tiltOnlyErrorDeg <= s.maxTiltErrorDeg)
        tiltSolver = &s.tiltOnly;
    std::vector<BasinFit> finals = basinFits(fused, observed, seeds, tiltSolver, step, s, false, e);
    // A poor best fit: the object may be tilted too far for upright seeds to reach its basin.
    if (tiltSolver && (finals.empty() || finals.front().fit.inlierRatio < s.retryInlierRatio)) {
        std::vector<BasinFit> tilted =
            basinFits(fused, observed, tiltedSeeds(seeds, observedCentroid, s.seedTiltRad),
                      tiltSolver, step, s, true, e);
        finals.insert(finals.end(), std::make_move_iterator(tilted.begin()),
                      std::make_move_iterator(tilted.end()));
        sortByInliers(finals);
    }
    if (finals.empty()) {
        RegistrationResult failed;
        failed.status = "no ICP seed converged";
        return failed;
    }
    // Another basin fitting about as well, turned by more than a step of the visibility sweep:
    // the object looks the same turned (a cup whose handle is out of sight, a ball), and the turn
    // is a guess. Said, not hidden. Two basins of a cup can settle 14 deg apart, both with the
    // handle in view: closer than half a template step, but still a guess.
    for (std::size_t i = 1; i < finals.size(); ++i) {
        const double turn = turnBetween(finals[i].fit.transform, finals.front().fit.transform);
        if (turn > s.visibilityStepRad &&
            finals[i].fit.inlierRatio >= finals.front().fit.inlierRatio - s.ambiguityMargin) {
            e.ambiguous = true;
            e.rivalTurnDeg = turn * 180.0 / M_PI;
            break;
        }
    }
    e.tiltRefined = finals.front().tilted;
    RegistrationResult best = std::move(finals.front().fit);
    if (e.ambiguous) {
        if (auto turned = timeStage(e.timings, "model icp: visibility turn", [&] {
                return turnFromVisibility(fused, observed, target, best, cameraFromTable, s);
            })) {
            best = std::move(*turned);
            e.turnFromVisibility = true;
        }
    }
    return templateOntoTarget(library, std::move(best), cameraFromTable, templateIndex);
}

/// The template X onto the target with the method's registration.
RegistrationResult registerTemplate(const CloudXYZRGB& x, const CloudXYZRGB& target,
                                    PoseMethod method, int k, const ParameterSet& params,
                                    std::vector<StageTiming>& timings) {
    const RegistrationSettings reg = RegistrationSettings::fromParameters(params);
    const KeypointSettings keypoints = KeypointSettings::fromParameters(params);
    switch (method) {
        case PoseMethod::VfhOnly: {
            RegistrationResult r;
            r.transform = r.coarseTransform = centroidAlignment(x, target);
            r.converged = true;
            return r;
        }
        case PoseMethod::VfhKeypoints:
            return registerByKeypoints(x, target, keypoints);
        case PoseMethod::VfhFilteredKeypoints:
        case PoseMethod::VfhFilteredKeypointsIcp: {
            const double f =
                clampOverlapFraction(OverlapSettings::fromParameters(params).fraction, k);
            const auto [xc, nc] = timeStage(timings, "overlap filter", [&] {
                return std::make_pair(overlapFilter(x, f), overlapFilter(target, f));
            });
            RegistrationResult r = registerByKeypoints(*xc, *nc, keypoints);
            if (method == PoseMethod::VfhFilteredKeypoints || !r.converged) return r;
            RegistrationResult refined = refineByIcp(x, target, r.transform, reg);
            refined.coarseTransform = r.transform;
            return refined;
        }
        case PoseMethod::VfhIcp:
            return refineByIcp(x, target, centroidAlignment(x, target), reg);
        case PoseMethod::VfhPrerejectiveIcp:
            return registerClouds(x, target, reg);
        case PoseMethod::VfhModelIcp:
            break;  // chooses its own template: see modelIcp()
    }
    return {};
}

std::string fitStatus(const TemplateLibrary& library, const PoseEstimate& e) {
    char text[160];
    std::snprintf(text, sizeof text, "%s: template %d of %d, inlier RMSE %.2f mm, %.0f%% inliers",
                  library.name.c_str(), e.templateIndex + 1, library.k,
                  e.precise.inlierRmseM * 1000.0, e.confidence * 100.0);
    std::string status = text;
    if (e.ambiguous) {
        std::snprintf(text, sizeof text, "; ambiguous: turned %.0f deg fits as well",
                      e.rivalTurnDeg);
        status += text;
    }
    if (e.tiltRefined) status += "; tilt refined";
    if (e.turnFromVisibility) status += "; turned to keep the unseen out of view";
    return status;
}

/// The table the target stands on (camera frame): the library's table frame laid onto the live
/// `plane` by the smallest turn taking its normal onto the plane's, so that turns about the
/// normal keep the library's reference to the camera, its origin dropped onto the plane. The
/// library's own frame when there is no plane, or one with no finite normal.
Eigen::Matrix4f liveTableFrame(const Eigen::Isometry3d& cameraFromTurntable,
                               const std::optional<Eigen::Vector4f>& plane) {
    const Eigen::Matrix4f library = cameraFromTurntable.matrix().cast<float>();
    if (!plane || !plane->allFinite() || plane->head<3>().norm() < 1e-6f) return library;
    const Eigen::Vector4d p = plane->cast<double>() / plane->head<3>().cast<double>().norm();
    // The camera (the origin) is above the table: up is the side of the plane it is on.
    const Eigen::Vector4d up = p[3] < 0.0 ? Eigen::Vector4d(-p) : p;
    const Eigen::Vector3d normal = up.head<3>();
    Eigen::Isometry3d frame = cameraFromTurntable;
    frame.linear() =
        Eigen::Quaterniond::FromTwoVectors(frame.linear().col(2), normal).toRotationMatrix() *
        frame.linear();
    const Eigen::Vector3d origin = cameraFromTurntable.translation();
    frame.translation() = origin - (normal.dot(origin) + up[3]) * normal;
    return frame.matrix().cast<float>();
}

/// The estimate's last steps once the registration `e.precise` took template X
/// (`e.templateIndex`) onto the target: its fitness, Eq. (2), found, good and the status.
void finishEstimate(const TemplateLibrary& library, const CloudXYZRGB& target,
                    const ParameterSet& params, PoseEstimate& e) {
    if (!e.precise.converged) {
        e.status = "registration failed: " + e.precise.status;
        return;
    }
    // Every method is judged by the same fitness: template X moved onto the whole target.
    const CloudXYZRGB& x = *library.views[std::size_t(e.templateIndex)].cloud;
    const RegistrationSettings reg = RegistrationSettings::fromParameters(params);
    timeStage(e.timings, "fitness",
              [&] { measureFitness(x, target, reg.inlierDistanceM, e.precise); });
    // Eq. (2): initial template -> X (the known turn) -> target (the registration).
    e.targetFromInitial =
        e.precise.transform * library.viewFromInitial(e.templateIndex).matrix().cast<float>();
    e.found = true;
    e.confidence = e.precise.inlierRatio;
    e.good = e.precise.inlierRatio >= params.get(param::pose_estimate_min_inlier_ratio) &&
             e.precise.inlierRmseM <= params.get(param::pose_estimate_max_rmse_m);
    e.status = (e.good ? "" : "poor fit: ") + std::string(e.tracked ? "tracked: " : "") +
               fitStatus(library, e);
}

PoseEstimate estimateUnchecked(const TemplateLibrary& library, const CloudXYZRGB& target,
                               PoseMethod method, const ParameterSet& params,
                               const LibraryModel* model,
                               const std::optional<Eigen::Vector4f>& tablePlane) {
    PoseEstimate e;
    e.method = method;
    if (library.views.empty()) {
        e.status = "the library '" + library.name + "' has no templates";
        return e;
    }
    const VfhSettings vfh = VfhSettings::fromParameters(params);
    const VfhDescriptor targetVfh =
        timeStage(e.timings, "vfh", [&] { return computeVfh(target, vfh); });
    std::vector<VfhDescriptor> templates;
    for (const auto& view : library.views) templates.push_back(view.vfh);
    e.coarse = timeStage(e.timings, "coarse match", [&] { return matchVfh(targetVfh, templates); });
    e.templateIndex = e.coarse.best;
    if (e.templateIndex < 0) {
        e.status = "coarse match failed: " + e.coarse.status;
        return e;
    }
    e.precise = timeStage(e.timings, "registration", [&] {
        if (method == PoseMethod::VfhModelIcp)
            return modelIcp(library, model ? *model : *buildLibraryModel(library, params), target,
                            liveTableFrame(library.cameraFromTurntable, tablePlane), params, e);
        return registerTemplate(*library.views[std::size_t(e.templateIndex)].cloud, target, method,
                                library.k, params, e.timings);
    });
    finishEstimate(library, target, params, e);
    return e;
}

/// `fit` (observed -> model) turned back to the turn of `seed`, about the observed `centroid`:
/// the fit's shift with the seed's turn. Where the points do not hold the turn (an ambiguous
/// estimate, a cup's handle out of sight), ICP lets it creep a few degrees a frame, back to
/// where the handle would show; the turn the estimate settled stays.
Eigen::Matrix4f withTurnOf(const Eigen::Matrix4f& seed, const Eigen::Matrix4f& fit,
                           const Eigen::Vector3f& centroid) {
    Eigen::Matrix4f kept = seed;
    const Eigen::Vector3f centroidInModel = (fit * centroid.homogeneous()).head<3>();
    kept.block<3, 1>(0, 3) = centroidInModel - seed.block<3, 3>(0, 0) * centroid;
    return kept;
}

/// trackPose() without its guard against PCL's exceptions.
PoseEstimate trackUnchecked(const TemplateLibrary& library, const CloudXYZRGB& target,
                            const PoseEstimate& last, const Eigen::Vector3f& shift,
                            const ParameterSet& params, const LibraryModel& model,
                            const std::optional<Eigen::Vector4f>& tablePlane) {
    PoseEstimate e = last;  // the turn's ambiguity and how it was settled stay the lock's
    e.timings.clear();
    e.found = e.good = false;
    e.tracked = true;
    const Eigen::Matrix4f cameraFromTable = liveTableFrame(library.cameraFromTurntable, tablePlane);
    const Eigen::Matrix4f tableFromCamera = cameraFromTable.inverse();
    const Eigen::Matrix4f libraryCameraFromTable =
        library.cameraFromTurntable.matrix().cast<float>();
    // targetFromInitial = cameraFromTable * initialToObserved * libraryTableFromCamera (Eq. (2)
    // with X's own turn cancelling), so the last fit is recovered in this frame's table frame.
    Eigen::Matrix4f modelFromObserved =
        (tableFromCamera * last.targetFromInitial * libraryCameraFromTable).inverse();
    Eigen::Matrix4f moveBack = Eigen::Matrix4f::Identity();
    moveBack.block<3, 1>(0, 3) = -(tableFromCamera.block<3, 3>(0, 0) * shift);
    modelFromObserved = modelFromObserved * moveBack;
    // The fine upright fit, a few iterations per rejection distance: it starts where the
    // object was a frame ago.
    RegistrationSettings track = ModelSettings(params).fine;
    track.icpIterations = params.get(param::pose_stage_track_iterations);
    const CloudXYZRGB observed = inTableFrame(target, tableFromCamera);
    e.precise = timeStage(e.timings, "registration",
                          [&] { return model.fused->refine(observed, modelFromObserved, track); });
    if (e.precise.converged && last.ambiguous)
        e.precise.transform =
            withTurnOf(modelFromObserved, e.precise.transform, centroidOf(observed));
    if (e.precise.converged)
        e.precise =
            templateOntoTarget(library, std::move(e.precise), cameraFromTable, e.templateIndex);
    finishEstimate(library, target, params, e);
    return e;
}

}  // namespace

std::vector<PoseMethod> allPoseMethods() {
    std::vector<PoseMethod> methods;
    for (const auto& m : kMethodNames) methods.push_back(m.method);
    return methods;
}

std::string poseMethodName(PoseMethod method) {
    for (const auto& m : kMethodNames) {
        if (m.method == method) return m.name;
    }
    return "?";
}

std::optional<PoseMethod> poseMethodFromName(const std::string& name) {
    for (const auto& m : kMethodNames) {
        if (name == m.name) return m.method;
    }
    return std::nullopt;
}

std::shared_ptr<const LibraryModel> buildLibraryModel(const TemplateLibrary& library,
                                                      const ParameterSet& params) {
    const Eigen::Matrix4f tableFromCamera =
        library.cameraFromTurntable.matrix().cast<float>().inverse();
    const ModelSettings s(params);
    const double normalRadiusM = params.get(param::pose_model_normal_radius_m);
    auto model = std::make_shared<LibraryModel>();
    model->fused = std::make_shared<const ModelTarget>(
        fusedModel(library, tableFromCamera, s.modelLeafM), normalRadiusM);
    const std::vector<double> errors =
        tiltErrorsDeg(library, tableFromCamera, s, {&s.free, &s.tiltOnly}, normalRadiusM);
    model->tiltErrorDeg = errors[0];
    model->tiltOnlyErrorDeg = errors[1];
    return model;
}

PoseEstimate estimatePose(const TemplateLibrary& library, const CloudXYZRGB& target,
                          PoseMethod method, const ParameterSet& params, const LibraryModel* model,
                          const std::optional<Eigen::Vector4f>& tablePlane) {
    const auto start = std::chrono::steady_clock::now();
    PoseEstimate e;
    try {
        e = estimateUnchecked(library, target, method, params, model, tablePlane);
    } catch (const std::exception& error) {  // PCL throws on some degenerate inputs
        e.method = method;
        e.status = std::string("pose estimation failed: ") + error.what();
    }
    e.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return e;
}

PoseEstimate trackPose(const TemplateLibrary& library, const CloudXYZRGB& target,
                       const PoseEstimate& last, const Eigen::Vector3f& shift,
                       const ParameterSet& params, const LibraryModel& model,
                       const std::optional<Eigen::Vector4f>& tablePlane) {
    const auto start = std::chrono::steady_clock::now();
    PoseEstimate e;
    if (!last.found || last.method != PoseMethod::VfhModelIcp || !model.fused) {
        e = last;
        e.found = e.good = false;
        e.status = "nothing to track: the last estimate is not a vfh+model-icp one";
    } else {
        try {
            e = trackUnchecked(library, target, last, shift, params, model, tablePlane);
        } catch (const std::exception& error) {  // PCL throws on some degenerate inputs
            e.found = e.good = false;
            e.status = std::string("pose tracking failed: ") + error.what();
        }
    }
    e.totalMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return e;
}

}  // namespace lasergrasp::core
