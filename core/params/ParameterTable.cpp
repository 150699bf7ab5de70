#include "params/ParameterTable.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace lasergrasp::core {

namespace {

constexpr int kSchemaVersion = 1;

ParameterSpec boolParam(std::string key, bool def, std::string doc) {
    return {std::move(key), ParameterType::Bool, def, "", 0, 1, std::move(doc), {}};
}
ParameterSpec intParam(std::string key, int def, std::string unit, int lo, int hi,
                       std::string doc) {
    return {std::move(key), ParameterType::Int, def, std::move(unit), double(lo),
            double(hi),     std::move(doc),     {}};
}
ParameterSpec doubleParam(std::string key, double def, std::string unit, double lo, double hi,
                          std::string doc) {
    return {
        std::move(key), ParameterType::Double, def, std::move(unit), lo, hi, std::move(doc), {}};
}
ParameterSpec textParam(std::string key, std::string def, std::string doc) {
    return {std::move(key), ParameterType::Text, std::move(def), "", 0, 0, std::move(doc), {}};
}
ParameterSpec choiceParam(std::string key, std::string def, std::vector<std::string> choices,
                          std::string doc) {
    return {std::move(key), ParameterType::Choice, std::move(def), "", 0, 0,
            std::move(doc), std::move(choices)};
}

std::vector<ParameterSpec> makeTable() {
    return {
        // Simulated source
        doubleParam("sim.fps", 30.0, "Hz", 1.0, 120.0,
                    "Frame rate of the simulated camera when paced in real time"),
        intParam("sim.seed", 1, "", 0, 1000000000, "Seed of every random draw of the simulation"),
        // Simulated depth sensor (structured light, Xtion-like)
        boolParam("sim.noise.enabled", true, "Add the structured-light depth noise model"),
        doubleParam("sim.noise.sigma_z0_mm", 0.93, "mm", 0.0, 20.0,
                    "Axial depth noise: constant term of sigma(z) = a + b z^2"),
        doubleParam("sim.noise.sigma_z2_mm", 1.07, "mm/m^2", 0.0, 20.0,
                    "Axial depth noise: quadratic term b of sigma(z) = a + b z^2"),
        doubleParam("sim.noise.quantization_mm", 1.0, "mm", 0.0, 10.0,
                    "Depth quantisation step (the Xtion reports whole millimetres); 0 = off"),
        doubleParam("sim.noise.edge_jump_m", 0.02, "m", 0.001, 1.0,
                    "Depth jump between neighbours that marks an object edge"),
        intParam("sim.noise.edge_invalid_px", 1, "px", 0, 10,
                 "Pixels invalidated on the far side of a depth edge"),
        doubleParam("sim.noise.oblique_deg", 75.0, "deg", 0.0, 90.0,
                    "Incidence angle beyond which depth pixels start to drop out"),
        doubleParam("sim.noise.oblique_dropout", 0.3, "", 0.0, 1.0,
                    "Depth dropout probability at grazing incidence (ramps up from oblique_deg)"),
        doubleParam("sim.depth.min_m", 0.45, "m", 0.1, 2.0, "Nearest valid depth"),
        doubleParam("sim.depth.max_m", 3.5, "m", 0.5, 10.0, "Farthest valid depth"),
        doubleParam("sim.color.noise_sigma", 2.0, "levels", 0.0, 50.0,
                    "Gaussian noise on the 8-bit colour image"),
        // Simulated laser pointer
        boolParam("sim.laser.enabled", true, "The laser pointer is switched on"),
        doubleParam("sim.laser.tremor_deg", 0.12, "deg", 0.0, 5.0,
                    "Hand tremor: standard deviation of the pointing direction"),
        doubleParam("sim.laser.spot_radius_mm", 1.5, "mm", 0.1, 20.0,
                    "Radius of the laser spot at the pointer's aperture"),
        doubleParam("sim.laser.divergence_mrad", 1.0, "mrad", 0.0, 20.0,
                    "Beam divergence: the spot radius grows by this per metre travelled"),
        doubleParam("sim.laser.power", 1.0, "", 0.0, 4.0,
                    "Brightness of the spot relative to a typical 5 mW red pointer"),
        intParam("sim.laser.script_sweep_frames", 20, "frames", 0, 1000,
                 "Scripted laser path: frames spent sweeping across the table to the next object"),
        intParam("sim.laser.script_dwell_frames", 45, "frames", 1, 10000,
                 "Scripted laser path: frames resting on each object"),
        intParam("sim.laser.script_off_frames", 15, "frames", 0, 1000,
                 "Scripted laser path: frames switched off after about one dwell in three"),
        // Image pre-processing (paper section 2.1)
        boolParam("vision.preprocess.median_enabled", true,
                  "Median filter against salt-and-pepper noise before detection"),
        intParam("vision.preprocess.median_kernel", 3, "px", 1, 9,
                 "Median filter aperture (odd; even values are rounded up)"),
        boolParam("vision.preprocess.saturation_enabled", true,
                  "Lift the saturation of weakly reflective pixels (HSV)"),
        intParam("vision.preprocess.weak_saturation_max", 40, "", 1, 255,
                 "Pixels with 0 < S < this (OpenCV 8-bit HSV) count as weakly reflective"),
        intParam("vision.preprocess.saturation_boost", 50, "", 0, 255,
                 "Added to S of weakly reflective pixels"),
        // CNN detector (YOLO family on OpenCV DNN)
        boolParam("vision.cnn.enabled", true,
                  "Run the CNN detector (without it, object boxes come from depth proposals)"),
        textParam("vision.cnn.model_config", "resources/models/yolo-fastest-1.1-coco.json",
                  "Model description (JSON: files, input size, thresholds, class map)"),
        doubleParam("vision.cnn.score_threshold", 0.0, "", 0.0, 1.0,
                    "Minimum CNN box score; 0 = the model config's value"),
        doubleParam("vision.cnn.nms_threshold", 0.0, "IoU", 0.0, 1.0,
                    "CNN boxes of one class overlapping more are merged; 0 = the model config's"),
        intParam("vision.cnn.input_size", 0, "px", 0, 2048,
                 "Square CNN input side, a multiple of 32; 0 = the model config's value"),
        // Detection stage composition
        choiceParam("vision.objects.source", "depth", {"depth", "cnn"},
                    "Object boxes for the lock: depth proposals, or the CNN (depth if it fails)"),
        choiceParam("vision.laser.input", "raw", {"raw", "preprocessed"},
                    "Image the laser detector looks at"),
        // Classical laser-dot detector (vision/LaserDetector)
        choiceParam("vision.laser.color", "red", {"red", "green", "blue"},
                    "Colour of the pointer: the channel its halo lifts"),
        intParam("vision.laser.min_core_contrast", 25, "levels", 1, 255,
                 "The dot's white core is brighter than its surroundings by at least this"),
        intParam("vision.laser.min_core_level", 245, "levels", 0, 255,
                 "Darkest colour channel at the core's centre at least this (a clipped white)"),
        doubleParam("vision.laser.min_core_radius_px", 0.8, "px", 0.0, 50.0,
                    "Smallest half-contrast radius of the dot's core"),
        doubleParam("vision.laser.max_core_radius_px", 3.0, "px", 0.5, 50.0,
                    "Largest half-contrast radius of the core (larger white spots: highlights)"),
        intParam("vision.laser.bright_surround_level", 200, "levels", 0, 255,
                 "Surround this bright (steel, white): core contrast and size gates relaxed"),
        doubleParam("vision.laser.bright_max_core_radius_px", 5.0, "px", 0.5, 50.0,
                    "Largest half-contrast core radius on such a bright surround"),
        doubleParam("vision.laser.window_scale_px", 2.6, "px", 0.5, 50.0,
                    "Size of the detector's windows (top-hat, rays, surround) in core radii"),
        doubleParam("vision.laser.min_roundness", 0.6, "", 0.0, 1.0,
                    "Share of 16 rays whose core edge lies near the median core radius"),
        doubleParam("vision.laser.min_confidence", 0.5, "", 0.0, 1.0,
                    "The best candidate is the dot when its confidence reaches this"),
        intParam("vision.laser.max_candidates", 400, "", 1, 10000,
                 "Bright spots examined per frame (highest contrast first)"),
        boolParam("vision.laser.prior_enabled", true,
                  "Favour candidates near the last detection (temporal consistency)"),
        doubleParam("vision.laser.prior_radius_px", 10.0, "px", 0.0, 200.0,
                    "Temporal prior: how far the dot may move between two frames"),
        doubleParam("vision.laser.prior_bonus", 1.5, "log-odds", 0.0, 10.0,
                    "Temporal prior: score added to a candidate near the last detection"),
        intParam("vision.laser.prior_frames", 3, "frames", 1, 1000,
                 "Temporal prior: dropped after this many frames without a detection"),
        // Lock (paper section 2.2, with hysteresis)
        intParam("vision.lock.dwell_frames", 3, "frames", 1, 60,
                 "Consecutive frames with the laser inside an object's box before it locks"),
        intParam("vision.lock.release_frames", 5, "frames", 1, 120,
                 "Consecutive frames without the laser on the locked object before it unlocks"),
        doubleParam("vision.lock.margin_px", 2.0, "px", 0.0, 50.0,
                    "The laser box may stick out of the object box by this much"),
        doubleParam("vision.lock.same_object_iou", 0.3, "", 0.0, 1.0,
                    "Boxes of one kind overlapping at least this much are the same object"),
        // Tabletop segmentation (paper section 3.1)
        intParam("cloud.stride", 2, "px", 1, 8,
                 "Keep every n-th depth pixel in each direction for segmentation"),
        doubleParam("cloud.pass.z_min_m", 0.3, "m", 0.0, 5.0, "Pass-through: nearest depth kept"),
        doubleParam("cloud.pass.z_max_m", 1.6, "m", 0.1, 10.0, "Pass-through: farthest depth kept"),
        doubleParam("cloud.pass.x_max_m", 1.0, "m", 0.05, 10.0,
                    "Pass-through: keep points with |x| below this (camera frame)"),
        doubleParam("cloud.pass.y_max_m", 1.0, "m", 0.05, 10.0,
                    "Pass-through: keep points with |y| below this (camera frame)"),
        doubleParam("cloud.voxel_leaf_m", 0.005, "m", 0.001, 0.05, "Voxel grid leaf size"),
        doubleParam("cloud.plane.distance_m", 0.008, "m", 0.001, 0.05,
                    "RANSAC: points closer than this to the plane are table"),
        intParam("cloud.plane.max_iterations", 200, "", 10, 10000, "RANSAC iterations"),
        doubleParam("cloud.plane.min_inlier_share", 0.2, "", 0.0, 1.0,
                    "A plane must hold at least this share of the points to be the table"),
        doubleParam("cloud.object.min_height_m", 0.005, "m", 0.0, 0.1,
                    "Points at least this high above the table belong to objects"),
        doubleParam("cloud.object.max_height_m", 0.35, "m", 0.02, 2.0,
                    "Points higher than this above the table are ignored"),
        boolParam("cloud.object.grow_enabled", true,
                  "Grow object boxes over flat parts near the table (fork handles)"),
        doubleParam("cloud.object.grow_height_m", 0.0018, "m", 0.0, 0.05,
                    "Box growth: lowest smoothed height still counted as object"),
        doubleParam("cloud.cluster.tolerance_m", 0.015, "m", 0.002, 0.2,
                    "Euclidean clustering: neighbour distance"),
        intParam("cloud.cluster.min_points", 25, "", 1, 100000, "Smallest cluster kept"),
        intParam("cloud.cluster.max_points", 40000, "", 10, 1000000, "Largest cluster kept"),
        doubleParam("cloud.determination.threshold", 0.06, "", 0.001, 1.0,
                    "Eq. (1): largest normalised distance from locked box centre to centroid"),
        boolParam("cloud.split.enabled", true,
                  "Split clusters at concave edges (LCCP): objects touching or stacked"),
        intParam(
            "cloud.split.min_cluster_points", 1000, "", 0, 1000000,
            "Concave split: only clusters this large (larger than one small household object)"),
        doubleParam("cloud.split.seed_m", 0.03, "m", 0.005, 0.2,
                    "Concave split: supervoxel seed spacing"),
        doubleParam("cloud.split.concavity_deg", 10.0, "deg", 0.0, 90.0,
                    "Concave split: edges more concave than this separate parts"),
        intParam("cloud.split.min_segment_supervoxels", 15, "", 0, 1000,
                 "Concave split: smaller parts merge back into a neighbour (handles)"),
        boolParam("cloud.outlier.enabled", true, "Statistical outlier removal on each cluster"),
        intParam("cloud.outlier.mean_k", 16, "", 2, 200, "Outlier removal: neighbours considered"),
        doubleParam("cloud.outlier.stddev", 1.5, "sigma", 0.1, 10.0,
                    "Outlier removal: points farther than mean + this x stddev are removed"),
        // Pose: rigid registration (voxel grid, normals, FPFH, prerejective RANSAC, ICP)
        doubleParam("pose.registration.voxel_leaf_m", 0.005, "m", 0.001, 0.05,
                    "Registration: voxel grid leaf applied to both clouds first"),
        intParam("pose.registration.min_points", 30, "", 3, 100000,
                 "Registration: clouds with fewer points after downsampling are refused"),
        doubleParam("pose.registration.normal_radius_m", 0.015, "m", 0.002, 0.2,
                    "Registration: normal estimation search radius"),
        doubleParam("pose.registration.fpfh_radius_m", 0.035, "m", 0.003, 0.3,
                    "Registration: FPFH feature search radius (larger than the normal radius)"),
        intParam("pose.registration.coarse_iterations", 3000, "", 100, 1000000,
                 "Registration: RANSAC iterations of the prerejective coarse alignment"),
        intParam("pose.registration.coarse_randomness", 5, "", 1, 50,
                 "Registration: nearest FPFH matches each RANSAC sample picks from at random"),
        doubleParam("pose.registration.coarse_similarity", 0.9, "", 0.0, 0.99,
                    "Registration: edge-length similarity a RANSAC sample needs to be tried"),
        doubleParam("pose.registration.coarse_inlier_fraction", 0.4, "", 0.01, 1.0,
                    "Registration: share of source points a coarse alignment must fit"),
        doubleParam("pose.registration.coarse_max_distance_m", 0.0125, "m", 0.0005, 0.2,
                    "Registration: inlier distance during the coarse alignment"),
        boolParam("pose.registration.icp_enabled", true,
                  "Registration: refine the coarse alignment with ICP"),
        intParam("pose.registration.icp_iterations", 50, "", 1, 1000,
                 "Registration: ICP iteration cap"),
        doubleParam("pose.registration.icp_max_distance_m", 0.005, "m", 0.0005, 0.2,
                    "Registration: ICP ignores point pairs farther apart than this"),
        doubleParam("pose.registration.inlier_distance_m", 0.003, "m", 0.0001, 0.05,
                    "Registration fitness: a source point this close to the target is an inlier"),
        // Cloud view
        intParam("cloud.display_stride", 2, "px", 1, 8,
                 "Keep every n-th pixel in each direction for the displayed cloud"),
    };
}

bool sameType(const ParameterSpec& spec, const ParameterValue& v) {
    switch (spec.type) {
        case ParameterType::Bool:
            return std::holds_alternative<bool>(v);
        case ParameterType::Int:
            return std::holds_alternative<int>(v);
        case ParameterType::Double:
            return std::holds_alternative<double>(v) || std::holds_alternative<int>(v);
        case ParameterType::Choice:
        case ParameterType::Text:
            return std::holds_alternative<std::string>(v);
    }
    return false;
}

const char* typeName(ParameterType type) {
    switch (type) {
        case ParameterType::Bool:
            return "a boolean";
        case ParameterType::Int:
            return "an integer";
        case ParameterType::Double:
            return "a number";
        case ParameterType::Choice:
        case ParameterType::Text:
            return "a string";
    }
    return "?";
}

/// Checks type and range; returns the normalised value or throws with a message naming the key.
ParameterValue checked(const ParameterSpec& spec, const ParameterValue& v) {
    if (!sameType(spec, v)) {
        throw ParameterError(spec.key + ": expected " + typeName(spec.type) + ", got " +
                             toString(v));
    }
    if (spec.type == ParameterType::Double) {
        const double d = std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
        if (!std::isfinite(d) || d < spec.min || d > spec.max) {
            throw ParameterError(spec.key + ": " + toString(d) + " is outside [" +
                                 toString(spec.min) + ", " + toString(spec.max) + "] " + spec.unit);
        }
        return d;
    }
    if (spec.type == ParameterType::Int) {
        const int i = std::get<int>(v);
        if (i < spec.min || i > spec.max) {
            throw ParameterError(spec.key + ": " + std::to_string(i) + " is outside [" +
                                 toString(spec.min) + ", " + toString(spec.max) + "] " + spec.unit);
        }
    }
    if (spec.type == ParameterType::Choice) {
        const auto& s = std::get<std::string>(v);
        bool allowed = false;
        std::string list;
        for (const auto& c : spec.choices) {
            allowed = allowed || c == s;
            list += (list.empty() ? "" : ", ") + c;
        }
        if (!allowed) throw ParameterError(spec.key + ": '" + s + "' is not one of " + list);
    }
    return v;
}

std::size_t indexOf(const std::string& key) {
    const auto& table = parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        if (table[i].key == key) return i;
    }
    throw ParameterError("unknown parameter '" + key + "'");
}

ParameterValue fromJsonValue(const nlohmann::json& j) {
    if (j.is_boolean()) return j.get<bool>();
    if (j.is_number_integer()) return j.get<int>();
    if (j.is_number_float()) return j.get<double>();
    if (j.is_string()) return j.get<std::string>();
    throw ParameterError("unsupported JSON value " + j.dump());
}

}  // namespace

const std::vector<ParameterSpec>& parameterTable() {
    static const std::vector<ParameterSpec> table = makeTable();
    return table;
}

const ParameterSpec& parameterSpec(const std::string& key) {
    return parameterTable()[indexOf(key)];
}

std::string toString(const ParameterValue& value) {
    return std::visit(
        [](const auto& v) -> std::string {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>) {
                return v ? "true" : "false";
            } else if constexpr (std::is_same_v<T, std::string>) {
                return v;
            } else {
                std::ostringstream out;
                out << v;
                return out.str();
            }
        },
        value);
}

ParameterSet::ParameterSet() {
    for (const auto& spec : parameterTable()) values_.push_back(spec.defaultValue);
}

const ParameterValue& ParameterSet::get(const std::string& key) const {
    return values_[indexOf(key)];
}

bool ParameterSet::getBool(const std::string& key) const {
    return std::get<bool>(get(key));
}
int ParameterSet::getInt(const std::string& key) const {
    return std::get<int>(get(key));
}
double ParameterSet::getDouble(const std::string& key) const {
    return std::get<double>(get(key));
}
std::string ParameterSet::getChoice(const std::string& key) const {
    return std::get<std::string>(get(key));
}

void ParameterSet::set(const std::string& key, const ParameterValue& value) {
    const std::size_t i = indexOf(key);
    values_[i] = checked(parameterTable()[i], value);
}

std::string ParameterSet::toJson() const {
    nlohmann::json params = nlohmann::json::object();
    const auto& table = parameterTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
        std::visit([&](const auto& v) { params[table[i].key] = v; }, values_[i]);
    }
    return nlohmann::json{{"schema", kSchemaVersion}, {"parameters", params}}.dump(2);
}

ParameterSet ParameterSet::fromJson(const std::string& text) {
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw ParameterError(std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object() || !root.contains("parameters") || !root["parameters"].is_object()) {
        throw ParameterError("expected an object with a \"parameters\" object");
    }
    if (root.value("schema", 0) != kSchemaVersion) {
        throw ParameterError("unsupported schema version " +
                             root.value("schema", nlohmann::json()).dump() + " (this build reads " +
                             std::to_string(kSchemaVersion) + ")");
    }
    ParameterSet result;
    std::string problems;
    for (const auto& [key, value] : root["parameters"].items()) {
        try {
            result.set(key, fromJsonValue(value));
        } catch (const ParameterError& e) {
            problems += std::string(problems.empty() ? "" : "; ") + e.what();
        }
    }
    if (!problems.empty()) throw ParameterError(problems);
    return result;
}

ParameterSet ParameterSet::load(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ParameterError(path + ": cannot open the file");
    std::stringstream buffer;
    buffer << in.rdbuf();
    try {
        return fromJson(buffer.str());
    } catch (const ParameterError& e) {
        throw ParameterError(path + ": " + e.what());
    }
}

void ParameterSet::save(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << toJson() << '\n';
        if (!out) throw ParameterError(path + ": cannot write the file");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw ParameterError(path + ": cannot replace the file");
    }
}

}  // namespace lasergrasp::core
