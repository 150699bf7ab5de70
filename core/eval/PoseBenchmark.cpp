#include "eval/PoseBenchmark.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cloud/ClusterPixels.h"
#include "cloud/TabletopSegmenter.h"
#include "common/Percentiles.h"
#include "pose/TemplateCapture.h"
#include "sim/MeshSymmetry.h"
#include "sim/SceneLoader.h"
#include "sim/SeedHash.h"
#include "sim/SimulatedTurntable.h"

namespace lasergrasp::core {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSuccessDeg = 5.0;  // the success: rotation error < 5 deg ...
constexpr double kSuccessMm = 5.0;   // ... and translation error < 5 mm
/// An unseen turn (unseenTurnOfTruth): ideal depths further apart than this differ (about twice
/// the simulated sensor's noise at the table) ...
constexpr double kUnseenDepthM = 0.003;
/// ... and at most this share of the object's pixels may differ (a handle's sliver is seen).
constexpr double kUnseenShare = 0.01;
/// Turns smaller than the success threshold are scored as they are: turned by a degree or two,
/// any object's view changes by little, and the view test would forgive a small real error.
constexpr double kMinUnseenTurnDeg = kSuccessDeg;
/// An unseen turn counts as forgiven when it lowers the error by more than this (a symmetry's
/// turn, the toy's half turn, is forgiven already).
constexpr double kUnseenGainDeg = 0.5;

/// One estimate against the truth, in the turntable frame.
struct Sample {
    Eigen::Vector3d eulerDeg;            ///< estimated rotation about x, y, z (R = Rz Ry Rx)
    Eigen::Vector3d translationMm;       ///< estimated translation
    Eigen::Vector3d truthEulerDeg;       ///< the true motion's rotation, as eulerDeg
    Eigen::Vector3d truthTranslationMm;  ///< the true motion's translation
    double frobeniusRatio = 0.0;         ///< E_r, strict: against the true pose
    double rotationDeg = 0.0;
    double translationErrorMm = 0.0;
    double seconds = 0.0;
    std::map<std::string, double> stageMs;  ///< the estimator's steps, summed per step
    bool success = false;                   ///< strict
    /// The turn about the object's axis the camera cannot see, forgiven by the _visible
    /// figures (0: none).
    double unseenTurnDeg = 0.0;
    double frobeniusRatioVisible = 0.0;  ///< E_r forgiving the unseen turn
    bool successVisible = false;         ///< success forgiving the unseen turn
    bool ambiguous = false;              ///< the method said the turn is a guess
    bool found = false;  ///< the method gave a transform (a failure scores as the identity)
};

/// Mean and (population) standard deviation of each component.
struct Spread {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Vector3d std = Eigen::Vector3d::Zero();
};

template <typename Get>
Spread spreadOf(const std::vector<Sample>& samples, Get get) {
    Spread s;
    if (samples.empty()) return s;
    for (const auto& x : samples) s.mean += get(x);
    s.mean /= double(samples.size());
    for (const auto& x : samples) s.std += (get(x) - s.mean).cwiseAbs2();
    s.std = (s.std / double(samples.size())).cwiseSqrt();
    return s;
}

template <typename Get>
double meanOf(const std::vector<Sample>& samples, Get get) {
    double sum = 0.0;
    for (const auto& x : samples) sum += get(x);
    return samples.empty() ? 0.0 : sum / double(samples.size());
}

std::vector<double> valuesOf(const std::vector<Sample>& samples, double Sample::*field) {
    std::vector<double> values;
    for (const auto& x : samples) values.push_back(x.*field);
    return values;
}

/// Angles (x, y, z) in degrees with R = Rz Ry Rx, y in [-90, 90] and x, z in (-180, 180]: the
/// paper's table columns. Eigen's eulerAngles() keeps its first angle in [0, 180], which turns a
/// small negative yaw into a 180-degree triple.
Eigen::Vector3d eulerXyzDeg(const Eigen::Matrix3d& r) {
    const double y = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
    return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), y, std::atan2(r(1, 0), r(0, 0))) / kDeg;
}

/// The turn phi about z (object frame) whose R * Rz(phi) is nearest `estimated`: phi maximising
/// trace(R_est^T R Rz(phi)) minimises ||R_est - R Rz(phi)||_F.
double nearestTurnAboutZ(const Eigen::Matrix3d& estimated, const Eigen::Matrix3d& truth) {
    const Eigen::Matrix3d a = estimated.transpose() * truth;
    return std::atan2(a(0, 1) - a(1, 0), a(0, 0) + a(1, 1));
}

/// The object's pixels that two ideal views disagree on: shown in one only, or in both with
/// depths more than kUnseenDepthM apart; as a share of the pixels either shows it in.
double viewDifference(const RenderOutput& a, const RenderOutput& b, int objectId) {
    int shown = 0, differ = 0;
    for (int v = 0; v < a.labels.rows; ++v) {
        for (int u = 0; u < a.labels.cols; ++u) {
            const bool inA = a.labels.at<std::uint16_t>(v, u) == objectId;
            const bool inB = b.labels.at<std::uint16_t>(v, u) == objectId;
            if (!inA && !inB) continue;
            ++shown;
            if (inA != inB ||
                std::abs(a.depth.at<float>(v, u) - b.depth.at<float>(v, u)) > kUnseenDepthM)
                ++differ;
        }
    }
    return shown ? double(differ) / shown : 0.0;
}

/// `estimated` and `truth` (turntable frame) scored, strictly; `unseen`, if set, is the truth
/// turned by a turn the camera cannot see, which the _visible figures forgive when it gives the
/// smaller error.
Sample scoreEstimate(const PoseEstimate& e, const Eigen::Isometry3d& estimated,
                     const Eigen::Isometry3d& truth, const std::optional<Eigen::Isometry3d>& unseen,
                     const MeshSymmetry& symmetry) {
    Sample s;
    s.eulerDeg = eulerXyzDeg(estimated.linear());
    s.translationMm = estimated.translation() * 1000.0;
    s.truthEulerDeg = eulerXyzDeg(truth.linear());
    s.truthTranslationMm = truth.translation() * 1000.0;
    const auto succeeds = [&](const PoseError& error) {
        return e.found && error.degrees < kSuccessDeg && error.translationM * 1000.0 < kSuccessMm;
    };
    const PoseError strict = poseError(estimated, truth, symmetry);
    PoseError visible = strict;
    if (unseen) {
        const PoseError forgiven = poseError(estimated, *unseen, symmetry);
        if (forgiven.degrees < strict.degrees - kUnseenGainDeg) {
            visible = forgiven;
            s.unseenTurnDeg = std::abs(nearestTurnAboutZ(unseen->linear(), truth.linear())) / kDeg;
        }
    }
    s.frobeniusRatio = strict.frobeniusRatio;
    s.rotationDeg = strict.degrees;
    s.translationErrorMm = strict.translationM * 1000.0;
    s.success = succeeds(strict);
    s.frobeniusRatioVisible = visible.frobeniusRatio;
    s.successVisible = succeeds(visible);
    s.seconds = e.totalMs / 1000.0;
    for (const auto& t : e.timings) s.stageMs[t.stage] += t.ms;
    s.ambiguous = e.ambiguous;
    s.found = e.found;
    return s;
}

nlohmann::json vec(const Eigen::Vector3d& v) {
    return {v.x(), v.y(), v.z()};
}

/// Every estimate of `samples` against its truth, so that each failure can be looked at.
nlohmann::json estimatesJson(const std::vector<Sample>& samples) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : samples) {
        list.push_back({{"truth_euler_deg", vec(s.truthEulerDeg)},
                        {"truth_translation_mm", vec(s.truthTranslationMm)},
                        {"euler_deg", vec(s.eulerDeg)},
                        {"translation_mm", vec(s.translationMm)},
                        {"rotation_error_deg", s.rotationDeg},
                        {"translation_error_mm", s.translationErrorMm},
                        {"found", s.found},
                        {"ambiguous", s.ambiguous},
                        {"success", s.success},
                        {"unseen_turn_deg", s.unseenTurnDeg},
                        {"success_visible", s.successVisible},
                        {"t_s", s.seconds}});
    }
    return list;
}

/// The estimates the method did not call ambiguous.
std::vector<Sample> confident(const std::vector<Sample>& samples) {
    std::vector<Sample> kept;
    for (const auto& s : samples) {
        if (!s.ambiguous) kept.push_back(s);
    }
    return kept;
}

/// Each step of the estimator over the estimates that took it: p50, p95 and how many took it.
nlohmann::json stagesJson(const std::vector<Sample>& samples) {
    std::map<std::string, std::vector<double>> ms;
    for (const auto& s : samples) {
        for (const auto& [stage, value] : s.stageMs) ms[stage].push_back(value);
    }
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& [stage, values] : ms) {
        stages[stage] = {{"p50", percentile(values, 50)},
                         {"p95", percentile(values, 95)},
                         {"estimates", values.size()}};
    }
    return stages;
}

nlohmann::json objectJson(const std::vector<Sample>& samples, const MeshSymmetry& symmetry) {
    const Spread euler = spreadOf(samples, [](const Sample& s) { return s.eulerDeg; });
    const Spread t = spreadOf(samples, [](const Sample& s) { return s.translationMm; });
    return {
        {"repeats", samples.size()},
        {"symmetry", symmetry.name()},
        {"euler_deg_mean", vec(euler.mean)},
        {"euler_deg_std", vec(euler.std)},
        {"translation_mm_mean", vec(t.mean)},
        {"translation_mm_std", vec(t.std)},
        {"E_r", meanOf(samples, [](const Sample& s) { return s.frobeniusRatio; })},
        {"P_r_mm", meanOf(samples, [](const Sample& s) { return s.translationErrorMm; })},
        {"rotation_error_deg_p50", percentile(valuesOf(samples, &Sample::rotationDeg), 50)},
        {"t_s", percentile(valuesOf(samples, &Sample::seconds), 50)},
        {"t_s_p95", percentile(valuesOf(samples, &Sample::seconds), 95)},
        {"stages_ms", stagesJson(samples)},
        {"success_rate", meanOf(samples, [](const Sample& s) { return s.success ? 1.0 : 0.0; })},
        {"found_rate", meanOf(samples, [](const Sample& s) { return s.found ? 1.0 : 0.0; })},
        {"ambiguous_rate",
         meanOf(samples, [](const Sample& s) { return s.ambiguous ? 1.0 : 0.0; })},
        {"E_r_visible", meanOf(samples, [](const Sample& s) { return s.frobeniusRatioVisible; })},
        {"success_rate_visible",
         meanOf(samples, [](const Sample& s) { return s.successVisible ? 1.0 : 0.0; })},
        {"unseen_turn_rate",
         meanOf(samples, [](const Sample& s) { return s.unseenTurnDeg > 0.0 ? 1.0 : 0.0; })},
        {"E_r_confident",
         meanOf(confident(samples), [](const Sample& s) { return s.frobeniusRatio; })},
        {"success_rate_confident",
         meanOf(confident(samples), [](const Sample& s) { return s.success ? 1.0 : 0.0; })}};
}

std::string pm(double mean, double std, int decimals) {
    char text[48];
    std::snprintf(text, sizeof text, "%.*f ± %.*f", decimals, mean, decimals, std);
    return text;
}

std::string fixed(double value, int decimals) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

/// One method's table: a row per object, like the paper's Tables 1 and 2.
std::string methodTable(const std::string& method, const nlohmann::json& m) {
    std::ostringstream out;
    out << "### " << method << "\n\n"
        << "| object | x (deg) | y (deg) | z (deg) | Px (mm) | Py (mm) | Pz (mm) | E_r (%) | "
           "P_r (mm) | success | t (s) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& [kind, o] : m.at("objects").items()) {
        const std::string symmetry = o.at("symmetry");
        out << "| " << kind << (symmetry == "none" ? "" : " (" + symmetry + ")");
        for (int i = 0; i < 3; ++i)
            out << " | " << pm(o["euler_deg_mean"][i], o["euler_deg_std"][i], 2);
        for (int i = 0; i < 3; ++i)
            out << " | " << pm(o["translation_mm_mean"][i], o["translation_mm_std"][i], 2);
        out << " | " << fixed(100.0 * o["E_r"].get<double>(), 2) << " | " << fixed(o["P_r_mm"], 2)
            << " | " << fixed(100.0 * o["success_rate"].get<double>(), 0) << "% | "
            << fixed(o["t_s"], 3) << " |\n";
    }
    out << "| **all** | | | | | | | **" << fixed(100.0 * m["E_r"].get<double>(), 2) << "** | **"
        << fixed(m["P_r_mm"], 2) << "** | **" << fixed(100.0 * m["success_rate"].get<double>(), 0)
        << "%** | **" << fixed(m["t_s"], 3) << "** |\n\n";
    return out.str();
}

std::string summaryTable(const nlohmann::json& methods) {
    std::ostringstream out;
    out << "| method | E_r (%) | P_r (mm) | success | unseen turn | E_r_visible (%) | "
           "success_visible | found | said ambiguous | E_r when not (%) | success when not | "
           "t per estimate p50 (s) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    const auto percent = [](const nlohmann::json& value, int decimals) {
        return fixed(100.0 * value.get<double>(), decimals);
    };
    for (const auto& [name, m] : methods.items()) {
        out << "| " << name << " | " << percent(m["E_r"], 2) << " | " << fixed(m["P_r_mm"], 2)
            << " | " << percent(m["success_rate"], 1) << "% | " << percent(m["unseen_turn_rate"], 1)
            << "% | " << percent(m["E_r_visible"], 2) << " | "
            << percent(m["success_rate_visible"], 1) << "% | "
            << fixed(100.0 * m["found_rate"].get<double>(), 1) << "% | "
            << fixed(100.0 * m["ambiguous_rate"].get<double>(), 1) << "% | "
            << fixed(100.0 * m["E_r_confident"].get<double>(), 2) << " | "
            << fixed(100.0 * m["success_rate_confident"].get<double>(), 1) << "% | "
            << fixed(m["t_s"], 3) << " |\n";
    }
    return out.str();
}

/// A segmented target and the table plane it was found on (camera frame).
struct SegmentedTarget {
    CloudXYZRGBConstPtr cloud;
    Eigen::Vector4f plane;
};

/// The segmented target: the largest cluster, as the object is alone on the table.
SegmentedTarget segmentTarget(const Frame& frame, const ParameterSet& params,
                              const std::string& what) {
    const TabletopSegmentation s = TabletopSegmenter(params).segment(frame);
    if (s.clusters.empty())
        throw std::runtime_error(what + ": no object segmented (" + s.status + ")");
    return {clusterPointsAtFullResolution(frame, s, 0, params), s.plane};
}

}  // namespace

std::optional<Eigen::Isometry3d> unseenTurnOfTruth(const SimulatedTurntable& turntable,
                                                   const RenderOutput& truthView,
                                                   const Eigen::Isometry3d& truth,
                                                   const Eigen::Isometry3d& estimated) {
    const double phi = nearestTurnAboutZ(estimated.linear(), truth.linear());
    if (std::abs(phi) < kMinUnseenTurnDeg * kDeg) return std::nullopt;
    const Eigen::Isometry3d turned = truth * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ());
    const double difference =
        viewDifference(truthView, turntable.idealRender(turned), turntable.object().id);
    return difference <= kUnseenShare ? std::optional(turned) : std::nullopt;
}

Eigen::Isometry3d paperProtocolMotion() {
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.translate(Eigen::Vector3d(0.010, 0.010, 0.0));
    m.rotate(Eigen::AngleAxisd(45.0 * kDeg, Eigen::Vector3d::UnitZ()));
    return m;
}

Eigen::Isometry3d randomMotion(std::uint64_t seed, int index, const Mesh& mesh) {
    std::mt19937_64 rng(mixSeed(seed, std::uint64_t(index)));
    std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-5.0 * kDeg, 5.0 * kDeg),
        shift(-0.03, 0.03);
    Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
    m.translate(Eigen::Vector3d(shift(rng), shift(rng), 0.0));
    m.rotate(Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()) *
             Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitY()) *
             Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()));
    double lowest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& v : mesh.vertices)
        lowest = std::min(lowest, (m * v.cast<double>()).z());
    if (std::isfinite(lowest)) m.pretranslate(Eigen::Vector3d(0.0, 0.0, -lowest));
    return m;
}

Eigen::Isometry3d cameraJitter(std::uint64_t seed, int index, double degrees, double metres,
                               const Eigen::Vector3d& pivot,
                               const Eigen::Isometry3d& worldFromCamera) {
    std::mt19937_64 rng(mixSeed(seed ^ 0x6a177e5ull, std::uint64_t(index)));
    std::normal_distribution<double> gauss;
    const auto randomDirection = [&] {
        const Eigen::Vector3d v(gauss(rng), gauss(rng), gauss(rng));
        return v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitZ();
    };
    const Eigen::Vector3d axis = randomDirection();
    const Eigen::Isometry3d turn = Eigen::Translation3d(pivot) *
                                   Eigen::AngleAxisd(degrees * kDeg, axis) *
                                   Eigen::Translation3d(-pivot);
    return Eigen::Translation3d(metres * randomDirection()) * turn * worldFromCamera;
}

PoseError poseError(const Eigen::Isometry3d& estimated, const Eigen::Isometry3d& truth,
                    const MeshSymmetry& symmetry) {
    const Eigen::Matrix3d& r = estimated.linear();
    Eigen::Matrix3d reference = truth.linear();
    if (symmetry.sphereCentre) {
        reference = r;
    } else if (symmetry.bodyOfRevolution()) {
        reference = truth.linear() * Eigen::AngleAxisd(nearestTurnAboutZ(r, truth.linear()),
                                                       Eigen::Vector3d::UnitZ())
                                         .matrix();
    } else {
        for (int j = 1; j < symmetry.turnsAboutZ; ++j) {
            const Eigen::Matrix3d turned =
                truth.linear() *
                Eigen::AngleAxisd(2.0 * M_PI * j / symmetry.turnsAboutZ, Eigen::Vector3d::UnitZ())
                    .matrix();
            if ((r - turned).norm() < (r - reference).norm()) reference = turned;
        }
    }
    PoseError e;
    e.frobeniusRatio = (r - reference).norm() / reference.norm();
    e.degrees = Eigen::AngleAxisd(r.transpose() * reference).angle() / kDeg;
    const Eigen::Vector3d origin = symmetry.sphereCentre.value_or(Eigen::Vector3d::Zero());
    e.translationM = (estimated * origin - truth * origin).norm();
    return e;
}

namespace {

/// options.libraryDirs, loaded, by the kind they hold.
std::map<ObjectKind, TemplateLibrary> givenLibraries(const PoseBenchOptions& options) {
    std::map<ObjectKind, TemplateLibrary> libraries;
    for (const std::string& dir : options.libraryDirs) {
        TemplateLibrary library = loadTemplateLibrary(dir);
        libraries.emplace(library.kind, std::move(library));
    }
    return libraries;
}

}  // namespace

PoseBenchReport runPoseBenchmark(const PoseBenchOptions& options, const ParameterSet& params) {
    ParameterSet simParams = params;
    simParams.set(param::sim_seed, int(options.seed % 1000000000u));
    const Scene scene = demoScene();
    const std::map<ObjectKind, TemplateLibrary> libraries = givenLibraries(options);
    std::map<std::string, std::map<std::string, std::vector<Sample>>> samples;
    std::map<std::string, MeshSymmetry> symmetry;
    std::map<std::string, std::pair<double, double>> tiltErrorDeg;  // free, tilt-only
    for (const ObjectKind kind : options.objects) {
        const SceneObject& object = objectOfKind(scene, kind);
        const std::string name = kindName(kind);
        symmetry[name] = meshSymmetry(*object.mesh);
        SimulatedTurntable turntable(scene, object.id, simParams);
        const auto given = libraries.find(kind);
        const TemplateLibrary library =
            given != libraries.end()
                ? given->second
                : captureTemplates(turntable, name, kind, options.k, simParams);
        const auto model = buildLibraryModel(library, params);
        tiltErrorDeg[name] = {model->tiltErrorDeg, model->tiltOnlyErrorDeg};
        // The truth's frames, not the library's: a guided capture estimates its own.
        const Eigen::Isometry3d captureFromTurntable = turntable.cameraFromTurntable();
        for (int r = 0; r < options.repeats; ++r) {
            const Eigen::Isometry3d truth = options.randomPoses
                                                ? randomMotion(options.seed, r, *object.mesh)
                                                : paperProtocolMotion();
            Scene seenFrom = scene;
            seenFrom.worldFromCamera =
                cameraJitter(options.seed, r, options.cameraJitterDeg, options.cameraJitterM,
                             object.worldFromObject.translation(), scene.worldFromCamera);
            SimulatedTurntable live(seenFrom, object.id, simParams);
            const SegmentedTarget target = segmentTarget(live.frame(truth, 1000 + r), simParams,
                                                         name + " target " + std::to_string(r + 1));
            const RenderOutput truthView = live.idealRender(truth);
            const Eigen::Isometry3d liveFromTurntable = live.cameraFromTurntable();
            for (const PoseMethod method : options.methods) {
                std::srand(unsigned(mixSeed(options.seed, std::uint64_t(r)) % 65536u));
                const PoseEstimate e =
                    estimatePose(library, *target.cloud, method, params, model.get(), target.plane);
                // targetFromInitial takes the capture's camera frame to the live one.
                const Eigen::Isometry3d estimated(
                    liveFromTurntable.inverse() *
                    Eigen::Isometry3d(e.targetFromInitial.cast<double>()) * captureFromTurntable);
                samples[poseMethodName(method)][name].push_back(scoreEstimate(
                    e, estimated, truth, unseenTurnOfTruth(live, truthView, truth, estimated),
                    symmetry[name]));
            }
        }
    }
    nlohmann::json methods = nlohmann::json::object();
    for (const auto& [method, byObject] : samples) {
        std::vector<Sample> all;
        nlohmann::json objects = nlohmann::json::object();
        for (const auto& [name, list] : byObject) {
            objects[name] = objectJson(list, symmetry[name]);
            objects[name]["estimates"] = estimatesJson(list);
            objects[name]["free_fit_tilt_error_deg"] = tiltErrorDeg[name].first;
            objects[name]["tilt_only_fit_tilt_error_deg"] = tiltErrorDeg[name].second;
            all.insert(all.end(), list.begin(), list.end());
        }
        nlohmann::json m = objectJson(all, MeshSymmetry());
        methods[method] = {{"E_r", m["E_r"]},
                           {"P_r_mm", m["P_r_mm"]},
                           {"t_s", m["t_s"]},
                           {"t_s_p95", m["t_s_p95"]},
                           {"stages_ms", m["stages_ms"]},
                           {"success_rate", m["success_rate"]},
                           {"E_r_visible", m["E_r_visible"]},
                           {"success_rate_visible", m["success_rate_visible"]},
                           {"unseen_turn_rate", m["unseen_turn_rate"]},
                           {"rotation_error_deg_p50", m["rotation_error_deg_p50"]},
                           {"found_rate", m["found_rate"]},
                           {"ambiguous_rate", m["ambiguous_rate"]},
                           {"E_r_confident", m["E_r_confident"]},
                           {"success_rate_confident", m["success_rate_confident"]},
                           {"objects", objects}};
    }
    const nlohmann::json report = {
        {"default", params.get(param::pose_method)},
        {"k", options.k},
        {"repeats", options.repeats},
        {"poses", options.randomPoses ? "random" : "paper"},
        {"seed", options.seed},
        {"camera_jitter",
         {{"deg", options.cameraJitterDeg}, {"mm", options.cameraJitterM * 1000.0}}},
        {"methods", methods}};
    std::ostringstream md;
    md << "## bench-pose: k = " << options.k << ", " << options.repeats << " repeats, "
       << (options.randomPoses ? "random" : "paper") << " poses";
    if (options.cameraJitterDeg != 0.0 || options.cameraJitterM != 0.0)
        md << ", the camera moved by " << fixed(options.cameraJitterDeg, 1) << " deg and "
           << fixed(options.cameraJitterM * 1000.0, 0) << " mm after the capture";
    md << "\n\n" << summaryTable(methods) << "\n";
    for (const auto& [name, m] : methods.items()) md << methodTable(name, m);
    md << "(revolution), (half turn): the object looks the same turned about its axis by any "
          "angle or by half a turn, so its errors ignore that turn; (sphere): it looks the same "
          "rotated any way about its centre, so only the centre's shift is an error. A turn about "
          "the object's axis that the camera cannot see (rendered without noise, at most 1% of "
          "the object's pixels change by more than 3 mm: a cup with its handle behind it) is "
          "forgiven only by the _visible columns; E_r and success count it as an error. An "
          "estimate that failed (not "
          "found) is scored as the identity.\n";
    return {report.dump(2), md.str()};
}

}  // namespace lasergrasp::core
