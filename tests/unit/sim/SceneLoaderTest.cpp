#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "sensor/CameraIntrinsics.h"
#include "sim/ProceduralMeshes.h"
#include "sim/SceneLoader.h"
#include "support/MeshTestFiles.h"
#include "support/TestData.h"

namespace lasergrasp::core {
namespace {

using test::SceneFilesTest;

constexpr double kRadToDeg = 180.0 / M_PI;

std::vector<Eigen::Vector3d> worldVertices(const SceneObject& object) {
    std::vector<Eigen::Vector3d> out;
    for (const auto& v : object.mesh->vertices)
        out.push_back(object.worldFromObject * v.cast<double>());
    return out;
}

Eigen::Vector3d worldCentre(const SceneObject& object) {
    const Eigen::Vector3f centre = (object.mesh->minCorner() + object.mesh->maxCorner()) / 2.0f;
    return object.worldFromObject * centre.cast<double>();
}

/// Every vertex of every object is in front of the camera and inside the 640x480 image, and
/// every object's centre is 0.45-1.0 m deep.
void expectAllObjectsFullyInView(const Scene& scene) {
    const CameraIntrinsics camera;
    const Eigen::Isometry3d cameraFromWorld = scene.worldFromCamera.inverse();
    for (const SceneObject& object : scene.objects) {
        const double depth = (cameraFromWorld * worldCentre(object)).z();
        EXPECT_GE(depth, 0.45) << object.name;
        EXPECT_LE(depth, 1.0) << object.name;
        int outside = 0;
        for (const auto& v : worldVertices(object)) {
            const Eigen::Vector3d p = cameraFromWorld * v;
            const Eigen::Vector2d px = camera.project(p);
            if (p.z() <= 0.1 || !camera.contains(px.x(), px.y())) ++outside;
        }
        EXPECT_EQ(outside, 0) << object.name << " is not fully in view";
    }
}

/// The two scenes have the same table, camera, lights, laser and objects.
void expectSameLayout(const Scene& a, const Scene& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_DOUBLE_EQ(a.table.width, b.table.width);
    EXPECT_DOUBLE_EQ(a.table.depth, b.table.depth);
    EXPECT_DOUBLE_EQ(a.table.thickness, b.table.thickness);
    EXPECT_TRUE(a.table.material.albedoRgb.isApprox(b.table.material.albedoRgb));
    EXPECT_FLOAT_EQ(a.table.material.glossiness, b.table.material.glossiness);
    EXPECT_FLOAT_EQ(a.table.material.shininess, b.table.material.shininess);
    EXPECT_TRUE(a.worldFromCamera.isApprox(b.worldFromCamera, 1e-9));
    EXPECT_TRUE(a.worldFromArmBase.isApprox(b.worldFromArmBase, 1e-9));
    EXPECT_TRUE(a.laserOriginWorld.isApprox(b.laserOriginWorld));
    EXPECT_FLOAT_EQ(a.ambient, b.ambient);
    ASSERT_EQ(a.lights.size(), b.lights.size());
    for (size_t i = 0; i < a.lights.size(); ++i) {
        EXPECT_TRUE(a.lights[i].positionWorld.isApprox(b.lights[i].positionWorld));
        EXPECT_FLOAT_EQ(a.lights[i].intensity, b.lights[i].intensity);
    }
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
        const SceneObject& x = a.objects[i];
        const SceneObject& y = b.objects[i];
        EXPECT_EQ(x.id, y.id);
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.kind, y.kind);
        EXPECT_EQ(x.meshSource, y.meshSource);
        EXPECT_EQ(x.mesh->triangles.size(), y.mesh->triangles.size());
        EXPECT_TRUE(x.worldFromObject.isApprox(y.worldFromObject, 1e-9)) << x.name;
        EXPECT_TRUE(x.material.albedoRgb.isApprox(y.material.albedoRgb)) << x.name;
        EXPECT_FLOAT_EQ(x.material.glossiness, y.material.glossiness) << x.name;
        EXPECT_FLOAT_EQ(x.material.shininess, y.material.shininess) << x.name;
    }
}

/// The message of the SceneError that loading the file throws, or "" when it loads.
std::string sceneError(const std::string& file) {
    try {
        loadScene(file);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TEST(DemoScene, HasEachKindOnceWithIdsOneToEight) {
    const Scene scene = demoScene();
    ASSERT_EQ(scene.objects.size(), 8u);
    std::set<int> ids;
    std::set<ObjectKind> kinds;
    for (const SceneObject& o : scene.objects) {
        ids.insert(o.id);
        kinds.insert(o.kind);
        ASSERT_NE(o.mesh, nullptr);
        EXPECT_EQ(o.meshSource, "procedural");
        EXPECT_EQ(o.name, kindName(o.kind));
        EXPECT_TRUE(o.material.albedoRgb.isApprox(defaultMaterial(o.kind).albedoRgb));
    }
    EXPECT_EQ(ids, (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(kinds.size(), 8u);
    EXPECT_EQ(scene.lights.size(), 2u);
    EXPECT_GT(scene.ambient, 0.0f);
    EXPECT_LT(scene.ambient, 1.0f);
}

TEST(DemoScene, ObjectsStandOnTheTableWithoutOverlapping) {
    const Scene scene = demoScene();
    struct Footprint {
        Eigen::Vector2d lo, hi;
    };
    std::vector<Footprint> footprints;
    for (const SceneObject& o : scene.objects) {
        Footprint f{Eigen::Vector2d::Constant(1e9), Eigen::Vector2d::Constant(-1e9)};
        double lowest = 1e9;
        for (const auto& v : worldVertices(o)) {
            f.lo = f.lo.cwiseMin(v.head<2>());
            f.hi = f.hi.cwiseMax(v.head<2>());
            lowest = std::min(lowest, v.z());
        }
        EXPECT_NEAR(lowest, 0.0, 1e-6) << o.name << " does not stand on the table top";
        EXPECT_GT(f.lo.x(), -scene.table.width / 2 + 0.05) << o.name;
        EXPECT_LT(f.hi.x(), scene.table.width / 2 - 0.05) << o.name;
        EXPECT_GT(f.lo.y(), -scene.table.depth / 2 + 0.05) << o.name;
        EXPECT_LT(f.hi.y(), scene.table.depth / 2 - 0.05) << o.name;
        footprints.push_back(f);
    }
    // Bounding rectangles in the table plane keep at least 1 cm apart.
    for (size_t i = 0; i < footprints.size(); ++i) {
        for (size_t j = i + 1; j < footprints.size(); ++j) {
            const Footprint& a = footprints[i];
            const Footprint& b = footprints[j];
            const bool apart = a.hi.x() + 0.01 < b.lo.x() || b.hi.x() + 0.01 < a.lo.x() ||
                               a.hi.y() + 0.01 < b.lo.y() || b.hi.y() + 0.01 < a.lo.y();
            EXPECT_TRUE(apart) << scene.objects[i].name << " overlaps " << scene.objects[j].name;
        }
    }
}

TEST(DemoScene, TheWheelchairCameraSeesEveryObjectWhole) {
    const Scene scene = demoScene();
    const Eigen::Isometry3d& pose = scene.worldFromCamera;
    EXPECT_TRUE(pose.linear().isUnitary(1e-9));
    EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-9);
    const Eigen::Vector3d position = pose.translation();
    EXPECT_GE(position.z(), 0.45);
    EXPECT_LE(position.z(), 0.55);
    EXPECT_LT(position.y(), -scene.table.depth / 2) << "not behind the near table edge";
    const Eigen::Vector3d forward = pose.linear().col(2);
    const double tiltDeg = std::asin(-forward.z()) * kRadToDeg;
    EXPECT_GE(tiltDeg, 40.0);
    EXPECT_LE(tiltDeg, 50.0);
    EXPECT_LT(pose.linear().col(1).z(), -0.5) << "image-down is not world down";
    EXPECT_NEAR(pose.linear().col(0).z(), 0.0, 1e-9) << "the image is rolled";
    for (const SceneObject& o : scene.objects) {
        const double distance = (worldCentre(o) - position).norm();
        EXPECT_GE(distance, 0.5) << o.name;
        EXPECT_LE(distance, 0.9) << o.name;
    }
    expectAllObjectsFullyInView(scene);
}

TEST(DemoScene, TheLaserIsInTheHandBesideAndBelowTheCamera) {
    const Scene scene = demoScene();
    const Eigen::Vector3d camera = scene.worldFromCamera.translation();
    const Eigen::Vector3d offset = scene.laserOriginWorld - camera;
    EXPECT_LT(offset.z(), -0.05);
    EXPECT_GT(std::abs(offset.x()), 0.05);
    EXPECT_LT(offset.norm(), 0.5);
    EXPECT_LT(scene.laserOriginWorld.y(), -scene.table.depth / 2);
}

TEST(CameraLookAt, PutsTheTargetOnTheOpticalAxis) {
    const Eigen::Vector3d position(0.3, -0.6, 0.5);
    const Eigen::Vector3d target(-0.1, 0.1, 0.0);
    const Eigen::Isometry3d pose = cameraLookAt(position, target);
    const Eigen::Vector3d inCamera = pose.inverse() * target;
    EXPECT_NEAR(inCamera.x(), 0.0, 1e-12);
    EXPECT_NEAR(inCamera.y(), 0.0, 1e-12);
    EXPECT_NEAR(inCamera.z(), (target - position).norm(), 1e-12);
    // A point above the target appears higher in the image (smaller v).
    EXPECT_LT((pose.inverse() * (target + Eigen::Vector3d(0, 0, 0.1))).y(), 0.0);
}

TEST(CameraLookAt, LookingStraightDownKeepsWorldYUpInTheImage) {
    const Eigen::Isometry3d pose = cameraLookAt({0, 0, 1}, {0, 0, 0});
    EXPECT_TRUE(pose.linear().isUnitary(1e-9));
    EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-9);
    EXPECT_TRUE(pose.linear().col(1).isApprox(-Eigen::Vector3d::UnitY()));
    EXPECT_THROW(cameraLookAt({1, 2, 3}, {1, 2, 3}), SceneError);
}

TEST(SceneFiles, DemoFileLoadsToTheDemoScene) {
    expectSameLayout(loadScene(test::sourcePath("resources/scenes/demo.json")), demoScene());
}

TEST(SceneFiles, YcbKitchenLoadsRealMeshesAtRealSizes) {
    LASERGRASP_REQUIRE_SHARED_DATA("meshes/ycb/mug/textured.obj");
    LASERGRASP_REQUIRE_SHARED_DATA("meshes/bullet3/teddy.obj");
    const Scene scene = loadScene(test::sourcePath("resources/scenes/ycb-kitchen.json"));
    ASSERT_EQ(scene.objects.size(), 8u);
    std::set<ObjectKind> kinds;
    int fromFiles = 0;
    for (const SceneObject& o : scene.objects) {
        kinds.insert(o.kind);
        if (o.meshSource == "procedural") continue;
        ++fromFiles;
        EXPECT_TRUE(std::filesystem::exists(o.meshSource)) << o.meshSource;
        EXPECT_NEAR(o.mesh->minCorner().z(), 0.0f, 1e-6f) << o.name;
        const Eigen::Vector3f size = o.mesh->maxCorner() - o.mesh->minCorner();
        EXPECT_GT(size.maxCoeff(), 0.06f) << o.name;
        EXPECT_LT(size.maxCoeff(), 0.22f) << o.name;
        if (o.kind == ObjectKind::Toy) {
            EXPECT_NEAR(size.z(), 0.104f, 0.01f) << "teddy not upright at 10 cm";
        }
    }
    EXPECT_EQ(kinds.size(), 8u);
    EXPECT_EQ(fromFiles, 6);
    expectAllObjectsFullyInView(scene);
}

TEST_F(SceneFilesTest, LoadsAGoodFileWithDefaultsAndOverrides) {
    write("meshes/slab.obj", test::boxObj(1, 4, 2));  // centimetres, Y-up: 4 cm tall
    const std::string file = write("kitchen.json", R"({
      "schema": 1,
      "table": {"width": 1.0, "depth": 0.6},
      "camera": {"position": [0, -0.5, 0.5], "look_at": [0, 0.1, 0]},
      "ambient": 0.3,
      "lights": [{"position": [0, 0, 2]}],
      "objects": [
        {"class": "cup", "position": [0.1, 0.05, 0], "yaw_deg": 90, "color": [1, 0, 0]},
        {"name": "big ball", "class": "ball", "scale": 2, "position": [-0.1, 0, 0]},
        {"class": "spoon", "mesh": "meshes/slab.obj", "up": "y", "scale": 0.01,
         "position": [0, 0.1, 0], "glossiness": 0.2},
        {"class": "fork", "mesh": "meshes/slab.obj", "scale": 0.01, "rest_on_table": false,
         "position": [0.2, 0.1, 0]}
      ]})");
    const Scene scene = loadScene(file);
    const Scene demo = demoScene();
    EXPECT_EQ(scene.name, "kitchen");
    EXPECT_DOUBLE_EQ(scene.table.width, 1.0);
    EXPECT_DOUBLE_EQ(scene.table.depth, 0.6);
    EXPECT_DOUBLE_EQ(scene.table.thickness, demo.table.thickness);
    EXPECT_FLOAT_EQ(scene.ambient, 0.3f);
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_FLOAT_EQ(scene.lights[0].intensity, 1.0f);
    EXPECT_TRUE(scene.laserOriginWorld.isApprox(demo.laserOriginWorld));
    EXPECT_TRUE(scene.worldFromCamera.isApprox(cameraLookAt({0, -0.5, 0.5}, {0, 0.1, 0})));
    EXPECT_TRUE(scene.worldFromArmBase.isApprox(demo.worldFromArmBase)) << "arm_base's default";
    ASSERT_EQ(scene.objects.size(), 4u);

    const SceneObject& cup = scene.objects[0];
    EXPECT_EQ(cup.id, 1);
    EXPECT_EQ(cup.name, "cup");
    EXPECT_TRUE(cup.material.albedoRgb.isApprox(Eigen::Vector3f(1, 0, 0)));
    EXPECT_FLOAT_EQ(cup.material.glossiness, defaultMaterial(ObjectKind::Cup).glossiness);
    EXPECT_TRUE((cup.worldFromObject * Eigen::Vector3d::UnitX())
                    .isApprox(Eigen::Vector3d(0.1, 1.05, 0)));  // yaw 90: x turns to y

    const SceneObject& ball = scene.objects[1];
    EXPECT_EQ(ball.name, "big ball");
    EXPECT_NEAR(ball.mesh->maxCorner().z(), 2 * makeObjectMesh(ObjectKind::Ball).maxCorner().z(),
                1e-6);

    const SceneObject& spoon = scene.objects[2];
    EXPECT_EQ(spoon.meshSource, path("meshes/slab.obj"));
    EXPECT_FLOAT_EQ(spoon.material.glossiness, 0.2f);
    const Eigen::Vector3f size = spoon.mesh->maxCorner() - spoon.mesh->minCorner();
    EXPECT_TRUE(size.isApprox(Eigen::Vector3f(0.01f, 0.02f, 0.04f), 1e-4f)) << size.transpose();
    EXPECT_NEAR(spoon.mesh->minCorner().z(), 0.0f, 1e-6f);
    EXPECT_NEAR(spoon.mesh->minCorner().x(), -0.005f, 1e-6f);

    const SceneObject& fork = scene.objects[3];
    EXPECT_TRUE(fork.mesh->minCorner().isApprox(Eigen::Vector3f::Zero())) << "moved anyway";
    EXPECT_TRUE(fork.mesh->maxCorner().isApprox(Eigen::Vector3f(0.01f, 0.04f, 0.02f), 1e-4f));
}

TEST_F(SceneFilesTest, ReadsTheArmBaseMount) {
    const std::string file = write("arm.json", R"({"schema": 1, "objects": [],
      "arm_base": {"position": [0.3, -0.5, -0.1], "yaw_deg": 45}})");
    const Eigen::Isometry3d base = loadScene(file).worldFromArmBase;
    EXPECT_TRUE(base.translation().isApprox(Eigen::Vector3d(0.3, -0.5, -0.1)));
    EXPECT_TRUE(
        (base.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 1, 0).normalized()));
    EXPECT_TRUE((base.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
    write("noyaw.json", R"({"schema": 1, "objects": [], "arm_base": {"position": [0, 0, 0]}})");
    EXPECT_TRUE(
        loadScene(path("noyaw.json")).worldFromArmBase.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(DemoScene, TheArmIsMountedBesideTheCameraInFrontOfTheTable) {
    const Scene demo = demoScene();
    const Eigen::Vector3d base = demo.worldFromArmBase.translation();
    const Eigen::Vector3d camera = demo.worldFromCamera.translation();
    EXPECT_LT(base.y(), -demo.table.depth / 2) << "the base must not stand on the table";
    EXPECT_LT((base - camera).head<2>().norm(), 0.2) << "the arm is on the wheelchair";
    EXPECT_GT(std::abs(base.x() - camera.x()), 0.05) << "beside the camera, not under it";
}

/// A scene file and the message loading it must give after "<file>: ".
struct BadScene {
    const char* name;
    const char* json;
    const char* message;
};

class BadSceneFile : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadSceneFile, IsRejectedWithAPreciseMessage) {
    const std::string file = (std::filesystem::temp_directory_path() /
                              (std::string("lasergrasp-bad-") + GetParam().name + ".json"))
                                 .string();
    std::ofstream(file) << GetParam().json;
    EXPECT_EQ(sceneError(file), file + ": " + GetParam().message);
    std::filesystem::remove(file);
}

// Nesting beyond io.limits.json_depth is refused while parsing; within it, the message names a
// nested value's type only (dump() recursed until the stack overflowed).
TEST(SceneLoader, DeeplyNestedSchemaIsRejectedByItsDepthOrType) {
    const std::string file =
        (std::filesystem::temp_directory_path() / "lasergrasp-deep-schema.json").string();
    const auto nested = [](int levels) {
        return std::string(std::size_t(levels), '[') + std::string(std::size_t(levels), ']');
    };
    std::ofstream(file) << R"({"schema": )" + nested(80000) + R"(, "objects": []})";
    EXPECT_EQ(sceneError(file),
              file + ": invalid JSON: nested more than 64 levels deep (io.limits.json_depth)");
    std::ofstream(file) << R"({"schema": )" + nested(20) + R"(, "objects": []})";
    EXPECT_EQ(sceneError(file),
              file + ": schema an array is not supported (this version reads schema 1)");
    std::filesystem::remove(file);
}

INSTANTIATE_TEST_SUITE_P(
    SceneLoader, BadSceneFile,
    ::testing::Values(
        BadScene{"empty", "", "file is empty"},
        BadScene{"syntax",
                 "{\n  \"schema\": 1,\n  \"objects\": [\n    {\"class\": \"cup\",, }\n  ]\n}",
                 "invalid JSON at line 4, column 21: syntax error while parsing object key - "
                 "unexpected ','; expected string literal"},
        BadScene{"array", "[1, 2]", "the top level must be a JSON object, got array"},
        BadScene{"overflow", R"({"schema": 1, "ambient": 1e400, "objects": []})",
                 "invalid JSON: [json.exception.out_of_range.406] number overflow parsing "
                 "'1e400'"},
        BadScene{"noschema", R"({"objects": []})",
                 "schema is missing (this version reads schema 1)"},
        BadScene{"schema2", R"({"schema": 2, "objects": []})",
                 "schema 2 is not supported (this version reads schema 1)"},
        BadScene{"schemastring", R"({"schema": "1", "objects": []})",
                 "schema \"1\" is not supported (this version reads schema 1)"},
        BadScene{"noobjects", R"({"schema": 1})", "objects is missing"},
        BadScene{"knife",
                 R"({"schema": 1, "objects": [{"class": "cup", "position": [0, 0, 0]},
                     {"class": "knife", "position": [0, 0, 0]}]})",
                 "objects[1].class 'knife' is not one of banana, orange, ball, toy, mouse, cup, "
                 "fork, spoon"},
        BadScene{"typo", R"({"schema": 1, "objects": [{"class": "cup", "postion": [0, 0, 0]}]})",
                 "objects[0] has an unknown field 'postion' "
                 "(known fields: name, class, mesh, scale, up, rest_on_table, position, yaw_deg, "
                 "pitch_deg, roll_deg, color, glossiness, shininess)"},
        BadScene{"noposition", R"({"schema": 1, "objects": [{"class": "cup"}]})",
                 "objects[0].position is missing"},
        BadScene{"shortposition",
                 R"({"schema": 1, "objects": [{"class": "cup", "position": [0, 0]}]})",
                 "objects[0].position must be an array of 3 numbers"},
        BadScene{"scaletype",
                 R"({"schema": 1, "objects": [{"class": "cup", "position": [0, 0, 0],
                                          "scale": "big"}]})",
                 "objects[0].scale must be a number, got string"},
        BadScene{"color",
                 R"({"schema": 1, "objects": [{"class": "cup", "position": [0, 0, 0],
                                          "color": [0, 1.5, 0]}]})",
                 "objects[0].color[1] 1.5 is out of range [0, 1]"},
        BadScene{
            "up",
            R"({"schema": 1, "objects": [{"class": "cup", "position": [0, 0, 0], "up": "x"}]})",
            "objects[0].up 'x' must be \"z\" or \"y\""},
        BadScene{"width", R"({"schema": 1, "table": {"width": 25}, "objects": []})",
                 "table.width 25 is out of range [0.1, 10]"},
        BadScene{"camera", R"({"schema": 1, "camera": {"position": [0, 0, 1], "look_at": [0, 0, 1]},
                     "objects": []})",
                 "camera position and look_at must differ"},
        BadScene{"light", R"({"schema": 1, "lights": [{"intensity": 1}], "objects": []})",
                 "lights[0].position is missing"},
        BadScene{"armnoposition", R"({"schema": 1, "arm_base": {"yaw_deg": 90}, "objects": []})",
                 "arm_base.position is missing"},
        BadScene{"armyaw", R"({"schema": 1, "arm_base": {"position": [0, 0, 0], "yaw_deg": "90"},
                     "objects": []})",
                 "arm_base.yaw_deg must be a number, got string"},
        BadScene{"armfar", R"({"schema": 1, "arm_base": {"position": [0, 500, 0]},
                     "objects": []})",
                 "arm_base.position[1] 500 is out of range [-100, 100]"},
        BadScene{"armtypo", R"({"schema": 1, "arm_base": {"position": [0, 0, 0], "yaw": 90},
                     "objects": []})",
                 "arm_base has an unknown field 'yaw' (known fields: position, yaw_deg)"},
        BadScene{"armarray", R"({"schema": 1, "arm_base": [0, 0, 0], "objects": []})",
                 "arm_base must be a JSON object, got array"}),
    [](const auto& test) { return std::string(test.param.name); });

TEST_F(SceneFilesTest, MissingSceneFileIsNamed) {
    EXPECT_EQ(sceneError(path("nothere.json")), path("nothere.json") + ": file not found");
    EXPECT_EQ(sceneError(path("")), path("") + ": is a directory, not a scene file");
}

/// The message of loading a scene file with one object made of the given mesh file.
std::string meshSceneError(const std::string& scene, const std::string& mesh) {
    std::ofstream(scene) << R"({"schema": 1, "objects": [{"class": "cup", "position": [0, 0, 0],
                                "mesh": ")" +
                                mesh + R"("}]})";
    return sceneError(scene);
}

TEST_F(SceneFilesTest, MissingOrCorruptMeshFilesAreNamedWithTheObject) {
    const std::string scene = path("scene.json");
    EXPECT_EQ(meshSceneError(scene, "nothere.obj"),
              scene + ": objects[0].mesh: " + path("nothere.obj") + ": file not found");

    std::string garbage;
    for (int i = 0; i < 2000; ++i) garbage += static_cast<char>((i * 131 + 7) % 256);
    const std::string stl = write("bad.stl", garbage);
    EXPECT_EQ(
        meshSceneError(scene, "bad.stl")
            .rfind(scene + ": objects[0].mesh: " + stl + ": cannot be read as a mesh (assimp: ", 0),
        0u)
        << meshSceneError(scene, "bad.stl");

    const std::string obj = write("bad.obj", "not an obj file\n");
    EXPECT_EQ(meshSceneError(scene, "bad.obj")
                  .rfind(scene + ": objects[0].mesh: " + obj + ": contains no triangles", 0),
              0u)
        << meshSceneError(scene, "bad.obj");
}

TEST_F(SceneFilesTest, LoadSceneOrDemoFallsBackWithAWarning) {
    for (const std::string demo : {"demo", ""}) {
        const SceneLoadResult result = loadSceneOrDemo(demo);
        EXPECT_EQ(result.warning, "");
        EXPECT_EQ(result.scene.objects.size(), 8u);
    }
    const std::string missing = path("nothere.json");
    const SceneLoadResult fallback = loadSceneOrDemo(missing);
    EXPECT_EQ(fallback.warning,
              "could not load " + missing + ": file not found; using the demo scene");
    expectSameLayout(fallback.scene, demoScene());

    const std::string broken = write("broken.json", R"({"schema": 1, "objects": [)");
    const SceneLoadResult corrupt = loadSceneOrDemo(broken);
    EXPECT_EQ(
        corrupt.warning.rfind("could not load " + broken + ": invalid JSON at line 1, column", 0),
        0u)
        << corrupt.warning;
    EXPECT_EQ(corrupt.scene.objects.size(), 8u);

    const std::string good = write("good.json", R"({"schema": 1, "objects": [
        {"class": "orange", "position": [0, 0, 0]}]})");
    const SceneLoadResult loaded = loadSceneOrDemo(good);
    EXPECT_EQ(loaded.warning, "");
    ASSERT_EQ(loaded.scene.objects.size(), 1u);
    EXPECT_EQ(loaded.scene.objects[0].kind, ObjectKind::Orange);
}

TEST(RandomTabletopScene, IsRepeatableAndPlacesFourToEightObjectsApart) {
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
        const Scene a = randomTabletopScene(seed), b = randomTabletopScene(seed);
        ASSERT_EQ(a.objects.size(), b.objects.size());
        EXPECT_GE(a.objects.size(), 4u);
        EXPECT_LE(a.objects.size(), 8u);
        for (std::size_t i = 0; i < a.objects.size(); ++i) {
            EXPECT_TRUE(a.objects[i].worldFromObject.isApprox(b.objects[i].worldFromObject));
            EXPECT_EQ(a.objects[i].id, int(i) + 1);
            for (std::size_t j = 0; j < i; ++j) EXPECT_NE(a.objects[i].kind, a.objects[j].kind);
        }
    }
    EXPECT_FALSE(randomTabletopScene(1).objects[0].worldFromObject.isApprox(
        randomTabletopScene(2).objects[0].worldFromObject));
}

}  // namespace
}  // namespace lasergrasp::core
