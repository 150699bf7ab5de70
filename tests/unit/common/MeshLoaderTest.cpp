#include <cmath>

#include <gtest/gtest.h>

#include "common/MeshLoader.h"
#include "support/MeshTestFiles.h"
#include "support/TestData.h"

namespace lasergrasp::core {
namespace {

using test::signedVolume;

using test::SceneFilesTest;

// One triangle used by two nodes, translated by +10 and -10 along x.
const char* kTwoInstancesDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos">
        <float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1">
        <input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="a"><translate>10 0 0</translate><instance_geometry url="#tri"/></node>
      <node id="b"><translate>-10 0 0</translate><instance_geometry url="#tri"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

/// The message of the SceneError that loading path throws, or "" when it loads.
std::string loadError(const std::string& path, double scale = 1.0) {
    try {
        loadMeshFile(path, scale);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TEST_F(SceneFilesTest, TriangulatesJoinsVerticesScalesAndGeneratesNormals) {
    // A 2 x 2 x 2 cube in centimetres, centred on the origin once moved by restOnTable.
    Mesh cube = loadMeshFile(write("cube.obj", test::boxObj(2, 2, 2)), 0.01);
    const Eigen::Vector3f size = cube.maxCorner() - cube.minCorner();
    EXPECT_TRUE(size.isApprox(Eigen::Vector3f::Constant(0.02f)));
    for (auto& v : cube.vertices) v -= Eigen::Vector3f::Constant(0.01f);
    EXPECT_EQ(cube.triangles.size(), 12u);
    EXPECT_LE(cube.vertices.size(), 24u);  // joined, though split where normals differ
    EXPECT_NEAR(signedVolume(cube), 8e-6, 1e-9);
    ASSERT_EQ(cube.normals.size(), cube.vertices.size());
    for (size_t i = 0; i < cube.vertices.size(); ++i) {
        EXPECT_NEAR(cube.normals[i].norm(), 1.0f, 1e-4f);
        EXPECT_GT(cube.normals[i].dot(cube.vertices[i]), 0.0f) << "normal points inward";
    }
}

TEST_F(SceneFilesTest, MergesEveryNodeWithItsTransform) {
    const Mesh mesh = loadMeshFile(write("two.dae", kTwoInstancesDae));
    ASSERT_EQ(mesh.triangles.size(), 2u);
    EXPECT_NEAR(mesh.minCorner().x(), -10.0f, 1e-5f);
    EXPECT_NEAR(mesh.maxCorner().x(), 11.0f, 1e-5f);
}

TEST(MeshLoader, RotatesYUpToZUpKeepingOrientation) {
    Mesh mesh;
    mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    mesh.computeNormals();
    const double before = signedVolume(mesh);
    ASSERT_GT(before, 0.0);
    rotateYUpToZUp(mesh);
    EXPECT_TRUE(mesh.vertices[2].isApprox(Eigen::Vector3f(0, 0, 1)));  // file up is now z
    EXPECT_TRUE(mesh.vertices[3].isApprox(Eigen::Vector3f(0, -1, 0)));
    EXPECT_NEAR(signedVolume(mesh), before, 1e-12);
    Mesh recomputed = mesh;
    recomputed.computeNormals();
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        EXPECT_TRUE(mesh.normals[i].isApprox(recomputed.normals[i], 1e-5f));
    }
}

TEST(MeshLoader, RestOnTableCentresTheBoxOnTheZAxisAtZeroHeight) {
    Mesh mesh;
    mesh.vertices = {{1, 2, 3}, {3, 6, 4}, {2, 2, 5}};
    mesh.triangles = {{0, 1, 2}};
    restOnTable(mesh);
    EXPECT_TRUE(mesh.minCorner().isApprox(Eigen::Vector3f(-1, -2, 0)));
    EXPECT_TRUE(mesh.maxCorner().isApprox(Eigen::Vector3f(1, 2, 2)));
}

TEST_F(SceneFilesTest, MissingUnreadableAndEmptyFilesAreNamed) {
    const std::string missing = path("nothere.obj");
    EXPECT_EQ(loadError(missing), missing + ": file not found");
    EXPECT_EQ(loadError(path("")), path("") + ": is a directory, not a mesh file");
    const std::string empty = write("empty.stl", "");
    EXPECT_EQ(loadError(empty), empty + ": file is empty");
}

TEST_F(SceneFilesTest, CorruptFilesGiveAssimpsReason) {
    std::string garbage;
    for (int i = 0; i < 3000; ++i) garbage += static_cast<char>((i * 7919 + 13) % 256);
    const std::string stl = write("garbage.stl", garbage);
    EXPECT_EQ(loadError(stl).rfind(stl + ": cannot be read as a mesh (assimp: ", 0), 0u)
        << loadError(stl);
    const std::string obj = write("garbage.obj", "this is not a mesh\nat all\n");
    EXPECT_EQ(loadError(obj).rfind(obj + ": contains no triangles", 0), 0u) << loadError(obj);
    const std::string lines = write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\np 3\n");
    EXPECT_EQ(loadError(lines).rfind(lines + ": contains no triangles", 0), 0u) << loadError(lines);
    const std::string index = write("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    EXPECT_NE(loadError(index).find("index out of range"), std::string::npos) << loadError(index);
    const std::string unknown = write("mesh.xyz", garbage);
    EXPECT_NE(loadError(unknown).find("No suitable reader"), std::string::npos)
        << loadError(unknown);
}

TEST_F(SceneFilesTest, APlyCutShortOrAnnouncingTooMuchIsRefusedBeforeAssimpTouchesIt) {
    const std::string header =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    // assimp's triangulation aborts the process on this one's empty face (an assert).
    const std::string cut = write("cut.ply", header + "0 0 0\n");
    EXPECT_EQ(loadError(cut), cut + ": face 1 of mesh 1 has no vertex (is the file cut short?)");
    std::string billion = header;
    billion.replace(billion.find("vertex 3"), 8, "vertex 1000000000");
    const std::string huge = write("huge.ply", billion + "0 0 0\n");
    EXPECT_NE(loadError(huge).find(": its header announces more elements than the file's "),
              std::string::npos)
        << loadError(huge);
    const std::string whole = write("whole.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(loadError(whole), "");
}

TEST_F(SceneFilesTest, RejectsABadScale) {
    const std::string cube = write("cube.obj", test::boxObj(1, 1, 1));
    EXPECT_EQ(loadError(cube, 0.0), cube + ": scale 0 must be a positive number");
    EXPECT_NE(loadError(cube, std::nan("")).find("must be a positive number"), std::string::npos);
}

TEST(MeshLoader, LoadsARealYcbScanAtItsSize) {
    const std::string fork = "meshes/ycb/fork/textured.obj";
    LASERGRASP_REQUIRE_SHARED_DATA(fork);
    const Mesh mesh = loadMeshFile(test::sharedDataPath(fork));
    EXPECT_GT(mesh.triangles.size(), 1000u);
    const Eigen::Vector3f size = mesh.maxCorner() - mesh.minCorner();
    EXPECT_NEAR(size.x(), 0.198f, 0.01f);  // the YCB fork, in metres, lying along x
    EXPECT_LT(size.y(), 0.035f);
    EXPECT_LT(size.z(), 0.025f);
    for (const auto& n : mesh.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-3f);
}

TEST(MeshLoader, TurnsTheYUpTeddyUpright) {
    const std::string teddy = "meshes/bullet3/teddy.obj";
    LASERGRASP_REQUIRE_SHARED_DATA(teddy);
    Mesh mesh = loadMeshFile(test::sharedDataPath(teddy), 0.0025);
    rotateYUpToZUp(mesh);
    restOnTable(mesh);
    const Eigen::Vector3f size = mesh.maxCorner() - mesh.minCorner();
    EXPECT_NEAR(size.z(), 0.104f, 0.01f);  // about 42 file units tall
    EXPECT_GT(size.z(), size.x());
    EXPECT_GT(size.z(), size.y());
    EXPECT_NEAR(mesh.minCorner().z(), 0.0f, 1e-6f);
}

}  // namespace
}  // namespace lasergrasp::core
