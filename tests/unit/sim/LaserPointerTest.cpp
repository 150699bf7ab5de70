#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "sim/HandTremor.h"
#include "sim/LaserPointer.h"
#include "sim/LaserScript.h"
#include "sim/Rasterizer.h"
#include "unit/sim/SimTestWorld.h"

using namespace lasergrasp::core;
using namespace lasergrasp::test;

namespace {

/// The table seen from 0.8 m above, a 10 cm cube (id 7) at the origin, the hand at
/// (0, -0.6, 0.35).
Scene cubeScene() {
    Scene scene = flatScene(0.8);
    scene.objects.push_back(placed(7, boxMesh(0.1f, 0.1f, 0.1f), 0.0, 0.0));
    return scene;
}

LaserShot shoot(const Scene& scene, const Eigen::Vector3d& target,
                const Eigen::Vector2d& tremor = Eigen::Vector2d::Zero(),
                const LaserSettings& settings = LaserSettings::fromParameters(ParameterSet())) {
    const CameraIntrinsics k;
    const RenderOutput ideal = Rasterizer(k).render(scene);
    return LaserPointer(scene).shine(LaserAim{true, target, 0}, tremor, settings, k, ideal.depth);
}

}  // namespace

TEST(LaserPointer, BeamMeetsTheTablePlaneAtTheAnalyticPoint) {
    const Scene scene = flatScene(0.8);
    const Eigen::Vector3d origin = scene.laserOriginWorld;
    const Eigen::Vector3d target(0.1, 0.3, -0.2);  // below the table top: the beam meets it first
    const Eigen::Vector3d d = target - origin;
    const Eigen::Vector3d expected = origin + (-origin.z() / d.z()) * d;
    const LaserShot shot = shoot(scene, target);
    ASSERT_TRUE(shot.truth.on);
    EXPECT_TRUE(shot.truth.hitsTable);
    EXPECT_EQ(shot.truth.hitObjectId, 0);
    const Eigen::Vector3d hitWorld = scene.worldFromCamera * shot.truth.hitPointCamera;
    EXPECT_NEAR((hitWorld - expected).norm(), 0.0, 1e-9);
    EXPECT_TRUE(shot.truth.visible);
    const Eigen::Vector2d pixel = CameraIntrinsics{}.project(shot.truth.hitPointCamera);
    EXPECT_NEAR(shot.truth.pixel.x, pixel.x(), 1e-3);
    EXPECT_NEAR(shot.truth.pixel.y, pixel.y(), 1e-3);
}

TEST(LaserPointer, BeamHitsTheObjectInFrontOfTheTableAndReportsItsId) {
    const Scene scene = cubeScene();
    // Toward the cube's centre: the beam meets its front face (y = -0.05) first.
    const Eigen::Vector3d origin = scene.laserOriginWorld;
    const Eigen::Vector3d target(0.0, 0.0, 0.05);
    const double s = (-0.05 - origin.y()) / (target.y() - origin.y());
    const Eigen::Vector3d expected = origin + s * (target - origin);
    const LaserShot shot = shoot(scene, target);
    ASSERT_TRUE(shot.truth.on);
    EXPECT_EQ(shot.truth.hitObjectId, 7);
    EXPECT_FALSE(shot.truth.hitsTable);
    EXPECT_NEAR((scene.worldFromCamera * shot.truth.hitPointCamera - expected).norm(), 0.0, 1e-6);
    // The camera above sees the top face there, not the front face: the dot is hidden.
    EXPECT_FALSE(shot.truth.visible);
}

TEST(LaserPointer, DotOnTheTopFaceIsVisibleAtItsPixel) {
    const LaserShot shot = shoot(cubeScene(), {0.0, 0.0, 0.1});
    ASSERT_TRUE(shot.truth.on);
    EXPECT_EQ(shot.truth.hitObjectId, 7);
    EXPECT_TRUE(shot.truth.visible);
    EXPECT_NEAR(shot.truth.pixel.x, 319.5, 0.01);
    EXPECT_NEAR(shot.truth.pixel.y, 239.5, 0.01);
    EXPECT_NEAR(shot.truth.hitPointCamera.z(), 0.7, 1e-6);
}

TEST(LaserPointer, DotOutsideTheImageOrSwitchedOffIsNotVisible) {
    const Scene scene = flatScene(0.8);  // the camera sees about +-0.45 m of table
    const LaserShot outside = shoot(scene, {0.9, 0.9, 0.0});
    EXPECT_TRUE(outside.truth.on);
    EXPECT_TRUE(outside.truth.hitsTable);
    EXPECT_FALSE(outside.truth.visible);

    LaserSettings off = LaserSettings::fromParameters(ParameterSet());
    off.enabled = false;
    EXPECT_FALSE(shoot(scene, {0.0, 0.0, 0.0}, Eigen::Vector2d::Zero(), off).truth.on);
    const CameraIntrinsics k;
    const LaserShot released = LaserPointer(scene).shine(LaserAim{false, {0.0, 0.0, 0.0}, 0},
                                                         Eigen::Vector2d::Zero(), {}, k, cv::Mat());
    EXPECT_FALSE(released.truth.on);
    EXPECT_FALSE(released.truth.visible);
}

TEST(LaserPointer, SpotGrowsWithTheDistanceTravelled) {
    const Scene scene = flatScene(0.8);
    LaserSettings settings = LaserSettings::fromParameters(ParameterSet());
    settings.spotRadiusMm = 2.0;
    settings.divergenceMrad = 5.0;
    const Eigen::Vector3d target(0.0, 0.2, 0.0);
    const LaserShot shot = shoot(scene, target, Eigen::Vector2d::Zero(), settings);
    const double travelled = (target - scene.laserOriginWorld).norm();
    const double expected = 570.3 * 1e-3 * (2.0 + 5.0 * travelled) / 0.8;
    EXPECT_NEAR(shot.spotRadiusPx, expected, 1e-6);
    settings.divergenceMrad = 0.0;
    EXPECT_LT(shoot(scene, target, Eigen::Vector2d::Zero(), settings).spotRadiusPx, expected);
}

TEST(LaserPointer, TremorTurnsTheBeamByTheGivenAngle) {
    const Scene scene = flatScene(0.8);
    const Eigen::Vector3d target(0.0, 0.0, 0.0);
    const LaserShot still = shoot(scene, target);
    const LaserShot shaken = shoot(scene, target, Eigen::Vector2d(0.002, 0.0));
    const Eigen::Vector3d a = scene.worldFromCamera * still.truth.hitPointCamera;
    const Eigen::Vector3d b = scene.worldFromCamera * shaken.truth.hitPointCamera;
    const Eigen::Vector3d o = scene.laserOriginWorld;
    const double angle = std::acos((a - o).normalized().dot((b - o).normalized()));
    EXPECT_NEAR(angle, 0.002, 1e-5);
    EXPECT_NEAR(a.x(), 0.0, 1e-9);
    EXPECT_GT(std::abs(b.x()), 1e-3) << "a sideways turn moves the dot sideways";
}

TEST(LaserPointer, TargetAtPixelIsTheSeenPointOrTheTablePlane) {
    Scene scene = cubeScene();
    const CameraIntrinsics k;
    const RenderOutput ideal = Rasterizer(k).render(scene);
    const LaserPointer pointer(scene);
    const auto onCube = pointer.targetAtPixel(k, ideal.depth, {320.0f, 240.0f});
    ASSERT_TRUE(onCube);
    EXPECT_NEAR(onCube->z(), 0.1, 1e-5);
    cv::Mat nothing(480, 640, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    const auto onPlane = pointer.targetAtPixel(k, nothing, {320.0f, 240.0f});
    ASSERT_TRUE(onPlane);
    EXPECT_NEAR(onPlane->z(), 0.0, 1e-9);
    EXPECT_NEAR(onPlane->x(), (320.0 - k.cx) * 0.8 / k.fx, 1e-9);
    EXPECT_FALSE(pointer.targetAtPixel(k, ideal.depth, {700.0f, 10.0f}));
    scene.worldFromCamera = lookAt({0.0, 0.0, 0.8}, {0.0, 1.0, 2.0});  // looking at the sky
    EXPECT_FALSE(LaserPointer(scene).targetAtPixel(k, nothing, {320.0f, 240.0f}));
}

TEST(LaserPointer, DotIsSaturatedNearWhiteWithARedHaloOnWhiteAndRedSurfaces) {
    for (const cv::Scalar& background : {cv::Scalar(200, 200, 200), cv::Scalar(30, 30, 200)}) {
        cv::Mat image(100, 100, CV_8UC3, background);
        LaserPointer::drawDot(image, {40.3f, 60.7f}, 2.0, 1.0);
        const cv::Vec3b core = image.at<cv::Vec3b>(61, 40);
        EXPECT_EQ(core[2], 255) << "red saturates";
        EXPECT_GT(core[1], 220) << "core is near white";
        EXPECT_GT(core[0], 220);
        const cv::Vec3b halo = image.at<cv::Vec3b>(61, 45);
        EXPECT_GT(halo[2] - background[2], 3 * (halo[1] - background[1]) + 5)
            << "the halo adds mostly red";
        EXPECT_EQ(image.at<cv::Vec3b>(61, 80),
                  cv::Vec3b(background[0], background[1], background[2]))
            << "far pixels untouched";
    }
    cv::Mat image(10, 10, CV_8UC3, cv::Scalar::all(0));
    EXPECT_EQ(LaserPointer::drawDot(image, {1e30f, -1e30f}, 2.0, 1.0), 0.0)
        << "far outside: nothing, no crash";
    EXPECT_EQ(cv::countNonZero(image.reshape(1)), 0);
}

TEST(LaserPointer, DrawDotSaysHowMuchLightTheCameraCanSee) {
    cv::Mat grey(60, 60, CV_8UC3, cv::Scalar::all(100));
    EXPECT_GT(LaserPointer::drawDot(grey, {30.f, 30.f}, 2.0, 1.0), 400.0) << "155 + 155 + 155 max";
    cv::Mat clipped(60, 60, CV_8UC3, cv::Scalar::all(255));
    EXPECT_EQ(LaserPointer::drawDot(clipped, {30.f, 30.f}, 2.0, 1.0), 0.0)
        << "inside a clipped highlight the dot is drowned";
}

TEST(HandTremor, HasTheConfiguredSpreadAndMovesLittleBetweenFrames) {
    const HandTremor tremor(11, 0.12);
    const double sigma = 0.12 * CV_PI / 180.0;
    double sum2 = 0.0;
    double step2 = 0.0;
    const int frames = 30 * 600;  // ten minutes at 30 fps
    Eigen::Vector2d previous = tremor.offsetRad(0.0);
    for (int i = 1; i <= frames; ++i) {
        const Eigen::Vector2d now = tremor.offsetRad(i / 30.0);
        sum2 += now.squaredNorm() / 2.0;
        step2 += (now - previous).squaredNorm() / 2.0;
        previous = now;
    }
    EXPECT_NEAR(std::sqrt(sum2 / frames), sigma, 0.15 * sigma);
    EXPECT_LT(std::sqrt(step2 / frames), 0.5 * sigma) << "smooth: frames move a little";
    EXPECT_GT(std::sqrt(step2 / frames), 0.01 * sigma) << "but they do move";
    EXPECT_EQ(HandTremor(11, 0.12).offsetRad(3.3), tremor.offsetRad(3.3));
    EXPECT_NE(HandTremor(12, 0.12).offsetRad(3.3), tremor.offsetRad(3.3));
    EXPECT_EQ(HandTremor(11, 0.0).offsetRad(3.3), Eigen::Vector2d::Zero());
}

TEST(LaserScript, VisitsEveryObjectOncePerCycleDwellingAndSometimesSwitchingOff) {
    Scene scene = flatScene(0.8);
    for (int id = 1; id <= 4; ++id) {
        scene.objects.push_back(placed(id, boxMesh(0.05f, 0.05f, 0.05f), 0.1 * id - 0.25, 0.1));
    }
    const LaserScriptSettings settings{10, 20, 5};
    const LaserScript script(scene, settings, 3);
    ASSERT_EQ(script.visitFrames(), 35u);
    std::vector<int> visited;
    int offFrames = 0;
    for (std::uint64_t visit = 0; visit < 40; ++visit) {
        const std::uint64_t first = visit * 35;
        const LaserAim sweep = script.aimAt(first);
        EXPECT_TRUE(sweep.on);
        EXPECT_EQ(sweep.intendedObjectId, 0) << "sweeping between objects";
        const LaserAim dwell = script.aimAt(first + 15);
        EXPECT_TRUE(dwell.on);
        ASSERT_GE(dwell.intendedObjectId, 1);
        visited.push_back(dwell.intendedObjectId);
        const LaserAim end = script.aimAt(first + 34);
        offFrames += end.on ? 0 : 1;
        // Dwelling aims at the middle of the object's box.
        const SceneObject& object = scene.objects[dwell.intendedObjectId - 1];
        const Eigen::Vector3d centre =
            object.worldFromObject.translation() + Eigen::Vector3d(0, 0, 0.025);
        EXPECT_NEAR((dwell.targetWorld - centre).norm(), 0.0, 1e-6);
        // The sweep ends on the object it dwells on.
        EXPECT_NEAR((script.aimAt(first + 9).targetWorld - centre).norm(), 0.0, 1e-6);
    }
    for (std::size_t cycle = 0; cycle < 10; ++cycle) {
        const std::set<int> ids(visited.begin() + cycle * 4, visited.begin() + cycle * 4 + 4);
        EXPECT_EQ(ids.size(), 4u) << "cycle " << cycle << " visits each object once";
    }
    for (std::size_t i = 1; i < visited.size(); ++i) EXPECT_NE(visited[i], visited[i - 1]);
    EXPECT_GT(offFrames, 3) << "some dwells end switched off";
    EXPECT_LT(offFrames, 30) << "most do not";

    const LaserScript same(scene, settings, 3);
    const LaserScript other(scene, settings, 4);
    int differences = 0;
    for (std::uint64_t i = 0; i < 35 * 40; i += 7) {
        EXPECT_EQ(same.aimAt(i).targetWorld, script.aimAt(i).targetWorld);
        differences += other.aimAt(i).targetWorld != script.aimAt(i).targetWorld ? 1 : 0;
    }
    EXPECT_GT(differences, 0) << "another seed, another order";
}
