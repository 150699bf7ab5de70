#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eval/PoseBenchmark.h"
#include "sim/MeshSymmetry.h"
#include "sim/ProceduralMeshes.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedTurntable.h"

using namespace lasergrasp::core;

namespace {

Eigen::Isometry3d rotation(const Eigen::Vector3d& axis, double deg) {
    return Eigen::Isometry3d(Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()));
}

MeshSymmetry turnsAboutZ(int n) {
    MeshSymmetry s;
    s.turnsAboutZ = n;
    return s;
}

}  // namespace

TEST(PoseBenchmark, RotationErrorIsThePapersFrobeniusRatio) {
    // ||I - Rz(90)||_F = sqrt(4 - 4 cos 90) = 2 and ||I||_F = sqrt(3).
    const PoseError e = poseError(Eigen::Isometry3d::Identity(), rotation({0, 0, 1}, 90.0));
    EXPECT_NEAR(e.frobeniusRatio, 2.0 / std::sqrt(3.0), 1e-9);
    EXPECT_NEAR(e.degrees, 90.0, 1e-9);
    EXPECT_NEAR(poseError(rotation({1, 2, 3}, 30.0), rotation({1, 2, 3}, 30.0)).degrees, 0.0, 1e-6);
    const Eigen::Isometry3d shifted(Eigen::Translation3d(0.003, 0.004, 0.0));
    EXPECT_NEAR(poseError(shifted, Eigen::Isometry3d::Identity()).translationM, 0.005, 1e-12);
}

TEST(PoseBenchmark, ABodyOfRevolutionIsNotBlamedForItsTurnButForItsTilt) {
    const Eigen::Isometry3d truth = rotation({0, 0, 1}, 45.0);
    EXPECT_NEAR(poseError(rotation({0, 0, 1}, 170.0), truth, turnsAboutZ(0)).degrees, 0.0, 1e-6);
    const Eigen::Isometry3d tilted = rotation({0, 0, 1}, 100.0) * rotation({1, 0, 0}, 10.0);
    EXPECT_NEAR(poseError(tilted, truth, turnsAboutZ(0)).degrees, 10.0, 1e-6);
    EXPECT_GT(poseError(tilted, truth).degrees, 50.0);
}

TEST(PoseBenchmark, AHalfTurnSymmetryForgivesHalfTurnsOnly) {
    const Eigen::Isometry3d truth = rotation({0, 0, 1}, 30.0) * rotation({1, 0, 0}, 4.0);
    const Eigen::Isometry3d flipped = truth * rotation({0, 0, 1}, 180.0);
    EXPECT_NEAR(poseError(flipped, truth, turnsAboutZ(2)).degrees, 0.0, 1e-6);
    EXPECT_NEAR(poseError(flipped, truth).degrees, 180.0, 1e-6);
    const Eigen::Isometry3d quarter = truth * rotation({0, 0, 1}, 90.0);
    EXPECT_NEAR(poseError(quarter, truth, turnsAboutZ(2)).degrees, 90.0, 1e-6);
}

TEST(PoseBenchmark, ASphereIsBlamedForItsCentreAlone) {
    MeshSymmetry sphere = turnsAboutZ(0);
    sphere.sphereCentre = Eigen::Vector3d(0.0, 0.0, 0.03);
    // Tilted 5 deg about its base: the centre moves 2.6 mm sideways.
    const Eigen::Isometry3d truth = rotation({1, 0, 0}, 5.0);
    const Eigen::Isometry3d upright(
        Eigen::Translation3d(truth * *sphere.sphereCentre - *sphere.sphereCentre));
    const PoseError e = poseError(upright, truth, sphere);
    EXPECT_NEAR(e.degrees, 0.0, 1e-9);
    EXPECT_NEAR(e.translationM, 0.0, 1e-12);
    EXPECT_NEAR(poseError(Eigen::Isometry3d::Identity(), truth, sphere).translationM,
                2.0 * 0.03 * std::sin(2.5 * M_PI / 180.0), 1e-9);  // the chord
    EXPECT_NEAR(poseError(upright, truth).degrees, 5.0, 1e-9);
}

TEST(PoseBenchmark, TheSymmetriesOfTheSimulatedObjects) {
    const MeshSymmetry ball = meshSymmetry(makeObjectMesh(ObjectKind::Ball));
    ASSERT_TRUE(ball.sphereCentre);
    EXPECT_NEAR(ball.sphereCentre->z(), 0.0325, 0.001);
    const MeshSymmetry orange = meshSymmetry(makeObjectMesh(ObjectKind::Orange));
    EXPECT_TRUE(orange.bodyOfRevolution());
    EXPECT_FALSE(orange.sphereCentre) << "flattened at the poles";
    // The toy robot's back is its front.
    EXPECT_EQ(meshSymmetry(makeObjectMesh(ObjectKind::Toy)).name(), "half turn");
    for (const ObjectKind kind : {ObjectKind::Cup, ObjectKind::Banana, ObjectKind::Fork,
                                  ObjectKind::Mouse, ObjectKind::Spoon}) {
        EXPECT_EQ(meshSymmetry(makeObjectMesh(kind)).name(), "none") << kindName(kind);
    }
    EXPECT_EQ(meshSymmetry(Mesh()).name(), "none");
}

TEST(PoseBenchmark, ThePaperProtocolAndRandomMotions) {
    const Eigen::Isometry3d paper = paperProtocolMotion();
    EXPECT_TRUE(paper.translation().isApprox(Eigen::Vector3d(0.010, 0.010, 0.0)));
    EXPECT_NEAR(Eigen::AngleAxisd(paper.linear()).angle(), M_PI / 4, 1e-12);
    const Mesh fork = makeObjectMesh(ObjectKind::Fork);
    EXPECT_TRUE(randomMotion(3, 7, fork).isApprox(randomMotion(3, 7, fork)));
    EXPECT_FALSE(randomMotion(3, 7, fork).isApprox(randomMotion(3, 8, fork)));
    int lifted = 0;
    for (int i = 0; i < 50; ++i) {
        const Eigen::Isometry3d m = randomMotion(1, i, fork);
        EXPECT_LE(m.translation().head<2>().cwiseAbs().maxCoeff(), 0.03);
        // Tilts of at most 5 deg about x and y each keep the object's axis within ~7.1 deg.
        EXPECT_LE(std::acos(m.linear()(2, 2)), 7.1 * M_PI / 180.0);
        // The tilted fork rests on the table by its lowest point: none below, one on it.
        double lowest = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3f& v : fork.vertices)
            lowest = std::min(lowest, (m * v.cast<double>()).z());
        EXPECT_NEAR(lowest, 0.0, 1e-9);
        if (m.translation().z() > 0.005) ++lifted;
    }
    // Tilted about its handle's end, the fork's tines would sink by up to 1.5 cm.
    EXPECT_GT(lifted, 5);
}

TEST(PoseBenchmark, TheCameraJitterTurnsAboutThePivotAndShiftsByTheGivenAmounts) {
    const Scene scene = demoScene();
    const Eigen::Vector3d pivot = scene.objects.front().worldFromObject.translation();
    for (int i = 0; i < 20; ++i) {
        const Eigen::Isometry3d moved =
            cameraJitter(4, i, 10.0, 0.05, pivot, scene.worldFromCamera);
        const Eigen::Isometry3d change = moved * scene.worldFromCamera.inverse();
        EXPECT_NEAR(Eigen::AngleAxisd(change.linear()).angle(), 10.0 * M_PI / 180.0, 1e-9);
        // Turned about the pivot, which then moves by the shift alone.
        EXPECT_NEAR((change * pivot - pivot).norm(), 0.05, 1e-9);
    }
    EXPECT_TRUE(cameraJitter(4, 2, 10.0, 0.05, pivot, scene.worldFromCamera)
                    .isApprox(cameraJitter(4, 2, 10.0, 0.05, pivot, scene.worldFromCamera)));
    EXPECT_FALSE(cameraJitter(4, 2, 10.0, 0.05, pivot, scene.worldFromCamera)
                     .isApprox(cameraJitter(4, 3, 10.0, 0.05, pivot, scene.worldFromCamera)));
    EXPECT_TRUE(
        cameraJitter(4, 2, 0.0, 0.0, pivot, scene.worldFromCamera).isApprox(scene.worldFromCamera));
}

TEST(PoseBenchmark, ATurnKeepingTheCupsHandleOutOfSightIsForgivenOneShowingItIsNot) {
    const Scene scene = demoScene();
    int cup = -1;
    for (const auto& o : scene.objects) {
        if (o.kind == ObjectKind::Cup) cup = o.id;
    }
    const SimulatedTurntable turntable(scene, cup, ParameterSet());
    const Eigen::Isometry3d truth = paperProtocolMotion();  // the handle behind the cup
    const RenderOutput view = turntable.idealRender(truth);
    const auto turned = [&](double deg) {
        return truth * Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ());
    };
    const auto hidden = unseenTurnOfTruth(turntable, view, truth, turned(25.0));
    ASSERT_TRUE(hidden.has_value());
    EXPECT_LT(poseError(turned(25.0), *hidden).degrees, 0.01);
    // Half a turn brings the handle to the front, a quarter turn back to the side.
    EXPECT_FALSE(unseenTurnOfTruth(turntable, view, truth, turned(180.0)).has_value());
    EXPECT_FALSE(unseenTurnOfTruth(turntable, view, truth, turned(-90.0)).has_value());
    // The fork shows every turn.
    int fork = -1;
    for (const auto& o : scene.objects) {
        if (o.kind == ObjectKind::Fork) fork = o.id;
    }
    const SimulatedTurntable forks(scene, fork, ParameterSet());
    EXPECT_FALSE(
        unseenTurnOfTruth(forks, forks.idealRender(truth), truth, turned(10.0)).has_value());
}

TEST(PoseBenchmark, ReportsEveryMethodAndTheTables) {
    PoseBenchOptions options;
    options.objects = {ObjectKind::Mouse};
    options.repeats = 1;
    options.methods = {PoseMethod::VfhOnly, PoseMethod::VfhModelIcp};
    const PoseBenchReport report = runPoseBenchmark(options, ParameterSet());
    const auto json = nlohmann::json::parse(report.json);
    EXPECT_EQ(json["default"], "vfh+model-icp");
    EXPECT_EQ(json["poses"], "paper");
    const auto& ours = json["methods"]["vfh+model-icp"];
    EXPECT_LT(ours["E_r"].get<double>(), 0.03);
    EXPECT_LT(ours["P_r_mm"].get<double>(), 1.5);
    EXPECT_EQ(ours["success_rate"], 1.0);
    EXPECT_TRUE(ours["objects"]["mouse"].contains("euler_deg_mean"));
    // Each estimate against its truth: the paper's 45 deg and (10, 10, 0) mm.
    // The forgiving figures never score worse than the strict headline.
    EXPECT_LE(ours["E_r_visible"].get<double>(), ours["E_r"].get<double>());
    EXPECT_GE(ours["success_rate_visible"].get<double>(), ours["success_rate"].get<double>());
    // The library's own check of how well the free fit tells the mouse's tilt: under the
    // limit (pose.model.max_tilt_error_deg), so the mouse's tilt is refined by the free fit.
    EXPECT_LT(ours["objects"]["mouse"]["free_fit_tilt_error_deg"].get<double>(),
              ParameterSet().get(param::pose_model_max_tilt_error_deg));
    const auto& estimates = ours["objects"]["mouse"]["estimates"];
    ASSERT_EQ(estimates.size(), 1u);
    EXPECT_NEAR(estimates[0]["truth_euler_deg"][2].get<double>(), 45.0, 1e-6);
    EXPECT_NEAR(estimates[0]["truth_translation_mm"][0].get<double>(), 10.0, 1e-6);
    EXPECT_NEAR(estimates[0]["euler_deg"][2].get<double>(), 45.0, 5.0);
    EXPECT_EQ(estimates[0]["success"], true);
    // VFH alone is one template step (60 deg) from the truth at best: 15 deg off here.
    EXPECT_GT(json["methods"]["vfh"]["rotation_error_deg_p50"].get<double>(), 10.0);
    EXPECT_NE(report.markdown.find("| mouse |"), std::string::npos) << report.markdown;
    EXPECT_NE(report.markdown.find("### vfh+model-icp"), std::string::npos);
}

TEST(PoseBenchmark, AMovedCameraIsScoredInItsOwnFrame) {
    PoseBenchOptions options;
    options.objects = {ObjectKind::Mouse};
    options.repeats = 1;
    options.methods = {PoseMethod::VfhModelIcp};
    options.cameraJitterDeg = 10.0;
    options.cameraJitterM = 0.05;
    const PoseBenchReport report = runPoseBenchmark(options, ParameterSet());
    const auto json = nlohmann::json::parse(report.json);
    EXPECT_EQ(json["camera_jitter"]["deg"], 10.0);
    EXPECT_NEAR(json["camera_jitter"]["mm"].get<double>(), 50.0, 1e-9);
    // The truth is the same motion on the table however the camera moved: a wrong frame for
    // either camera would show as a 10 deg error.
    const auto& estimate = json["methods"]["vfh+model-icp"]["objects"]["mouse"]["estimates"][0];
    EXPECT_NEAR(estimate["truth_euler_deg"][2].get<double>(), 45.0, 1e-6);
    EXPECT_EQ(estimate["success"], true) << estimate.dump();
    EXPECT_NE(report.markdown.find("the camera moved by 10.0 deg and 50 mm"), std::string::npos)
        << report.markdown;
}

TEST(PoseBenchmark, AGivenLibraryIsReadInsteadOfACapture) {
    PoseBenchOptions options;
    options.objects = {ObjectKind::Mouse};
    options.repeats = 1;
    options.methods = {PoseMethod::VfhModelIcp};
    options.libraryDirs = {"/nonexistent/mouse-library"};
    try {
        runPoseBenchmark(options, ParameterSet());
        FAIL() << "a missing library was not read";
    } catch (const TemplateLibraryError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/mouse-library"), std::string::npos)
            << e.what();
    }
}
