#include <cmath>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/ClusterPixels.h"
#include "pipeline/PoseBenchmark.h"
#include "pipeline/TemplateCapture.h"
#include "pose/PoseEstimator.h"
#include "sim/SceneLoader.h"

using namespace lasergrasp::core;

namespace {

/// A 6-view library of the demo scene's object of `kind` and its simulated turntable.
struct Library {
    explicit Library(ObjectKind kind)
        : scene(demoScene()),
          turntable(scene, idOf(scene, kind), ParameterSet()),
          library(captureTemplates(turntable, kindName(kind), kind, 6, ParameterSet())) {}

    static int idOf(const Scene& scene, ObjectKind kind) {
        for (const auto& o : scene.objects) {
            if (o.kind == kind) return o.id;
        }
        return -1;
    }

    /// The object's points at full resolution after `motion`, with fresh noise.
    CloudXYZRGBConstPtr target(const Eigen::Isometry3d& motion) {
        const Frame frame = turntable.frame(motion, 1000);
        const TabletopSegmentation s = TabletopSegmenter(ParameterSet()).segment(frame);
        return clusterPointsAtFullResolution(frame, s, 0, ParameterSet());
    }

    /// The estimate in the turntable frame.
    Eigen::Isometry3d inTurntableFrame(const PoseEstimate& e) const {
        return Eigen::Isometry3d(library.cameraFromTurntable.inverse() *
                                 Eigen::Isometry3d(e.targetFromInitial.cast<double>()) *
                                 library.cameraFromTurntable);
    }

    Scene scene;
    SimulatedTurntable turntable;
    TemplateLibrary library;
};

}  // namespace

TEST(PoseEstimator, OursRecoversThePapersTransformOfTheBanana) {
    Library banana(ObjectKind::Banana);
    const Eigen::Isometry3d truth = paperProtocolMotion();
    const PoseEstimate e = estimatePose(banana.library, *banana.target(truth),
                                        PoseMethod::VfhModelIcp, ParameterSet());
    ASSERT_TRUE(e.found) << e.status;
    EXPECT_TRUE(e.good) << e.status;
    const Eigen::Isometry3d estimated = banana.inTurntableFrame(e);
    const PoseError error = poseError(estimated, truth);
    EXPECT_LT(error.degrees, 1.0) << e.status;
    EXPECT_LT(error.translationM, 0.0015) << e.status;
    // Template X is the one nearest the estimated turn (45 deg: 0 or 60 deg), and the result
    // takes it onto the target.
    EXPECT_TRUE(e.templateIndex == 0 || e.templateIndex == 1) << e.templateIndex;
    EXPECT_GT(e.confidence, 0.6);
    EXPECT_EQ(e.coarse.distances.size(), 6u);
}

TEST(PoseEstimator, VfhAloneIsOneTemplateStepOffAndSaysSo) {
    Library banana(ObjectKind::Banana);
    const Eigen::Isometry3d truth = paperProtocolMotion();
    const PoseEstimate e =
        estimatePose(banana.library, *banana.target(truth), PoseMethod::VfhOnly, ParameterSet());
    ASSERT_TRUE(e.found) << e.status;
    const double error = poseError(banana.inTurntableFrame(e), truth).degrees;
    EXPECT_NEAR(error, 15.0, 3.0);  // the nearest template is 60 deg, the truth 45 deg
}

TEST(PoseEstimator, BadInputIsReportedNotThrown) {
    Library ball(ObjectKind::Ball);
    for (const PoseMethod method : allPoseMethods()) {
        const PoseEstimate e = estimatePose(ball.library, CloudXYZRGB(), method, ParameterSet());
        EXPECT_FALSE(e.found) << poseMethodName(method);
        EXPECT_FALSE(e.status.empty()) << poseMethodName(method);
    }
    TemplateLibrary empty;
    empty.name = "nothing";
    const PoseEstimate e = estimatePose(empty, *ball.target(paperProtocolMotion()),
                                        PoseMethod::VfhModelIcp, ParameterSet());
    EXPECT_FALSE(e.found);
    EXPECT_EQ(e.status, "the library 'nothing' has no templates");
}

TEST(PoseEstimator, MethodNamesRoundTripAndAreThePoseMethodChoices) {
    std::vector<std::string> names;
    for (const PoseMethod m : allPoseMethods()) {
        names.push_back(poseMethodName(m));
        EXPECT_EQ(poseMethodFromName(names.back()), m);
    }
    EXPECT_EQ(parameterSpec("pose.method").choices, names);
    EXPECT_FALSE(poseMethodFromName("icp-only"));
}
