#include "sim/SceneLoader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "common/JsonInput.h"
#include "common/JsonMessage.h"
#include "common/MeshLoader.h"
#include "common/WholeFile.h"
#include "sim/ProceduralMeshes.h"

namespace lasergrasp::core {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kDegToRad = M_PI / 180.0;

/// An object's pose: standing at position, turned by yaw about z after pitch about y and roll
/// about x.
Eigen::Isometry3d objectPose(const Eigen::Vector3d& position, double yawDeg, double pitchDeg,
                             double rollDeg) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(position);
    pose.rotate(Eigen::AngleAxisd(yawDeg * kDegToRad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitchDeg * kDegToRad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rollDeg * kDegToRad, Eigen::Vector3d::UnitX()));
    return pose;
}

/// The arm base at position, turned by yaw about z. The demo's mount, on the wheelchair's side
/// 12 cm right of the camera, 5 cm short of the table's near edge and level with its top, facing
/// the table (base x along world y): from there the Jaco reaches every demo object top-down and
/// from the side (GraspPlannerTest checks it with IK).
Eigen::Isometry3d armBasePose(const Eigen::Vector3d& position, double yawDeg) {
    return objectPose(position, yawDeg, 0.0, 0.0);
}

/// The procedural mesh of each kind, built once and shared by every scene that uses it.
std::shared_ptr<const Mesh> proceduralMesh(ObjectKind kind) {
    static const auto meshes = [] {
        std::array<std::shared_ptr<const Mesh>, kAllObjectKinds.size()> all;
        for (const ObjectKind k : kAllObjectKinds) {
            all[static_cast<size_t>(k)] = std::make_shared<const Mesh>(makeObjectMesh(k));
        }
        return all;
    }();
    return meshes[static_cast<size_t>(kind)];
}

/// An object of the kind with its procedural mesh and default look.
SceneObject makeObject(int id, ObjectKind kind, const Eigen::Isometry3d& worldFromObject) {
    SceneObject object;
    object.id = id;
    object.name = kindName(kind);
    object.kind = kind;
    object.meshSource = "procedural";
    object.mesh = proceduralMesh(kind);
    object.worldFromObject = worldFromObject;
    object.material = defaultMaterial(kind);
    return object;
}

/// Everything of the demo but its objects: the defaults of a scene file.
Scene demoWorld() {
    Scene scene;
    scene.name = "demo";
    // The wheelchair camera: 0.5 m above the table top, 0.15 m behind its near edge (y = -0.4).
    scene.worldFromCamera = cameraLookAt({0.0, -0.55, 0.50}, {0.0, 0.0, 0.0});
    scene.laserOriginWorld = {0.20, -0.50, 0.30};  // the user's hand, right of and below it
    scene.worldFromArmBase = armBasePose({0.12, -0.45, 0.0}, 90.0);
    scene.lights = {Light{{0.35, -0.45, 1.30}, 0.75f}, Light{{-0.55, 0.35, 1.20}, 0.40f}};
    scene.ambient = 0.25f;
    return scene;
}

// ---------------------------------------------------------------------------------------------
// JSON reading with messages that name the file and the field.

std::string formatNumber(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

/// One JSON value and where it is in the file ("objects[2].class"), for error messages.
class Field {
public:
    Field(const json& value, std::string where, const std::string& file)
        : value_(value), where_(std::move(where)), file_(file) {}

    /// Throws "<file>: <where> <problem>".
    [[noreturn]] void fail(const std::string& problem) const { raise(" " + problem); }

    /// Throws "<file>: <where>: <cause>", for an error from elsewhere (a mesh file).
    [[noreturn]] void failBecause(const std::string& cause) const { raise(": " + cause); }

    /// The JSON value itself.
    const json& value() const { return value_; }

    /// The member key, or nullopt when it is absent.
    std::optional<Field> find(const std::string& key) const {
        requireObject();
        const auto it = value_.find(key);
        if (it == value_.end()) return std::nullopt;
        return Field(*it, where_.empty() ? key : where_ + "." + key, file_);
    }

    /// The member key, which must be present.
    Field at(const std::string& key) const {
        if (auto f = find(key)) return *f;
        Field(value_, where_.empty() ? key : where_ + "." + key, file_).fail("is missing");
    }

    /// Rejects members not in known, listing the known ones.
    void allowOnly(std::initializer_list<std::string_view> known) const {
        requireObject();
        for (const auto& item : value_.items()) {
            if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
            std::string list;
            for (const auto k : known) list += (list.empty() ? "" : ", ") + std::string(k);
            fail("has an unknown field '" + item.key() + "' (known fields: " + list + ")");
        }
    }

    /// The elements of an array.
    std::vector<Field> elements() const {
        if (!value_.is_array()) fail("must be an array, got " + std::string(value_.type_name()));
        std::vector<Field> out;
        for (size_t i = 0; i < value_.size(); ++i) {
            out.emplace_back(value_[i], where_ + "[" + std::to_string(i) + "]", file_);
        }
        return out;
    }

    /// A number in [lo, hi].
    double number(double lo, double hi) const {
        if (!value_.is_number()) fail("must be a number, got " + std::string(value_.type_name()));
        const double v = value_.get<double>();
        if (!(v >= lo && v <= hi)) {
            fail(formatNumber(v) + " is out of range [" + formatNumber(lo) + ", " +
                 formatNumber(hi) + "]");
        }
        return v;
    }

    /// The member key as a number in [lo, hi], or fallback when it is absent.
    double numberOr(const std::string& key, double fallback, double lo, double hi) const {
        const auto f = find(key);
        return f ? f->number(lo, hi) : fallback;
    }

    /// A string.
    std::string string() const {
        if (!value_.is_string()) fail("must be a string, got " + std::string(value_.type_name()));
        return value_.get<std::string>();
    }

    /// true or false.
    bool boolean() const {
        if (!value_.is_boolean())
            fail("must be true or false, got " + std::string(value_.type_name()));
        return value_.get<bool>();
    }

    /// An array of 3 numbers, each in [lo, hi].
    Eigen::Vector3d vec3(double lo, double hi) const {
        if (!value_.is_array() || value_.size() != 3) fail("must be an array of 3 numbers");
        Eigen::Vector3d v;
        const auto items = elements();
        for (int k = 0; k < 3; ++k) v[k] = items[k].number(lo, hi);
        return v;
    }

private:
    [[noreturn]] void raise(const std::string& text) const {
        throw SceneError(file_ + ": " + (where_.empty() ? "the top level" : where_) + text);
    }

    void requireObject() const {
        if (!value_.is_object())
            fail("must be a JSON object, got " + std::string(value_.type_name()));
    }

    const json& value_;
    std::string where_;
    const std::string& file_;
};

constexpr double kMaxCoordinate = 100.0;  // metres: anything larger is a unit mistake

Eigen::Vector3d readPoint(const Field& f) {
    return f.vec3(-kMaxCoordinate, kMaxCoordinate);
}

Eigen::Vector3f readColor(const Field& f) {
    return f.vec3(0.0, 1.0).cast<float>();
}

/// Overrides the parts of a material the field sets.
void readMaterial(const Field& f, Material& material) {
    if (auto c = f.find("color")) material.albedoRgb = readColor(*c);
    if (auto g = f.find("glossiness"))
        material.glossiness = static_cast<float>(g->number(0.0, 1.0));
    if (auto s = f.find("shininess"))
        material.shininess = static_cast<float>(s->number(1.0, 10000.0));
}

void readTable(const Field& f, Table& table) {
    f.allowOnly({"width", "depth", "thickness", "color", "glossiness", "shininess"});
    if (auto w = f.find("width")) table.width = w->number(0.1, 10.0);
    if (auto d = f.find("depth")) table.depth = d->number(0.1, 10.0);
    if (auto t = f.find("thickness")) table.thickness = t->number(0.001, 1.0);
    readMaterial(f, table.material);
}

void readCamera(const Field& f, Scene& scene) {
    f.allowOnly({"position", "look_at"});
    const Eigen::Vector3d position = readPoint(f.at("position"));
    const Eigen::Vector3d target = readPoint(f.at("look_at"));
    if ((target - position).norm() < 1e-6) f.fail("position and look_at must differ");
    scene.worldFromCamera = cameraLookAt(position, target);
}

void readArmBase(const Field& f, Scene& scene) {
    f.allowOnly({"position", "yaw_deg"});
    scene.worldFromArmBase =
        armBasePose(readPoint(f.at("position")), f.numberOr("yaw_deg", 0.0, -360.0, 360.0));
}

std::vector<Light> readLights(const Field& f) {
    std::vector<Light> lights;
    for (const Field& l : f.elements()) {
        l.allowOnly({"position", "intensity"});
        Light light;
        light.positionWorld = readPoint(l.at("position"));
        if (auto i = l.find("intensity"))
            light.intensity = static_cast<float>(i->number(0.0, 10.0));
        lights.push_back(light);
    }
    return lights;
}

ObjectKind readKind(const Field& f) {
    const std::string name = f.string();
    if (const auto kind = kindFromName(name)) return *kind;
    std::string list;
    for (const ObjectKind k : kAllObjectKinds) list += (list.empty() ? "" : ", ") + kindName(k);
    f.fail("'" + name + "' is not one of " + list);
}

/// The object's mesh: procedural (shared) or loaded from a file, scaled, turned Z-up and stood
/// on the table as the object asks.
std::shared_ptr<const Mesh> readMesh(const Field& object, ObjectKind kind, const fs::path& folder,
                                     std::string& source) {
    const std::optional<Field> meshField = object.find("mesh");
    source = meshField ? meshField->string() : "procedural";
    const double scale = object.numberOr("scale", 1.0, 1e-6, 1000.0);
    std::string up = "z";
    if (auto u = object.find("up")) {
        up = u->string();
        if (up != "z" && up != "y") u->fail("'" + up + "' must be \"z\" or \"y\"");
    }
    const bool rest = object.find("rest_on_table") ? object.at("rest_on_table").boolean() : true;

    Mesh mesh;
    if (source == "procedural") {
        if (scale == 1.0 && up == "z") return proceduralMesh(kind);  // already on the table
        mesh = *proceduralMesh(kind);
        for (auto& v : mesh.vertices) v *= static_cast<float>(scale);
    } else {
        const fs::path file = fs::path(source).is_absolute() ? fs::path(source) : folder / source;
        source = file.lexically_normal().string();
        try {
            mesh = loadMeshFile(source, scale);
        } catch (const SceneError& e) {
            meshField->failBecause(e.what());
        }
    }
    if (up == "y") rotateYUpToZUp(mesh);
    if (rest) restOnTable(mesh);
    return std::make_shared<const Mesh>(std::move(mesh));
}

SceneObject readObject(const Field& f, int id, const fs::path& folder) {
    f.allowOnly({"name", "class", "mesh", "scale", "up", "rest_on_table", "position", "yaw_deg",
                 "pitch_deg", "roll_deg", "color", "glossiness", "shininess"});
    const ObjectKind kind = readKind(f.at("class"));
    const auto angle = [&](const char* key) { return f.numberOr(key, 0.0, -360.0, 360.0); };
    SceneObject object = makeObject(id, kind,
                                    objectPose(readPoint(f.at("position")), angle("yaw_deg"),
                                               angle("pitch_deg"), angle("roll_deg")));
    if (auto n = f.find("name")) object.name = n->string();
    object.mesh = readMesh(f, kind, folder, object.meshSource);
    readMaterial(f, object.material);
    return object;
}

Scene readScene(const Field& root, const std::string& path) {
    root.allowOnly({"schema", "name", "description", "table", "camera", "arm_base", "laser_origin",
                    "ambient", "lights", "objects"});
    if (!root.find("schema"))
        throw SceneError(path + ": schema is missing (this version reads schema 1)");
    const Field schema = root.at("schema");
    if (!schema.value().is_number_integer() || schema.value().get<long>() != 1) {
        schema.fail(jsonValueForMessage(schema.value()) +
                    " is not supported (this version reads schema 1)");
    }
    Scene scene = demoWorld();
    scene.name = fs::path(path).stem().string();
    if (auto n = root.find("name")) scene.name = n->string();
    if (auto d = root.find("description")) d->string();  // free text: only checked to be text
    if (auto t = root.find("table")) readTable(*t, scene.table);
    if (auto c = root.find("camera")) readCamera(*c, scene);
    if (auto b = root.find("arm_base")) readArmBase(*b, scene);
    if (auto l = root.find("laser_origin")) scene.laserOriginWorld = readPoint(*l);
    if (auto a = root.find("ambient")) scene.ambient = static_cast<float>(a->number(0.0, 1.0));
    if (auto l = root.find("lights")) scene.lights = readLights(*l);
    const fs::path folder = fs::path(path).parent_path();
    int id = 1;
    for (const Field& o : root.at("objects").elements()) {
        scene.objects.push_back(readObject(o, id++, folder));
    }
    return scene;
}

}  // namespace

Eigen::Isometry3d cameraLookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
    const Eigen::Vector3d forward = target - position;
    if (!forward.allFinite() || forward.norm() < 1e-9) {
        throw SceneError("camera: position and look_at must be distinct finite points");
    }
    const Eigen::Vector3d z = forward.normalized();
    // Image-down follows world -z, so the camera's right is forward x up; looking straight down
    // that is undefined and world +y becomes image-up instead.
    Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
    if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
    x.normalize();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = x;
    pose.linear().col(1) = y;
    pose.linear().col(2) = z;
    pose.translation() = position;
    return pose;
}

const SceneObject& objectOfKind(const Scene& scene, ObjectKind kind) {
    for (const auto& object : scene.objects) {
        if (object.kind == kind) return object;
    }
    throw SceneError("the scene '" + scene.name + "' has no " + kindName(kind));
}

Scene demoScene() {
    struct Placement {
        ObjectKind kind;
        double x, y, yawDeg;
    };
    // Tall objects at the back so that they hide nothing; flat ones at the front.
    const Placement placements[] = {
        {ObjectKind::Cup, -0.20, 0.12, 30.0},     {ObjectKind::Toy, -0.06, 0.12, -20.0},
        {ObjectKind::Orange, 0.06, 0.12, 0.0},    {ObjectKind::Ball, 0.18, 0.12, 0.0},
        {ObjectKind::Banana, -0.12, -0.02, 10.0}, {ObjectKind::Mouse, 0.12, -0.01, 15.0},
        {ObjectKind::Fork, -0.12, -0.16, -8.0},   {ObjectKind::Spoon, 0.12, -0.16, 12.0},
    };
    Scene scene = demoWorld();
    int id = 1;
    for (const Placement& p : placements) {
        scene.objects.push_back(
            makeObject(id++, p.kind, objectPose({p.x, p.y, 0.0}, p.yawDeg, 0, 0)));
    }
    return scene;
}

Scene randomTabletopScene(std::uint64_t seed) {
    // Rejection sampling of footprints (circles around each mesh's box in the table plane) in the
    // part of the table the camera sees well, tall objects not required at the back: occlusions
    // are part of the test.
    cv::RNG rng(seed * 2654435761ULL + 11);
    std::vector<ObjectKind> kinds(kAllObjectKinds.begin(), kAllObjectKinds.end());
    for (std::size_t i = kinds.size() - 1; i > 0; --i) {
        std::swap(kinds[i], kinds[std::size_t(rng.uniform(0, int(i) + 1))]);
    }
    kinds.resize(std::size_t(rng.uniform(4, int(kinds.size()) + 1)));
    struct Footprint {
        Eigen::Vector2d centre;
        double radius;
    };
    std::vector<Footprint> placed;
    Scene scene = demoWorld();
    scene.name = "random-" + std::to_string(seed);
    int id = 1;
    for (const ObjectKind kind : kinds) {
        const auto mesh = proceduralMesh(kind);
        const Eigen::Vector3f lo = mesh->minCorner(), hi = mesh->maxCorner();
        // The mesh origin is not its box centre (a fork's is at its handle end).
        const Eigen::Vector2d boxCentre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
        const double radius = 0.5 * Eigen::Vector2d(hi.x() - lo.x(), hi.y() - lo.y()).norm();
        for (int attempt = 0; attempt < 200; ++attempt) {
            const double yaw = rng.uniform(-180.0, 180.0);
            const Eigen::Vector2d centre(rng.uniform(-0.26, 0.26), rng.uniform(-0.20, 0.16));
            const bool free = std::all_of(placed.begin(), placed.end(), [&](const Footprint& f) {
                return (f.centre - centre).norm() > f.radius + radius + 0.02;
            });
            if (!free) continue;
            placed.push_back({centre, radius});
            const Eigen::Rotation2Dd turn(yaw * kDegToRad);
            const Eigen::Vector2d origin = centre - turn * boxCentre;
            scene.objects.push_back(
                makeObject(id++, kind, objectPose({origin.x(), origin.y(), 0.0}, yaw, 0, 0)));
            break;
        }
    }
    return scene;
}

Scene loadScene(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw SceneError(path + ": file not found");
    if (fs::is_directory(path, ec)) throw SceneError(path + ": is a directory, not a scene file");
    std::string text;
    try {
        text = readWholeFile(path);
    } catch (const WholeFileError& e) {
        throw SceneError(path + ": file cannot be read (" + e.what() + ")");
    }
    if (text.empty()) throw SceneError(path + ": file is empty");
    json root;
    try {
        root = parseJsonWithin<json>(text);
    } catch (const JsonInputError& e) {  // a syntax error, a number overflow (1e400), too deep
        // Keep nlohmann's "at line L, column C: ..." and drop its "[json.exception...]" prefix.
        const std::string what = e.what();
        const auto at = what.find(" at line ");
        throw SceneError(path + ": invalid JSON" +
                         (at == std::string::npos ? ": " + what : what.substr(at)));
    }
    return readScene(Field(root, "", path), path);
}

SceneLoadResult loadSceneOrDemo(const std::string& pathOrDemo) {
    if (pathOrDemo.empty() || pathOrDemo == "demo") return {demoScene(), {}};
    std::string reason;
    try {
        return {loadScene(pathOrDemo), {}};
    } catch (const std::exception& e) {
        reason = e.what();
    } catch (...) {
        reason = "unknown error";
    }
    // Messages start with the file name, which the warning already names.
    if (reason.rfind(pathOrDemo + ": ", 0) == 0) reason.erase(0, pathOrDemo.size() + 2);
    return {demoScene(), "could not load " + pathOrDemo + ": " + reason + "; using the demo scene"};
}

}  // namespace lasergrasp::core
