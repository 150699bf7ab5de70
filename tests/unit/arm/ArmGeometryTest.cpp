#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "arm/ArmGeometry.h"
#include "arm/JacoKinematics.h"
#include "eval/ArmBenchmark.h"
#include "grasp/MeshProximity.h"
#include "params/ParameterTable.h"
#include "support/TestData.h"
#include "support/Xacro.h"

using namespace lasergrasp::core;
using lasergrasp::test::urdfOrigin;

namespace {

const std::string kMeshDir = "jaco/kinova-ros/meshes";
const std::string kArmXacro = "jaco/kinova-ros/urdf/j2n6s300.xacro";
const std::string kFingerXacro = "jaco/kinova-ros/urdf/kinova_finger_set.xacro";
const std::string kCommonXacro = "jaco/kinova-ros/urdf/kinova_common.xacro";

double rotationDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return std::abs(Eigen::AngleAxisd(a.transpose() * b).angle());
}

ArmState stateOf(const JacoJoints& joints, double closure) {
    ArmState state;
    state.joints = joints;
    state.fingers.value.fill(closure);
    return state;
}

/// Distance from p to the capsule's surface, negative inside.
double capsuleDistance(const Capsule& c, const Eigen::Vector3d& p) {
    const Eigen::Vector3d ab = c.b - c.a;
    const double t =
        ab.squaredNorm() > 0 ? std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (c.a + t * ab)).norm() - c.radius;
}

TEST(ArmGeometry, HandEndEffectorCoincidesWithForwardKinematics) {
    JacoKinematics kinematics;
    double worstPositionM = 0.0;
    double worstRotationRad = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        const JacoJoints joints = randomJointsWithinLimits(11, trial);
        const ArmLinkPoses poses = armLinkPoses(stateOf(joints, 0.3));
        const Eigen::Isometry3d fk = kinematics.forwardKinematics(joints);
        worstPositionM = std::max(
            worstPositionM, (poses.baseFromEndEffector.translation() - fk.translation()).norm());
        worstRotationRad = std::max(
            worstRotationRad, rotationDistance(poses.baseFromEndEffector.linear(), fk.linear()));
        // The hand's own frame carries the end effector: kinova-ros's fixed 16 cm offset.
        const Eigen::Vector3d inHand =
            poses[ArmLink::Hand].inverse() * poses.baseFromEndEffector.translation();
        EXPECT_LT((inHand - Eigen::Vector3d(0, 0, -0.16)).norm(), 1e-9);
    }
    RecordProperty("worst_position_mm", std::to_string(worstPositionM * 1000.0));
    EXPECT_LT(worstPositionM, 1e-4);
    EXPECT_LT(worstRotationRad, 1e-6);
}

TEST(ArmGeometry, HandPosesFromTheEndEffectorMatchTheChain) {
    JacoKinematics kinematics;
    const JacoJoints joints = randomJointsWithinLimits(5, 3);
    ArmState state = stateOf(joints, 0.0);
    state.fingers.value = {0.2, 0.5, 0.9};
    const ArmLinkPoses chain = armLinkPoses(state);
    const ArmLinkPoses hand = handLinkPoses(kinematics.forwardKinematics(joints), state.fingers);
    for (ArmLink link : {ArmLink::Hand, ArmLink::Proximal0, ArmLink::Proximal1, ArmLink::Proximal2,
                         ArmLink::Distal0, ArmLink::Distal1, ArmLink::Distal2}) {
        EXPECT_LT((chain[link].matrix() - hand[link].matrix()).cwiseAbs().maxCoeff(), 1e-6)
            << armLinkName(link);
    }
}

/// The attribute `name` of the first element of `text` matching `element` (a regex).
std::string attribute(const std::string& text, const std::string& element,
                      const std::string& name) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(element))) return "";
    const std::string tag = m.str(0);
    std::smatch a;
    if (!std::regex_search(tag, a, std::regex(name + R"re(="([^"]*)")re"))) return "";
    return a.str(1);
}

TEST(ArmGeometry, JointOriginsAreTheXacros) {
    LASERGRASP_REQUIRE_SHARED_DATA(kArmXacro);
    LASERGRASP_REQUIRE_SHARED_DATA(kFingerXacro);
    auto property = lasergrasp::test::xacroProperties(
        lasergrasp::test::xacroText(lasergrasp::test::sharedDataPath(kArmXacro)));
    const JacoJoints joints = randomJointsWithinLimits(9, 1);
    // The chain of the xacro's joint origins, link by link, at the same joints.
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    const ArmLinkPoses poses = armLinkPoses(stateOf(joints, 0.0));
    for (int j = 0; j < 6; ++j) {
        const std::string name = "joint_" + std::to_string(j + 1);
        ASSERT_TRUE(property.count(name + "_origin_xyz")) << name;
        frame = frame * urdfOrigin(property[name + "_origin_xyz"], property[name + "_origin_rpy"]) *
                Eigen::AngleAxisd(joints.q[j], Eigen::Vector3d::UnitZ());
        const ArmLink link = allArmLinks()[1 + j];
        // The xacro rounds the wrist segments to 0.01 mm; each rounding moves the frames after it
        // by at most that much times the lever of the rotations, well below 0.1 mm.
        EXPECT_LT((frame.translation() - poses[link].translation()).norm(), 1e-4) << name;
        EXPECT_LT(rotationDistance(frame.linear(), poses[link].linear()), 1e-9) << name;
    }

    // Fingers: origins from kinova_3fingers, the distal joint and the proximal limit from
    // kinova_finger.
    const std::string fingers =
        lasergrasp::test::xacroText(lasergrasp::test::sharedDataPath(kFingerXacro));
    const std::string common =
        lasergrasp::test::xacroText(lasergrasp::test::sharedDataPath(kCommonXacro));
    const std::string macro3 = fingers.substr(fingers.find("kinova_3fingers"));
    const std::string tipXyz = attribute(common, R"(<origin xyz="[^"]*" rpy="0 0 0"/>)", "xyz");
    const double upper = std::stod(attribute(common, R"(<limit lower="0" upper="[^"]*")", "upper"));
    EXPECT_DOUBLE_EQ(upper, fingerJointAngle(1.0));
    const ArmLinkPoses closed = armLinkPoses(stateOf(joints, 1.0));
    for (int f = 0; f < 3; ++f) {
        const std::string element =
            R"(<xacro:kinova_finger [^>]*finger_number=")" + std::to_string(f + 1) + R"("[^>]*>)";
        const Eigen::Isometry3d proximal =
            closed[ArmLink::Hand] *
            urdfOrigin(attribute(macro3, element, "finger_origin_xyz"),
                       attribute(macro3, element, "finger_origin_rpy")) *
            Eigen::AngleAxisd(upper, Eigen::Vector3d::UnitZ());
        EXPECT_LT((proximal.matrix() - closed[proximalLink(f)].matrix()).cwiseAbs().maxCoeff(),
                  1e-9)
            << "finger " << f;
        const Eigen::Isometry3d distal = proximal * urdfOrigin(tipXyz, "0 0 0");
        EXPECT_LT((distal.matrix() - closed[distalLink(f)].matrix()).cwiseAbs().maxCoeff(), 1e-9)
            << "finger " << f;
    }
}

TEST(ArmGeometry, FingersCloseMonotonicallyWithinTheXacroLimits) {
    EXPECT_DOUBLE_EQ(fingerJointAngle(0.0), 0.0);
    EXPECT_DOUBLE_EQ(fingerJointAngle(1.0), 1.51);
    EXPECT_DOUBLE_EQ(fingerJointAngle(-0.5), 0.0);
    EXPECT_DOUBLE_EQ(fingerJointAngle(7.0), 1.51);
    EXPECT_DOUBLE_EQ(fingerJointAngle(std::nan("")), 0.0);

    // Each distal pad comes nearer the hand's axis (the end effector's z axis) as the finger
    // closes, until the fingertips pass it.
    const Eigen::Isometry3d ee = Eigen::Isometry3d::Identity();
    std::array<double, 3> previous{1.0, 1.0, 1.0};
    for (int i = 0; i <= 40; ++i) {
        FingerClosure closure;
        closure.value.fill(i / 50.0);
        const ArmLinkPoses poses = handLinkPoses(ee, closure);
        for (int f = 0; f < 3; ++f) {
            const Eigen::Vector3d pad = poses[distalLink(f)] * fingerPad(distalLink(f))->centre;
            const double fromAxis = pad.head<2>().norm();
            EXPECT_LT(fromAxis, previous[f]) << "finger " << f << " at closure " << i / 50.0;
            previous[f] = fromAxis;
        }
        EXPECT_GE(fingerJointAngle(i / 50.0), 0.0);
        EXPECT_LE(fingerJointAngle(i / 50.0), 1.51);
    }
    // Fully open, the pads are 4-11 cm off the axis; closed to 0.8, within 2 cm of it.
    EXPECT_LT(previous[0], 0.02);
}

TEST(ArmGeometry, KinovaMeshesLoadAtLinkSize) {
    LASERGRASP_REQUIRE_SHARED_DATA(kMeshDir + "/hand_3finger.STL");
    const ArmGeometry geometry = ArmGeometry::load(lasergrasp::test::sharedDataPath(kMeshDir));
    ASSERT_TRUE(geometry.meshesLoaded()) << geometry.status();
    EXPECT_NE(geometry.status().find("loaded 10 kinova-ros meshes"), std::string::npos)
        << geometry.status();
    for (ArmLink link : allArmLinks()) {
        const Mesh& mesh = geometry.mesh(link);
        ASSERT_GT(mesh.triangles.size(), 100u) << armLinkName(link);
        EXPECT_EQ(mesh.normals.size(), mesh.vertices.size());
        // Metres, link sized: the upper arm is the longest link (49 cm), a finger the smallest.
        const Eigen::Vector3f size = mesh.maxCorner() - mesh.minCorner();
        EXPECT_GT(size.maxCoeff(), 0.04f) << armLinkName(link);
        EXPECT_LT(size.maxCoeff(), 0.5f) << armLinkName(link);
        // The collision capsules (from the embedded sizes) cover the real mesh but for the
        // corners of the fingers' and the palm's square sections and the rims of the joint
        // rings, which stand up to 1.3 cm out of them (most on the base and shoulder, which the
        // grasp's table check leaves out).
        int outside = 0;
        double worst = 0.0;
        for (const Eigen::Vector3f& v : mesh.vertices) {
            double d = std::numeric_limits<double>::infinity();
            for (const Capsule& c : linkProxies(link)) {
                d = std::min(d, capsuleDistance(c, v.cast<double>()));
            }
            outside += d > 0.005 ? 1 : 0;
            worst = std::max(worst, d);
        }
        const double share = double(outside) / mesh.vertices.size();
        std::printf(
            "%-18s %6zu triangles, %4.1f %% of vertices > 5 mm outside the proxies, "
            "worst %.1f mm\n",
            armLinkName(link), mesh.triangles.size(), 100.0 * share, 1000.0 * worst);
        EXPECT_LT(share, 0.15) << armLinkName(link);
        EXPECT_LT(worst, 0.015) << armLinkName(link);
    }
    // Same files, same mesh: the two wrists share theirs.
    EXPECT_EQ(geometry.sharedMesh(ArmLink::Wrist1), geometry.sharedMesh(ArmLink::Wrist2));
}

TEST(ArmGeometry, PadsLieOnTheFingerMeshes) {
    LASERGRASP_REQUIRE_SHARED_DATA(kMeshDir + "/finger_distal.STL");
    const ArmGeometry geometry = ArmGeometry::load(lasergrasp::test::sharedDataPath(kMeshDir));
    ASSERT_TRUE(geometry.meshesLoaded()) << geometry.status();
    for (ArmLink link : {ArmLink::Proximal0, ArmLink::Distal0}) {
        const MeshProximity finger(geometry.sharedMesh(link));
        const FingerPad pad = *fingerPad(link);
        for (const Eigen::Vector3d& p : pad.samplePoints()) {
            EXPECT_LT(std::abs(finger.nearest(p).signedDistance), 0.0025)
                << armLinkName(link) << " at " << p.transpose();
        }
        // The pad faces away from the finger: a point 5 mm in front of it is outside the mesh.
        EXPECT_GT(finger.nearest(pad.centre + 0.005 * pad.normal).signedDistance, 0.002);
    }
}

TEST(ArmGeometry, MissingMeshesFallBackToGeneratedShapes) {
    const ArmGeometry geometry = ArmGeometry::load("/nonexistent/meshes");
    EXPECT_FALSE(geometry.meshesLoaded());
    EXPECT_EQ(geometry.status(),
              "no arm meshes: /nonexistent/meshes is not a folder; drawing generated link shapes");
    for (ArmLink link : allArmLinks()) {
        const Mesh& mesh = geometry.mesh(link);
        ASSERT_GT(mesh.triangles.size(), 100u) << armLinkName(link);
        // The generated shape is the link's proxy: its vertices lie on the capsules' surface.
        for (const Eigen::Vector3f& v : mesh.vertices) {
            double d = std::numeric_limits<double>::infinity();
            for (const Capsule& c : linkProxies(link))
                d = std::min(d, std::abs(capsuleDistance(c, v.cast<double>())));
            ASSERT_LT(d, 1e-6) << armLinkName(link);
        }
    }
}

TEST(ArmGeometry, UnreadableMeshesFallBackWithTheReason) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "lasergrasp-arm-geometry-test";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "base.STL") << "not a mesh";
    const ArmGeometry geometry = ArmGeometry::load(dir.string());
    EXPECT_FALSE(geometry.meshesLoaded());
    EXPECT_EQ(geometry.status().rfind("arm meshes unreadable: " + (dir / "base.STL").string(), 0),
              0u)
        << geometry.status();
    EXPECT_NE(geometry.status().find("drawing generated link shapes"), std::string::npos);
    EXPECT_GT(geometry.mesh(ArmLink::Hand).triangles.size(), 0u);
    std::filesystem::remove_all(dir);
}

TEST(ArmGeometry, DefaultMeshFolderIsInTheSharedData) {
    const std::string dir = ArmGeometry::defaultMeshDir();
    EXPECT_EQ(std::filesystem::path(dir).filename(), "meshes");
    EXPECT_NE(dir.find("jaco/kinova-ros"), std::string::npos);
    EXPECT_EQ(ArmGeometry::fromParameters(ParameterSet()).meshesLoaded(),
              std::filesystem::exists(std::filesystem::path(dir) / "hand_3finger.STL"));
}

TEST(ArmGeometry, LinkNames) {
    EXPECT_STREQ(armLinkName(ArmLink::Base), "base");
    EXPECT_STREQ(armLinkName(ArmLink::Wrist2), "wrist 2");
    EXPECT_STREQ(armLinkName(proximalLink(1)), "finger 1 proximal");
    EXPECT_STREQ(armLinkName(distalLink(2)), "finger 2 distal");
    EXPECT_FALSE(fingerPad(ArmLink::Hand).has_value());
    EXPECT_TRUE(fingerPad(distalLink(0)).has_value());
}

}  // namespace
