#include "arm/ArmGeometry.h"

#include "common/MeshLoader.h"
#include "common/Paths.h"
#include "common/SceneError.h"
#include "params/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

namespace lasergrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The j2n6s300's joint origins (xyz, then roll-pitch-yaw), from kinova-ros's
// kinova_description/urdf/j2n6s300.xacro (joint_N_origin_xyz / _rpy). ArmGeometryTest checks
// every number against the xacro when ../shared/data is present.
struct JointOrigin {
    Eigen::Vector3d xyz;
    Eigen::Vector3d rpy;
};

// The xacro rounds the two wrist segments (0.03703, 0.06414 m); they are Kinova's D4 = D5 =
// 0.0741 m turned by 30 deg (the 60 deg wrist). The exact values make the hand frame coincide
// with JacoKinematics's DH chain, which uses D4 and D5 (the xacro's rounding is 0.08 mm).
constexpr double kWristSegmentM = 0.0741;
const double kWristAcross = kWristSegmentM * std::sin(kPi / 6.0);  // xacro: 0.03703
const double kWristAlong = kWristSegmentM * std::cos(kPi / 6.0);   // xacro: 0.06414

const std::array<JointOrigin, 6> kArmJointOrigins = {{
    {{0.0, 0.0, 0.15675}, {0.0, kPi, 0.0}},
    {{0.0, 0.0016, -0.11875}, {-kPi / 2, 0.0, kPi}},
    {{0.0, -0.410, 0.0}, {0.0, kPi, 0.0}},
    {{0.0, 0.2073, -0.0114}, {-kPi / 2, 0.0, kPi}},
    {{0.0, -kWristAcross, -kWristAlong}, {kPi / 3, 0.0, kPi}},
    {{0.0, -kWristAcross, -kWristAlong}, {kPi / 3, 0.0, kPi}},
}};
const JointOrigin kEndEffectorOrigin = {{0.0, 0.0, -0.1600}, {kPi, 0.0, kPi / 2}};

// Finger joints on the hand (kinova_finger_set.xacro, macro kinova_3fingers; our finger k is the
// xacro's finger k + 1), the distal joint on the proximal link and the proximal joint's upper
// limit (kinova_common.xacro, macro kinova_finger).
const std::array<JointOrigin, 3> kFingerOrigins = {{
    {{0.00279, 0.03126, -0.11467}, {-1.7047873384941834, 0.6476144647144773, 1.67317415161155}},
    {{0.02226, -0.02707, -0.11482}, {-1.570796327, 0.649262481663582, -1.38614049188413}},
    {{-0.02226, -0.02707, -0.11482}, {-1.570796327, 0.649262481663582, -1.75545216211587}},
}};
const Eigen::Vector3d kDistalOrigin(0.044, -0.003, 0.0);
constexpr double kFingerUpperLimitRad = 1.51;
// The distal phalanges are passive (spring-loaded, no motor of their own: the hand reports three
// finger positions), so the model keeps them straight, at the lower limit of their 0-2 rad joint.
constexpr double kDistalAngleRad = 0.0;

// Axis-aligned bounds (m, link frame) of kinova-ros's meshes, measured from the STL files
// (ArmGeometryTest compares them with the files): the proxies and generated shapes come from
// them, so collisions do not depend on whether the meshes are present.
struct Bounds {
    Eigen::Vector3d lo;
    Eigen::Vector3d hi;
};
const Bounds kBaseBounds = {{-0.0413, -0.0413, 0.0}, {0.0413, 0.0413, 0.1568}};
const Bounds kShoulderBounds = {{-0.0413, -0.0413, -0.1599}, {0.0413, 0.0413, 0.0}};
const Bounds kArmBounds = {{-0.0413, -0.4512, -0.0430}, {0.0413, 0.0413, 0.0}};
const Bounds kForearmBounds = {{-0.0413, -0.0413, -0.0430}, {0.0413, 0.2072, 0.0200}};
const Bounds kWristBounds = {{-0.0315, -0.0527, -0.0914}, {0.0315, 0.0315, 0.0}};
const Bounds kProximalBounds = {{-0.0073, -0.0213, -0.0115}, {0.0506, 0.0052, 0.0115}};
const Bounds kDistalBounds = {{-0.0095, -0.0146, -0.0113}, {0.0437, 0.0055, 0.0113}};

// The hand (hand_3finger.STL, z from 0 at the wrist to -0.121 m at the palm) narrows from a
// 9.3 x 10.5 cm body to a 6 x 7 cm palm: one capsule along z for the body and two across the
// palm face, measured from slices of the mesh (one capsule would bulge 2 cm past the palm).
const std::vector<Capsule> kHandProxies = {
    {{0.0, 0.0, -0.020}, {0.0, 0.0, -0.070}, 0.050},
    {{-0.025, 0.018, -0.100}, {0.025, 0.018, -0.100}, 0.021},
    {{-0.025, -0.018, -0.100}, {0.025, -0.018, -0.100}, 0.021},
};

// The pads: the inner (+y) face of each finger mesh along its length, measured from the STL
// files (the distal face slopes from y = 5.5 mm at its joint to -2.5 mm on the rounded tip,
// which a pinch of a thin object touches).
FingerPad padAlong(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double halfWidth) {
    FingerPad pad;
    pad.centre = 0.5 * (from + to);
    pad.halfLength = 0.5 * (to - from);
    pad.halfWidth = Eigen::Vector3d(0.0, 0.0, halfWidth);
    pad.normal = Eigen::Vector3d(-(to - from).y(), (to - from).x(), 0.0).normalized();
    return pad;
}
const FingerPad kProximalPad = padAlong({0.004, 0.0035, 0.0}, {0.044, 0.0015, 0.0}, 0.009);
const FingerPad kDistalPad = padAlong({0.002, 0.0055, 0.0}, {0.042, -0.0025, 0.0}, 0.009);

/// The capsule along the longest side of a box, as wide as its wider cross-section side. A
/// round arm link ends in flat joint faces, whose rims only a capsule spanning the whole length
/// covers (`wholeLength`); a finger's capsule stops a radius short, so that its cap ends where
/// the rounded fingertip does.
Capsule capsuleOf(const Bounds& bounds, bool wholeLength) {
    const Eigen::Vector3d size = bounds.hi - bounds.lo;
    int axis = 0;
    size.maxCoeff(&axis);
    Eigen::Vector3d cross = size;
    cross[axis] = 0.0;
    const double radius = 0.5 * cross.maxCoeff();
    const Eigen::Vector3d centre = 0.5 * (bounds.lo + bounds.hi);
    const double half = wholeLength ? 0.5 * size[axis] : std::max(0.0, 0.5 * size[axis] - radius);
    Capsule capsule;
    capsule.a = centre;
    capsule.b = centre;
    capsule.a[axis] -= half;
    capsule.b[axis] += half;
    capsule.radius = radius;
    return capsule;
}

Eigen::Isometry3d originTransform(const JointOrigin& origin) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = origin.xyz;
    // URDF's rpy: fixed-axis roll about x, then pitch about y, then yaw about z.
    t.linear() = (Eigen::AngleAxisd(origin.rpy.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(origin.rpy.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(origin.rpy.x(), Eigen::Vector3d::UnitX()))
                     .matrix();
    return t;
}

Eigen::Isometry3d aboutZ(double angle) {
    return Eigen::Isometry3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
}

int index(ArmLink link) {
    return static_cast<int>(link);
}

/// Fills the finger links of `poses` for a hand link at `hand`.
void placeFingers(const Eigen::Isometry3d& hand, const FingerClosure& fingers,
                  ArmLinkPoses& poses) {
    for (int f = 0; f < 3; ++f) {
        const Eigen::Isometry3d proximal =
            hand * originTransform(kFingerOrigins[f]) * aboutZ(fingerJointAngle(fingers.value[f]));
        poses.baseFromLink[index(proximalLink(f))] = proximal;
        poses.baseFromLink[index(distalLink(f))] =
            proximal * Eigen::Translation3d(kDistalOrigin) * aboutZ(kDistalAngleRad);
    }
}

/// A closed capsule surface: a circle swept along the segment with hemispherical caps.
void appendCapsule(const Capsule& capsule, Mesh& mesh) {
    constexpr int kAround = 16;
    constexpr int kCapRings = 4;
    Eigen::Vector3d axis = capsule.b - capsule.a;
    const double length = axis.norm();
    axis = length > 0.0 ? Eigen::Vector3d(axis / length) : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d u = axis.unitOrthogonal();
    const Eigen::Vector3d v = axis.cross(u);
    // Rings from the pole below a to the pole beyond b: (height along the axis, ring radius).
    std::vector<std::pair<double, double>> rings;
    for (int i = 0; i <= kCapRings; ++i) {
        const double phi = 0.5 * kPi * i / kCapRings;
        rings.emplace_back(-capsule.radius * std::cos(phi), capsule.radius * std::sin(phi));
    }
    for (int i = 0; i <= kCapRings; ++i) {
        const double phi = 0.5 * kPi * i / kCapRings;
        rings.emplace_back(length + capsule.radius * std::sin(phi), capsule.radius * std::cos(phi));
    }
    const int first = static_cast<int>(mesh.vertices.size());
    for (const auto& [height, radius] : rings) {
        for (int k = 0; k < kAround; ++k) {
            const double a = 2.0 * kPi * k / kAround;
            const Eigen::Vector3d p =
                capsule.a + height * axis + radius * (std::cos(a) * u + std::sin(a) * v);
            mesh.vertices.push_back(p.cast<float>());
        }
    }
    const int ringCount = static_cast<int>(rings.size());
    for (int r = 0; r + 1 < ringCount; ++r) {
        for (int k = 0; k < kAround; ++k) {
            const int k1 = (k + 1) % kAround;
            const int p00 = first + r * kAround + k, p01 = first + r * kAround + k1;
            const int p10 = p00 + kAround, p11 = p01 + kAround;
            mesh.triangles.emplace_back(p00, p01, p11);
            mesh.triangles.emplace_back(p00, p11, p10);
        }
    }
}

/// The mesh files of a link (the link's own and the joint ring the xacro adds to it).
std::vector<std::string> meshFiles(ArmLink link) {
    switch (link) {
        case ArmLink::Base:
            return {"base.STL"};
        case ArmLink::Shoulder:
            return {"shoulder.STL", "ring_big.STL"};
        case ArmLink::Arm:
            return {"arm.STL", "ring_big.STL"};
        case ArmLink::Forearm:
            return {"forearm.STL", "ring_big.STL"};
        case ArmLink::Wrist1:
        case ArmLink::Wrist2:
            return {"wrist.STL", "ring_small.STL"};
        case ArmLink::Hand:
            return {"hand_3finger.STL", "ring_small.STL"};
        case ArmLink::Proximal0:
        case ArmLink::Proximal1:
        case ArmLink::Proximal2:
            return {"finger_proximal.STL"};
        case ArmLink::Distal0:
        case ArmLink::Distal1:
        case ArmLink::Distal2:
            return {"finger_distal.STL"};
    }
    return {};
}

bool isProximal(ArmLink link) {
    return link == ArmLink::Proximal0 || link == ArmLink::Proximal1 || link == ArmLink::Proximal2;
}

bool isDistal(ArmLink link) {
    return link == ArmLink::Distal0 || link == ArmLink::Distal1 || link == ArmLink::Distal2;
}

}  // namespace

const std::array<ArmLink, kArmLinkCount>& allArmLinks() {
    static const std::array<ArmLink, kArmLinkCount> links = {
        ArmLink::Base,      ArmLink::Shoulder,  ArmLink::Arm,     ArmLink::Forearm,
        ArmLink::Wrist1,    ArmLink::Wrist2,    ArmLink::Hand,    ArmLink::Proximal0,
        ArmLink::Proximal1, ArmLink::Proximal2, ArmLink::Distal0, ArmLink::Distal1,
        ArmLink::Distal2};
    return links;
}

const char* armLinkName(ArmLink link) {
    static const char* const names[kArmLinkCount] = {"base",
                                                     "shoulder",
                                                     "arm",
                                                     "forearm",
                                                     "wrist 1",
                                                     "wrist 2",
                                                     "hand",
                                                     "finger 0 proximal",
                                                     "finger 1 proximal",
                                                     "finger 2 proximal",
                                                     "finger 0 distal",
                                                     "finger 1 distal",
                                                     "finger 2 distal"};
    return names[index(link)];
}

ArmLink proximalLink(int finger) {
    return static_cast<ArmLink>(index(ArmLink::Proximal0) + std::clamp(finger, 0, 2));
}

ArmLink distalLink(int finger) {
    return static_cast<ArmLink>(index(ArmLink::Distal0) + std::clamp(finger, 0, 2));
}

std::array<Eigen::Vector3d, 9> FingerPad::samplePoints() const {
    std::array<Eigen::Vector3d, 9> points;
    int i = 0;
    for (int l = -1; l <= 1; ++l) {
        for (int w = -1; w <= 1; ++w) points[i++] = centre + l * halfLength + w * halfWidth;
    }
    return points;
}

Eigen::Vector3d FingerPad::closestPoint(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - centre;
    const double l = std::clamp(d.dot(halfLength) / halfLength.squaredNorm(), -1.0, 1.0);
    const double w = std::clamp(d.dot(halfWidth) / halfWidth.squaredNorm(), -1.0, 1.0);
    return centre + l * halfLength + w * halfWidth;
}

double fingerJointAngle(double closure) {
    if (!std::isfinite(closure)) return 0.0;
    return std::clamp(closure, 0.0, 1.0) * kFingerUpperLimitRad;
}

ArmLinkPoses armLinkPoses(const ArmState& state) {
    ArmLinkPoses poses;
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    poses.baseFromLink[index(ArmLink::Base)] = frame;
    for (int j = 0; j < 6; ++j) {
        frame = frame * originTransform(kArmJointOrigins[j]) * aboutZ(state.joints.q[j]);
        poses.baseFromLink[index(ArmLink::Base) + 1 + j] = frame;
    }
    poses.baseFromEndEffector = frame * originTransform(kEndEffectorOrigin);
    placeFingers(frame, state.fingers, poses);
    return poses;
}

ArmLinkPoses handLinkPoses(const Eigen::Isometry3d& frameFromEndEffector,
                           const FingerClosure& fingers) {
    ArmLinkPoses poses;
    poses.baseFromLink.fill(Eigen::Isometry3d::Identity());
    poses.baseFromEndEffector = frameFromEndEffector;
    const Eigen::Isometry3d hand =
        frameFromEndEffector * originTransform(kEndEffectorOrigin).inverse();
    poses.baseFromLink[index(ArmLink::Hand)] = hand;
    placeFingers(hand, fingers, poses);
    return poses;
}

const std::vector<Capsule>& linkProxies(ArmLink link) {
    static const std::array<std::vector<Capsule>, kArmLinkCount> proxies = [] {
        std::array<std::vector<Capsule>, kArmLinkCount> p;
        p[index(ArmLink::Base)] = {capsuleOf(kBaseBounds, true)};
        p[index(ArmLink::Shoulder)] = {capsuleOf(kShoulderBounds, true)};
        p[index(ArmLink::Arm)] = {capsuleOf(kArmBounds, true)};
        p[index(ArmLink::Forearm)] = {capsuleOf(kForearmBounds, true)};
        p[index(ArmLink::Wrist1)] = {capsuleOf(kWristBounds, true)};
        p[index(ArmLink::Wrist2)] = {capsuleOf(kWristBounds, true)};
        p[index(ArmLink::Hand)] = kHandProxies;
        for (int f = 0; f < 3; ++f) {
            p[index(proximalLink(f))] = {capsuleOf(kProximalBounds, false)};
            p[index(distalLink(f))] = {capsuleOf(kDistalBounds, false)};
        }
        return p;
    }();
    return proxies[index(link)];
}

std::optional<FingerPad> fingerPad(ArmLink link) {
    if (isProximal(link)) return kProximalPad;
    if (isDistal(link)) return kDistalPad;
    return std::nullopt;
}

ArmGeometry ArmGeometry::generated(const std::string& why) {
    ArmGeometry geometry;
    for (ArmLink link : allArmLinks()) {
        auto mesh = std::make_shared<Mesh>();
        for (const Capsule& capsule : linkProxies(link)) appendCapsule(capsule, *mesh);
        mesh->computeNormals();
        geometry.meshes_[index(link)] = std::move(mesh);
    }
    geometry.status_ = why + "; drawing generated link shapes";
    return geometry;
}

std::string ArmGeometry::defaultMeshDir() {
    return (std::filesystem::path(sharedDataRoot(repositoryRoot())) / "jaco" / "kinova-ros" /
            "meshes")
        .lexically_normal()
        .string();
}

ArmGeometry ArmGeometry::load(const std::string& meshDir) {
    const std::string dir = meshDir.empty() ? defaultMeshDir() : meshDir;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
        return generated("no arm meshes: " + dir + " is not a folder");
    }
    ArmGeometry geometry;
    std::map<std::string, std::shared_ptr<const Mesh>> files;
    std::map<std::vector<std::string>, std::shared_ptr<const Mesh>> merges;
    try {
        for (ArmLink link : allArmLinks()) {
            std::vector<std::string> names = meshFiles(link);
            for (const std::string& name : names) {
                if (!files.count(name)) {
                    files[name] = std::make_shared<const Mesh>(
                        loadMeshFile((std::filesystem::path(dir) / name).string()));
                }
            }
            if (names.size() == 1) {
                geometry.meshes_[index(link)] = files[names.front()];
                continue;
            }
            if (merges.count(names)) {
                geometry.meshes_[index(link)] = merges[names];
                continue;
            }
            auto merged = std::make_shared<Mesh>();
            for (const std::string& name : names) {
                const Mesh& part = *files[name];
                const int offset = static_cast<int>(merged->vertices.size());
                merged->vertices.insert(merged->vertices.end(), part.vertices.begin(),
                                        part.vertices.end());
                merged->normals.insert(merged->normals.end(), part.normals.begin(),
                                       part.normals.end());
                for (const Eigen::Vector3i& t : part.triangles) {
                    merged->triangles.push_back(t + Eigen::Vector3i::Constant(offset));
                }
            }
            merges[names] = merged;
            geometry.meshes_[index(link)] = std::move(merged);
        }
    } catch (const SceneError& e) {
        return generated(std::string("arm meshes unreadable: ") + e.what());
    }
    geometry.meshesLoaded_ = true;
    // The folder's own name only: the same message on every machine (screenshots show the log).
    std::filesystem::path folder = std::filesystem::path(dir).lexically_normal();
    if (folder.filename().empty()) folder = folder.parent_path();
    geometry.status_ = "loaded " + std::to_string(files.size()) + " kinova-ros meshes from " +
                       folder.filename().string() + "/";
    return geometry;
}

ArmGeometry ArmGeometry::fromParameters(const ParameterSet& params) {
    return load(params.get(param::arm_mesh_dir));
}

}  // namespace lasergrasp::core
