#include <memory>

#include <gtest/gtest.h>

#include "eval/PoseBenchmark.h"
#include "pose/TemplateCapture.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "sim/SimulatedTurntable.h"

using namespace lasergrasp::core;

namespace {

int idOf(const Scene& scene, ObjectKind kind) {
    for (const auto& o : scene.objects) {
        if (o.kind == kind) return o.id;
    }
    return -1;
}

}  // namespace

TEST(PipelinePose, TheLockedObjectGetsItsPoseFromTheLoadedLibraries) {
    const Scene scene = demoScene();
    const ParameterSet params;
    Pipeline pipeline(params);
    for (const ObjectKind kind : {ObjectKind::Banana, ObjectKind::Mouse}) {
        SimulatedTurntable turntable(scene, idOf(scene, kind), params);
        pipeline.addTemplateLibrary(std::make_shared<const TemplateLibrary>(
            captureTemplates(turntable, kindName(kind), kind, 6, params)));
    }
    ASSERT_EQ(pipeline.poseStage().libraries().size(), 2u);

    SimulatedSource source(scene, params, false);
    const auto first = source.grabWithTruth();
    ASSERT_TRUE(first);
    const auto interior = interiorPixels(first->truth, idOf(scene, ObjectKind::Banana));
    ASSERT_FALSE(interior.empty());
    source.aimLaserAt(interior[interior.size() / 2]);
    std::shared_ptr<const PoseResult> pose;
    for (int i = 0; i < 20 && !pose; ++i) {
        pose = pipeline.process(std::make_shared<const Frame>(*source.grab())).pose;
    }
    ASSERT_TRUE(pose) << "no pose within 20 frames";
    EXPECT_EQ(pose->library, "banana");  // the VFH nearest of the two libraries
    ASSERT_TRUE(pose->estimate.found) << pose->estimate.status;
    EXPECT_TRUE(pose->estimate.good) << pose->estimate.status;
    ASSERT_TRUE(pose->matchedTemplate);
    // The banana lies where its templates were captured: the pose is the identity.
    const Eigen::Vector3f shift = pose->estimate.targetFromInitial.block<3, 1>(0, 3);
    EXPECT_LT(shift.norm(), 0.002f);
    const Eigen::Isometry3d motion(pose->estimate.targetFromInitial.cast<double>());
    EXPECT_LT(poseError(motion, Eigen::Isometry3d::Identity()).degrees, 2.0);
    // While the object stays, the next frame reuses the estimate instead of running it again.
    const auto again = pipeline.process(std::make_shared<const Frame>(*source.grab())).pose;
    EXPECT_EQ(again, pose);
}
