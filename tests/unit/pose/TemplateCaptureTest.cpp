#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "common/SceneError.h"
#include "pose/CoarseMatch.h"
#include "pose/TemplateCapture.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedTurntable.h"

using namespace lasergrasp::core;

namespace {

int demoObjectId(const Scene& scene, ObjectKind kind) {
    for (const auto& object : scene.objects) {
        if (object.kind == kind) return object.id;
    }
    return -1;
}

Eigen::Isometry3d turn(double deg) {
    return Eigen::Isometry3d(Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
}

}  // namespace

TEST(TemplateCapture, TakesKEquiangularViewsOfTheObjectOnTheAxis) {
    const Scene scene = demoScene();
    SimulatedTurntable turntable(scene, demoObjectId(scene, ObjectKind::Cup), ParameterSet());
    int calls = 0;
    const TemplateLibrary library = captureTemplates(turntable, "cup", ObjectKind::Cup, 6,
                                                     ParameterSet(), [&](int done, int k) {
                                                         EXPECT_EQ(done, ++calls);
                                                         EXPECT_EQ(k, 6);
                                                         return true;
                                                     });
    EXPECT_EQ(calls, 6);
    ASSERT_EQ(library.views.size(), 6u);
    EXPECT_EQ(library.k, 6);
    EXPECT_EQ(library.capture.source, "simulation: cup on the turntable");
    EXPECT_TRUE(library.cameraFromTurntable.isApprox(
        scene.worldFromCamera.inverse() * turntable.object().worldFromObject, 1e-9));
    for (int i = 0; i < 6; ++i) {
        const TemplateView& view = library.views[std::size_t(i)];
        EXPECT_EQ(view.index, i);
        EXPECT_NEAR(view.yawRad, 2.0 * M_PI * i / 6, 1e-12);
        ASSERT_TRUE(view.cloud);
        EXPECT_GT(view.cloud->size(), 300u) << "view " << i;
        EXPECT_TRUE(std::isfinite(view.vfh[0]));
    }
    // The clouds are different views, not one view six times.
    EXPECT_NE(library.views[0].cloud->size(), library.views[3].cloud->size());
}

TEST(TemplateCapture, VfhPicksTheTemplateOfAKnownTurn) {
    // The banana: no two of its views look alike (the toy's and the balls' do, see bench-pose).
    const Scene scene = demoScene();
    SimulatedTurntable turntable(scene, demoObjectId(scene, ObjectKind::Banana), ParameterSet());
    const TemplateLibrary library =
        captureTemplates(turntable, "banana", ObjectKind::Banana, 6, ParameterSet());
    std::vector<VfhDescriptor> templates;
    for (const auto& view : library.views) templates.push_back(view.vfh);
    for (int index = 0; index < 6; ++index) {
        const CapturedView target =
            captureView(turntable.frame(turn(60.0 * index + 5.0), 100 + index),
                        library.cameraFromTurntable, 0, 6, ParameterSet());
        ASSERT_TRUE(target.view) << target.status;
        const CoarseMatchResult match = matchVfh(target.view->vfh, templates);
        EXPECT_EQ(match.best, index) << match.status;
    }
}

TEST(TemplateCapture, CancellingStopsAfterTheCurrentView) {
    const Scene scene = demoScene();
    SimulatedTurntable turntable(scene, demoObjectId(scene, ObjectKind::Ball), ParameterSet());
    int calls = 0;
    try {
        captureTemplates(turntable, "ball", ObjectKind::Ball, 6, ParameterSet(),
                         [&](int, int) { return ++calls < 2; });
        FAIL() << "the capture was not cancelled";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "capture cancelled");
    }
    EXPECT_EQ(calls, 2);
}

TEST(TemplateCapture, AnObjectOffTheAxisIsNotCapturedAndTheStatusSaysWhy) {
    const Scene scene = demoScene();
    SimulatedTurntable turntable(scene, demoObjectId(scene, ObjectKind::Orange), ParameterSet());
    Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
    away.translate(Eigen::Vector3d(0.25, 0.0, 0.0));
    const CapturedView view = captureView(turntable.frame(away, 0), turntable.cameraFromTurntable(),
                                          1, 6, ParameterSet());
    EXPECT_FALSE(view.view);
    EXPECT_NE(view.status.find("view 2 of 6: no object within 80 mm of the turntable axis"),
              std::string::npos)
        << view.status;
}

TEST(TemplateCapture, AnUnknownObjectIsASceneError) {
    EXPECT_THROW(SimulatedTurntable(demoScene(), 99, ParameterSet()), SceneError);
}
