#include <algorithm>
#include <filesystem>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "eval/GraspTrials.h"
#include "eval/PoseBenchmark.h"
#include "grasp/ArmMount.h"
#include "pose/TemplateCapture.h"
#include "runtime/GraspStage.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedArm.h"
#include "sim/SimulatedArmSetup.h"
#include "sim/SimulatedSource.h"
#include "sim/SimulatedTurntable.h"

using namespace lasergrasp::core;

namespace {

/// A top-down end effector at `position` (world), the thumb's side toward +y.
Eigen::Isometry3d topDown(const Eigen::Vector3d& position) {
    return topDownHand(position, 0.5 * 3.14159265358979323846);
}

class GraspStageTest : public ::testing::Test {
protected:
    void SetUp() override {
        for (const SceneObject& o : scene_.objects) {
            if (o.kind == ObjectKind::Cup) cup_ = o;
        }
        TemplateLibrary library;
        library.name = "cup";
        library.kind = ObjectKind::Cup;
        library.cameraFromTurntable = cameraFromWorld() * cup_.worldFromObject;
        untaught_ = std::make_shared<const TemplateLibrary>(library);
        ArmSetup setup;
        setup.driver = arm_;
        setup.cameraFromArmBase = cameraFromArmBase(scene_);
        stage_ = std::make_unique<GraspStage>(setup, ParameterSet());
    }

    Eigen::Isometry3d cameraFromWorld() const { return scene_.worldFromCamera.inverse(); }

    /// The object moved by worldMotion (world frame) as the pose stage reports it: a transform
    /// of the camera frame taking the initial template onto the object.
    Eigen::Matrix4f targetFromInitial(const Eigen::Isometry3d& worldMotion) const {
        return (cameraFromWorld() * worldMotion * scene_.worldFromCamera).matrix().cast<float>();
    }

    /// The result of the pipeline's earlier stages at time t: the lock, the table and the cup's
    /// cluster, and a pose when given.
    FrameResult frameAt(double t, bool locked, std::shared_ptr<const PoseResult> pose) const {
        auto frame = std::make_shared<Frame>();
        frame->timestampS = t;
        FrameResult result;
        result.frame = frame;
        result.lock.locked = locked;
        auto segmentation = std::make_shared<TabletopSegmentation>();
        const Eigen::Vector3d normal = cameraFromWorld().linear().col(2);
        const Eigen::Vector3d point = cameraFromWorld().translation();
        segmentation->planeFound = true;
        segmentation->plane =
            Eigen::Vector4d(normal.x(), normal.y(), normal.z(), -normal.dot(point)).cast<float>();
        ObjectCluster cluster;
        cluster.centroid = (cameraFromWorld() * cup_.worldFromObject.translation()).cast<float>();
        segmentation->clusters.push_back(cluster);
        result.segmentation = segmentation;
        result.determination.cluster = locked ? 0 : -1;
        result.pose = std::move(pose);
        return result;
    }

    /// A block of points 8 cm wide around the cup's middle (camera frame): the cup's own cloud,
    /// or a neighbour's that stands where the hand goes.
    CloudXYZRGBConstPtr blockAtTheCup() const {
        auto cloud = std::make_shared<CloudXYZRGB>();
        const Eigen::Vector3d middle = cup_.worldFromObject * Eigen::Vector3d(0.0, 0.0, 0.05);
        for (int i = -8; i <= 8; ++i) {
            for (int j = -8; j <= 8; ++j) {
                for (int k = -8; k <= 8; ++k) {
                    pcl::PointXYZRGB p;
                    p.getVector3fMap() =
                        (cameraFromWorld() * (middle + 0.005 * Eigen::Vector3d(i, j, k)))
                            .cast<float>();
                    cloud->push_back(p);
                }
            }
        }
        return cloud;
    }

    /// The frame with these clouds as its clusters' (cluster 0 is the cup's, the locked one).
    static FrameResult withClouds(FrameResult frame,
                                  const std::vector<CloudXYZRGBConstPtr>& clouds) {
        auto segmentation = std::make_shared<TabletopSegmentation>(*frame.segmentation);
        segmentation->clusters.resize(std::max(segmentation->clusters.size(), clouds.size()));
        for (std::size_t k = 0; k < clouds.size(); ++k) segmentation->clusters[k].cloud = clouds[k];
        frame.segmentation = segmentation;
        return frame;
    }

    std::shared_ptr<const PoseResult> poseOf(const Eigen::Matrix4f& targetFromInitial,
                                             bool good = true) const {
        auto pose = std::make_shared<PoseResult>();
        pose->library = "cup";
        pose->estimate.found = true;
        pose->estimate.good = good;
        pose->estimate.targetFromInitial = targetFromInitial;
        pose->estimate.status = good ? "cup: fine" : "poor fit: 40% inliers";
        return pose;
    }

    /// Puts the hand top-down over the cup, palm 3 cm above its rim.
    void handOverTheCup() {
        const Eigen::Isometry3d hand = topDown(cup_.worldFromObject.translation() +
                                               Eigen::Vector3d(0.0, 0.0, 0.10 + 0.03 - 0.039));
        const IkResult ik = arm_->kinematics().inverseKinematics(
            scene_.worldFromArmBase.inverse() * hand, homePose());
        ASSERT_TRUE(ik.ok) << ik.status;
        ASSERT_TRUE(arm_->resetTo(ArmState{ik.joints, {}}).accepted);
    }

    const Scene scene_ = demoScene();
    SceneObject cup_;
    std::shared_ptr<SimulatedArm> arm_ = std::make_shared<SimulatedArm>();
    std::unique_ptr<GraspStage> stage_;
    std::shared_ptr<const TemplateLibrary> untaught_;
};

}  // namespace

TEST_F(GraspStageTest, SaysWhyTeachingAndExecutingAreNotAvailable) {
    const Eigen::Matrix4f still = Eigen::Matrix4f::Identity();
    auto r = stage_->update(frameAt(0.0, false, nullptr), {untaught_});
    EXPECT_FALSE(r->canTeach);
    EXPECT_EQ(r->teachUnavailable, "no object locked");
    EXPECT_EQ(r->executeUnavailable, "no object locked");
    EXPECT_EQ(r->planStatus, "no object locked");
    EXPECT_FALSE(r->plan.has_value());
    EXPECT_EQ(r->arm.joints.q, homePose().q);
    EXPECT_EQ(r->phase, GraspPhase::Idle);

    r = stage_->update(frameAt(0.1, true, nullptr), {untaught_});
    EXPECT_EQ(r->teachUnavailable, "no pose for the locked object");
    EXPECT_EQ(r->executeUnavailable, "no pose for the locked object");

    r = stage_->update(frameAt(0.2, true, poseOf(still, false)), {untaught_});
    EXPECT_EQ(r->teachUnavailable, "the locked object's pose is a poor fit: poor fit: 40% inliers");

    r = stage_->update(frameAt(0.3, true, poseOf(still)), {untaught_});
    EXPECT_TRUE(r->canTeach) << r->teachUnavailable;
    EXPECT_FALSE(r->canExecute);
    EXPECT_EQ(r->executeUnavailable, "no taught grasp for 'cup': teach one first");
    EXPECT_THROW(stage_->execute(), std::runtime_error);

    handOverTheCup();
    stage_->update(frameAt(0.4, true, poseOf(still)), {untaught_});
    const auto taught = std::make_shared<const TemplateLibrary>(stage_->taughtLibrary({untaught_}));
    ASSERT_TRUE(taught->turntableFromGrasp.has_value());
    ASSERT_TRUE(arm_->resetTo(ArmState{homePose(), {}}).accepted);

    // 1.5 m away along the table: beyond the arm's reach.
    const Eigen::Isometry3d away(Eigen::Translation3d(0.0, 1.5, 0.0));
    r = stage_->update(frameAt(0.5, true, poseOf(targetFromInitial(away))), {taught});
    EXPECT_FALSE(r->canExecute);
    EXPECT_EQ(r->executeUnavailable, "not feasible: out of reach");
    ASSERT_TRUE(r->plan.has_value());
    EXPECT_EQ(r->planStatus.rfind("not feasible: out of reach (", 0), 0) << r->planStatus;

    r = stage_->update(frameAt(0.6, true, poseOf(still)), {taught});
    EXPECT_TRUE(r->canExecute) << r->executeUnavailable;
    EXPECT_EQ(r->planStatus.rfind("feasible: clear of the table by ", 0), 0) << r->planStatus;

    JogCommand up;
    up.translationM = Eigen::Vector3d(0.0, 0.0, 0.02);
    stage_->jog(up);
    r = stage_->update(frameAt(0.7, true, poseOf(still)), {taught});
    EXPECT_TRUE(r->armMoving);
    EXPECT_EQ(r->teachUnavailable, "the arm is moving");
    EXPECT_EQ(r->executeUnavailable, "the arm is moving");
    EXPECT_THROW(stage_->execute(), std::runtime_error);

    // Once the jog ends the stage plans from where the arm stopped, and the grasp can run.
    for (int f = 0; f < 40 && r->armMoving; ++f) {
        r = stage_->update(frameAt(0.8 + 0.1 * f, true, poseOf(still)), {taught});
    }
    ASSERT_TRUE(r->canExecute) << r->executeUnavailable;
    stage_->execute();
    r = stage_->update(frameAt(5.0, true, poseOf(still)), {taught});
    EXPECT_EQ(r->phase, GraspPhase::ToPregrasp);
    EXPECT_EQ(r->executeUnavailable, "the arm is executing a grasp");
    EXPECT_THROW(stage_->jog(up), std::runtime_error);
    stage_->stop();
    r = stage_->update(frameAt(5.1, true, poseOf(still)), {taught});
    EXPECT_EQ(r->phase, GraspPhase::Stopped);
    EXPECT_EQ(r->armFault, "stopped by the user");
}

TEST_F(GraspStageTest, ATaughtGraspFollowsTheObjectsMotion) {
    handOverTheCup();
    const Eigen::Isometry3d cameraFromHand =
        cameraFromArmBase(scene_) * arm_->kinematics().forwardKinematics(arm_->state().joints);
    stage_->update(frameAt(0.0, true, poseOf(Eigen::Matrix4f::Identity())), {untaught_});
    const auto taught = std::make_shared<const TemplateLibrary>(stage_->taughtLibrary({untaught_}));
    ASSERT_TRUE(arm_->resetTo(ArmState{homePose(), {}}).accepted);

    // The cup moved on the table: 4 cm, -3 cm and turned by 40 degrees about its axis.
    const Eigen::Isometry3d worldFromMoved = Eigen::Translation3d(0.04, -0.03, 0.0) *
                                             cup_.worldFromObject *
                                             Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
    const Eigen::Isometry3d motion = worldFromMoved * cup_.worldFromObject.inverse();
    const auto r = stage_->update(frameAt(0.1, true, poseOf(targetFromInitial(motion))), {taught});
    ASSERT_TRUE(r->plan.has_value());
    ASSERT_TRUE(r->plan->feasible) << r->plan->reason << ": " << r->plan->detail;
    const Eigen::Isometry3d planned = r->cameraFromArmBase * r->plan->grasp;
    const Eigen::Isometry3d expected =
        cameraFromWorld() * motion * scene_.worldFromCamera * cameraFromHand;
    EXPECT_LT((planned.translation() - expected.translation()).norm(), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(planned.linear().transpose() * expected.linear()).angle(), 1e-3);
    // And it moved with the cup: the taught hand was 4 cm + 3 cm off the new grasp.
    EXPECT_GT((planned.translation() - cameraFromHand.translation()).norm(), 0.045);
}

TEST(PipelineGrasp, TheWholePipelineFillsTheGraspAndTeachesIntoTheLibraryFolder) {
    Scene scene = demoScene();
    std::vector<SceneObject> cupOnly;
    for (const SceneObject& o : scene.objects) {
        if (o.kind == ObjectKind::Cup) cupOnly.push_back(o);
    }
    scene.objects = cupOnly;
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() /
        ("lasergrasp-grasp-test-" + std::to_string(std::random_device{}()));
    ParameterSet params;
    params.set(param::pose_library_dir, dir.string());
    SimulatedSource source(scene, params, false);
    Pipeline pipeline(params, simulatedArmSetup(source, params));
    SimulatedTurntable turntable(scene, cupOnly.front().id, params);
    pipeline.addTemplateLibrary(std::make_shared<const TemplateLibrary>(
        captureTemplates(turntable, "cup", ObjectKind::Cup, 3, params)));
    EXPECT_THROW(Pipeline(params).jogArm(JogCommand{}), std::logic_error);
    EXPECT_THROW(pipeline.teachGrasp(), std::runtime_error);  // nothing locked yet

    const auto first = source.grabWithTruth();
    ASSERT_TRUE(first);
    const auto interior = interiorPixels(first->truth, cupOnly.front().id);
    ASSERT_FALSE(interior.empty());
    source.aimLaserAt(interior[interior.size() / 2]);
    FrameResult result = pipeline.process(std::make_shared<const Frame>(first->frame));
    ASSERT_TRUE(result.grasp);
    EXPECT_EQ(result.grasp->teachUnavailable, "no object locked");
    EXPECT_TRUE(std::any_of(result.timings.begin(), result.timings.end(),
                            [](const StageTiming& t) { return t.stage == "grasp"; }));
    for (int i = 0; i < 15 && !result.grasp->canTeach; ++i) {
        result = pipeline.process(std::make_shared<const Frame>(*source.grab()));
    }
    ASSERT_TRUE(result.grasp->canTeach) << result.grasp->teachUnavailable;
    EXPECT_EQ(result.grasp->executeUnavailable, "no taught grasp for 'cup': teach one first");
    const std::string message = pipeline.teachGrasp();
    EXPECT_EQ(message, "taught grasp saved for 'cup' in " + (dir / "cup").string());
    EXPECT_TRUE(loadTemplateLibrary((dir / "cup").string()).turntableFromGrasp.has_value());
    result = pipeline.process(std::make_shared<const Frame>(*source.grab()));
    EXPECT_NE(result.grasp->executeUnavailable.rfind("no taught grasp", 0), 0u)
        << result.grasp->executeUnavailable;
    std::filesystem::remove_all(dir);
}

TEST_F(GraspStageTest, TheOtherObjectsSeenAreObstaclesAndTheLockedOneIsNot) {
    handOverTheCup();
    const auto still = poseOf(Eigen::Matrix4f::Identity());
    stage_->update(frameAt(0.0, true, still), {untaught_});
    const auto taught = std::make_shared<const TemplateLibrary>(stage_->taughtLibrary({untaught_}));
    ASSERT_TRUE(arm_->resetTo(ArmState{homePose(), {}}).accepted);
    const CloudXYZRGBConstPtr block = blockAtTheCup();

    // The block as the cup's own points: the hand closes around it.
    auto r = stage_->update(withClouds(frameAt(0.1, true, still), {block}), {taught});
    EXPECT_TRUE(r->canExecute) << r->executeUnavailable;
    // The same block as a second object where the hand goes: the plan is refused, and says why.
    r = stage_->update(withClouds(frameAt(0.2, true, still), {nullptr, block}), {taught});
    EXPECT_FALSE(r->canExecute);
    EXPECT_EQ(r->executeUnavailable, "not feasible: collides with an observed object");
    EXPECT_NE(r->planStatus.find(" would touch an observed object at ("), std::string::npos)
        << r->planStatus;
    // Nothing locked: every object seen is an obstacle to the driver too, the cup's included.
    r = stage_->update(withClouds(frameAt(0.3, false, nullptr), {block}), {taught});
    ASSERT_NE(arm_->envelope().obstacles(), nullptr);
    EXPECT_GT(arm_->envelope().obstacles()->occupiedVoxels(), 100u);

    ParameterSet off;
    off.set(param::arm_collision_enabled, false);
    stage_->setParameters(off);
    r = stage_->update(withClouds(frameAt(0.4, true, still), {nullptr, block}), {taught});
    EXPECT_EQ(arm_->envelope().obstacles(), nullptr);
    EXPECT_TRUE(r->canExecute) << r->executeUnavailable;
}
