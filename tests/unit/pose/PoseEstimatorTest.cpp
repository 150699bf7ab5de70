#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/ClusterPixels.h"
#include "eval/PoseBenchmark.h"
#include "pose/PoseEstimator.h"
#include "pose/PoseStage.h"
#include "pose/TemplateCapture.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedTurntable.h"

using namespace lasergrasp::core;

namespace {

/// A k-view library of the demo scene's object of `kind` and its simulated turntable.
struct Library {
    /// `cloudParams`: the parameters its templates and targets are segmented with.
    explicit Library(ObjectKind kind, int k = 6, const ParameterSet& cloudParams = ParameterSet())
        : scene(demoScene()),
          segmentation(cloudParams),
          turntable(scene, idOf(scene, kind), cloudParams),
          library(captureTemplates(turntable, kindName(kind), kind, k, cloudParams)) {}

    static int idOf(const Scene& scene, ObjectKind kind) {
        for (const auto& o : scene.objects) {
            if (o.kind == kind) return o.id;
        }
        return -1;
    }

    /// The object's points at full resolution after `motion`, with the noise of frame `index`
    /// (bench-pose's repetition r is frame 1000 + r).
    CloudXYZRGBConstPtr target(const Eigen::Isometry3d& motion, int index = 1000) {
        const Frame frame = turntable.frame(motion, index);
        const TabletopSegmentation s = TabletopSegmenter(segmentation).segment(frame);
        return clusterPointsAtFullResolution(frame, s, 0, segmentation);
    }

    /// The library's model built with `params`, on first use for its normal radius (the one
    /// model parameter the tests vary).
    const LibraryModel& model(const ParameterSet& params = ParameterSet()) {
        auto& model = models_[params.get(param::pose_model_normal_radius_m)];
        if (!model) model = buildLibraryModel(library, params);
        return *model;
    }

    /// Ours on `target` with `params` and the library's model for them.
    PoseEstimate ours(const CloudXYZRGB& target, const ParameterSet& params) {
        return estimatePose(library, target, PoseMethod::VfhModelIcp, params, &model(params));
    }

    /// The estimate in the turntable frame.
    Eigen::Isometry3d inTurntableFrame(const PoseEstimate& e) const {
        return Eigen::Isometry3d(library.cameraFromTurntable.inverse() *
                                 Eigen::Isometry3d(e.targetFromInitial.cast<double>()) *
                                 library.cameraFromTurntable);
    }

    Scene scene;
    ParameterSet segmentation;
    SimulatedTurntable turntable;
    TemplateLibrary library;

private:
    std::map<double, std::shared_ptr<const LibraryModel>> models_;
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

TEST(PoseEstimator, TheObjectStandsOnTheLiveTableWhenTheCameraHasMoved) {
    Library banana(ObjectKind::Banana);
    const SceneObject& object = banana.turntable.object();
    // After the capture, the camera looks 10 deg more steeply down at the object and stands
    // 3 cm to its right.
    Scene moved = banana.scene;
    const Eigen::Isometry3d& worldFromCamera = banana.scene.worldFromCamera;
    const Eigen::Vector3d right = worldFromCamera.linear().col(0);
    const Eigen::Vector3d pivot = object.worldFromObject.translation();
    moved.worldFromCamera = Eigen::Translation3d(0.03 * right) * Eigen::Translation3d(pivot) *
                            Eigen::AngleAxisd(10.0 * M_PI / 180.0, right) *
                            Eigen::Translation3d(-pivot) * worldFromCamera;
    SimulatedTurntable live(moved, object.id, ParameterSet());
    const Eigen::Isometry3d truth = paperProtocolMotion();
    const Frame frame = live.frame(truth, 1000);
    const TabletopSegmentation s = TabletopSegmenter(ParameterSet()).segment(frame);
    ASSERT_TRUE(s.planeFound) << s.status;
    const auto target = clusterPointsAtFullResolution(frame, s, 0, ParameterSet());
    // targetFromInitial takes the capture's camera frame to the moved one.
    const auto error = [&](const PoseEstimate& e) {
        return poseError(Eigen::Isometry3d(live.cameraFromTurntable().inverse() *
                                           Eigen::Isometry3d(e.targetFromInitial.cast<double>()) *
                                           banana.library.cameraFromTurntable),
                         truth);
    };
    const auto estimate = [&](const ParameterSet& params,
                              const std::optional<Eigen::Vector4f>& table) {
        const PoseEstimate e = estimatePose(banana.library, *target, PoseMethod::VfhModelIcp,
                                            params, &banana.model(params), table);
        EXPECT_TRUE(e.found) << e.status;
        return e;
    };
    const PoseEstimate onLiveTable = estimate(ParameterSet(), s.plane);
    EXPECT_LT(error(onLiveTable).degrees, 2.0) << onLiveTable.status;
    EXPECT_LT(error(onLiveTable).translationM, 0.003) << onLiveTable.status;
    // Upright without refining the tilt, the banana is as upright as the table it is kept on:
    // the live one, or the capture's, 10 deg off.
    ParameterSet upright;
    upright.set(param::pose_model_free_refinement, false);
    EXPECT_LT(error(estimate(upright, s.plane)).degrees, 2.0);
    EXPECT_GT(error(estimate(upright, std::nullopt)).degrees, 7.0);
}

TEST(PoseEstimator, ATiltedCupIsFoundTiltedByTheTiltOnlyFit) {
    Library cup(ObjectKind::Cup);
    const ParameterSet params;
    // The free fit slides the cup along its axis, so the library does not trust it; the
    // tilt-only fit keeps the height and is trusted.
    const double limit = params.get(param::pose_model_max_tilt_error_deg);
    EXPECT_GT(cup.model().tiltErrorDeg, limit);
    EXPECT_LT(cup.model().tiltOnlyErrorDeg, limit);
    // Handle in view (turned back by 60 deg), tilted 6 deg and propped on the table.
    Eigen::Isometry3d truth(Eigen::Translation3d(0.01, -0.01, 0.003));
    truth.rotate(Eigen::AngleAxisd(-60.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(6.0 * M_PI / 180.0, Eigen::Vector3d(1, -1, 0).normalized()));
    const PoseEstimate e = cup.ours(*cup.target(truth), params);
    ASSERT_TRUE(e.found) << e.status;
    EXPECT_TRUE(e.tiltRefined) << e.status;
    const PoseError error = poseError(cup.inTurntableFrame(e), truth);
    EXPECT_LT(error.degrees, 3.0) << e.status;
    EXPECT_LT(error.translationM, 0.004) << e.status;
}

TEST(PoseEstimator, ACupWithItsHandleOutOfSightIsTurnedToKeepItThere) {
    Library cup(ObjectKind::Cup);
    const Eigen::Isometry3d truth = paperProtocolMotion();  // the handle behind the cup
    const RenderOutput view = cup.turntable.idealRender(truth);
    for (int take = 0; take < 3; ++take) {
        const Frame frame = cup.turntable.frame(truth, 2000 + take);
        const TabletopSegmentation s = TabletopSegmenter(ParameterSet()).segment(frame);
        const PoseEstimate e =
            estimatePose(cup.library, *clusterPointsAtFullResolution(frame, s, 0, ParameterSet()),
                         PoseMethod::VfhModelIcp, ParameterSet());
        ASSERT_TRUE(e.found) << e.status;
        EXPECT_TRUE(e.ambiguous) << e.status;
        // The turn is a guess, but one that keeps the handle out of sight, as it is.
        const Eigen::Isometry3d estimated = cup.inTurntableFrame(e);
        const auto unseen = unseenTurnOfTruth(cup.turntable, view, truth, estimated);
        const PoseError error = poseError(estimated, unseen.value_or(truth));
        EXPECT_LT(error.degrees, 3.0) << e.status;
        EXPECT_LT(error.translationM, 0.003) << e.status;
    }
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

TEST(PoseEstimator, ATiltedBananaIsFoundTiltedWhereTheUprightFitMissesIt) {
    Library banana(ObjectKind::Banana);
    // 6 deg of tilt: more than the success limit of 5, so the upright fit cannot succeed.
    Eigen::Isometry3d truth(Eigen::Translation3d(0.012, -0.008, 0.0));
    truth.rotate(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(6.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()));
    const auto target = banana.target(truth);
    const ParameterSet params;
    const PoseEstimate e = banana.ours(*target, params);
    ASSERT_TRUE(e.found) << e.status;
    EXPECT_TRUE(e.tiltRefined) << e.status;
    const PoseError tilted = poseError(banana.inTurntableFrame(e), truth);
    EXPECT_LT(tilted.degrees, 2.5) << e.status;
    EXPECT_LT(tilted.translationM, 0.003) << e.status;

    ParameterSet upright = params;
    upright.set(param::pose_model_free_refinement, false);
    const PoseEstimate u = banana.ours(*target, upright);
    ASSERT_TRUE(u.found) << u.status;
    EXPECT_FALSE(u.tiltRefined);
    EXPECT_GT(poseError(banana.inTurntableFrame(u), truth).degrees, 5.0) << u.status;
}

TEST(PoseEstimator, TheLibraryMeasuresHowWellTheFreeFitTellsItsObjectsTilt) {
    const ParameterSet params;
    const double limit = params.get(param::pose_model_max_tilt_error_deg);
    // The banana's long curved body holds a tilt; a ball has none to tell (any rotation fits).
    EXPECT_LT(buildLibraryModel(Library(ObjectKind::Banana).library, params)->tiltErrorDeg, limit);
    EXPECT_GT(buildLibraryModel(Library(ObjectKind::Ball).library, params)->tiltErrorDeg, limit);
    // Too few views to leave one out: the tilt error cannot be measured, so it is infinite.
    TemplateLibrary two = Library(ObjectKind::Banana).library;
    two.views.resize(2);
    EXPECT_TRUE(std::isinf(buildLibraryModel(two, params)->tiltErrorDeg));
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

/// The voxel path's segmentation: on its spoon templates and targets the cases below show
/// (the organized path's happen to find this spoon upright from upright seeds as well).
ParameterSet voxelSegmentation() {
    ParameterSet p;
    p.set(param::cloud_method, std::string("voxel"));
    return p;
}

TEST(PoseEstimator, ASpoonWithItsBowlRaisedIsFoundFromTiltedSeedsNotReversed) {
    Library spoon(ObjectKind::Spoon, 6, voxelSegmentation());
    ParameterSet params;
    // A random-protocol pose with the bowl end raised by 3 deg. On a model whose normals are
    // blurred over 15 mm, from upright seeds, the spoon fits best reversed (bowl where the handle
    // is), with half of its points.
    params.set(param::pose_model_normal_radius_m, 0.015);
    const Eigen::Isometry3d truth = randomMotion(2, 2, *spoon.turntable.object().mesh);
    const auto target = spoon.target(truth);
    params.set(param::pose_model_retry_inlier_ratio, 0.0);  // upright seeds only
    const PoseEstimate upright = spoon.ours(*target, params);
    EXPECT_GT(poseError(spoon.inTurntableFrame(upright), truth).degrees, 90.0) << upright.status;
    EXPECT_FALSE(upright.good) << upright.status;
    params.set(param::pose_model_retry_inlier_ratio, 0.8);
    const PoseEstimate e = spoon.ours(*target, params);
    EXPECT_TRUE(e.good) << e.status;
    EXPECT_TRUE(e.tiltRefined) << e.status;
    const PoseError error = poseError(spoon.inTurntableFrame(e), truth);
    EXPECT_LT(error.degrees, 5.0) << e.status;
    EXPECT_LT(error.translationM, 0.004) << e.status;
}

TEST(PoseEstimator, TheSpoonsTiltAndShiftSettleInTurns) {
    Library spoon(ObjectKind::Spoon, 6, voxelSegmentation());
    ParameterSet params;
    // A random-protocol pose, the bowl raised and the spoon rolled. On a model whose normals are
    // blurred over 15 mm, one round of the tilt-only fit and the upright one leaves the roll
    // traded for a sideways shift of 2.6 mm.
    params.set(param::pose_model_normal_radius_m, 0.015);
    const Eigen::Isometry3d truth = randomMotion(2, 2, *spoon.turntable.object().mesh);
    const auto target = spoon.target(truth);
    params.set(param::pose_model_tilt_rounds, 1);
    const PoseError once = poseError(spoon.inTurntableFrame(spoon.ours(*target, params)), truth);
    EXPECT_GT(once.translationM, 0.002);
    params.set(param::pose_model_tilt_rounds, 3);
    const PoseEstimate e = spoon.ours(*target, params);
    const PoseError error = poseError(spoon.inTurntableFrame(e), truth);
    EXPECT_LT(error.degrees, once.degrees) << e.status;
    EXPECT_LT(error.translationM, 0.0015) << e.status;
}

TEST(PoseEstimator, TheSpoonsRollIsFoundOnAModelWithSharpNormals) {
    Library spoon(ObjectKind::Spoon);
    // Random-protocol poses, the spoon rolled about its length. Normals over 15 mm blur the
    // bowl's curve: its roll is found the wrong way (2, 7), or the spoon reversed (3, 1).
    for (const auto& [seed, index] : {std::pair{2, 7}, std::pair{3, 1}}) {
        const Eigen::Isometry3d truth = randomMotion(seed, index, *spoon.turntable.object().mesh);
        const auto target = spoon.target(truth);
        ParameterSet params;
        params.set(param::pose_model_normal_radius_m, 0.015);
        const PoseEstimate blurred = spoon.ours(*target, params);
        EXPECT_GT(poseError(spoon.inTurntableFrame(blurred), truth).degrees, 7.0)
            << seed << "/" << index << ": " << blurred.status;
        const PoseEstimate e = spoon.ours(*target, ParameterSet());  // 8 mm
        const PoseError error = poseError(spoon.inTurntableFrame(e), truth);
        EXPECT_LT(error.degrees, 3.0) << seed << "/" << index << ": " << e.status;
        EXPECT_LT(error.translationM, 0.002) << seed << "/" << index << ": " << e.status;
    }
}

TEST(PoseEstimator, AForkTiltedUnderTheMinimumTiltIsKeptTiltedWhenItFitsMuchBetter) {
    Library fork(ObjectKind::Fork);
    ParameterSet params;
    // A random-protocol pose: the fork tilted 5 deg, mostly rolled about its length, which its
    // flat face hardly shows; the tilt found is 2.3 deg, under pose.model.min_tilt_deg. Upright,
    // the fork fits so poorly that the reversed fork, tilted, fits better.
    const Eigen::Isometry3d truth = randomMotion(1, 4, *fork.turntable.object().mesh);
    const auto target = fork.target(truth);
    params.set(param::pose_model_small_tilt_inlier_gain, 1.0);  // tilts under 2.5 deg never kept
    const PoseEstimate upright = fork.ours(*target, params);
    EXPECT_GT(poseError(fork.inTurntableFrame(upright), truth).degrees, 90.0) << upright.status;
    params.set(param::pose_model_small_tilt_inlier_gain, 0.02);
    const PoseEstimate e = fork.ours(*target, params);
    EXPECT_TRUE(e.tiltRefined) << e.status;
    const PoseError error = poseError(fork.inTurntableFrame(e), truth);
    EXPECT_LT(error.degrees, 5.0) << e.status;
    EXPECT_LT(error.translationM, 0.004) << e.status;
}

TEST(PoseEstimator, ACupsBasinsSettledCloseTogetherAreAmbiguousAndTurnedOutOfSight) {
    Library cup(ObjectKind::Cup, 9);
    const Eigen::Isometry3d truth = paperProtocolMotion();
    const RenderOutput truthView = cup.turntable.idealRender(truth);
    // bench-pose --templates 9 --seed 1, repetitions 4 and 6: the handle is out of sight.
    // In 4 the two best basins settle 14 deg apart, both with the handle in view: under half a
    // template step (20 deg), yet still a guess. In 6, ICP from the middle of the turns that
    // hide the handle slid the cup 40 deg back to where it shows.
    for (const int repetition : {4, 6}) {
        const PoseEstimate e = cup.ours(*cup.target(truth, 1000 + repetition), ParameterSet());
        EXPECT_TRUE(e.ambiguous) << repetition << ": " << e.status;
        const Eigen::Isometry3d estimated = cup.inTurntableFrame(e);
        const bool hidden = unseenTurnOfTruth(cup.turntable, truthView, truth, estimated) ||
                            poseError(estimated, truth).degrees < 5.0;
        EXPECT_TRUE(hidden) << repetition << ": " << poseError(estimated, truth).degrees << " deg, "
                            << e.status;
    }
}

// A property over poses no tuning looked at (random-protocol seed 11; seeds 1-9 were tuned on
// or reported): the thin objects whose single poses above were the hard cases.
TEST(PoseEstimator, OursFindsTheThinObjectsOnPosesNoTuningSaw) {
    for (const ObjectKind kind : {ObjectKind::Spoon, ObjectKind::Fork}) {
        Library object(kind);
        int found = 0;
        constexpr int kPoses = 4;
        for (int index = 0; index < kPoses; ++index) {
            const Eigen::Isometry3d truth =
                randomMotion(11, index, *object.turntable.object().mesh);
            const PoseEstimate e = object.ours(*object.target(truth, 1000 + index), ParameterSet());
            const PoseError error = poseError(object.inTurntableFrame(e), truth);
            const bool ok = error.degrees < 5.0 && error.translationM < 0.004;
            found += ok ? 1 : 0;
            if (!ok) std::cout << kindName(kind) << " pose " << index << ": " << e.status << "\n";
        }
        EXPECT_GE(found, kPoses - 1) << kindName(kind);
    }
}

namespace {

Eigen::Vector3f centroidOf(const CloudXYZRGB& cloud) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& p : cloud.points) sum += p.getVector3fMap();
    return sum / float(cloud.size());
}

/// `motion` followed by a push along the table: 8 mm along x, 4 mm along y, turned 4 deg.
Eigen::Isometry3d pushed(const Eigen::Isometry3d& motion) {
    return Eigen::Translation3d(0.008, 0.004, 0.0) * motion *
           Eigen::AngleAxisd(4.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ());
}

}  // namespace

TEST(PoseTracking, APushedBananaIsTrackedInAFractionOfAnEstimatesTime) {
    Library banana(ObjectKind::Banana);
    const ParameterSet params;
    const Eigen::Isometry3d before = paperProtocolMotion();
    const Eigen::Isometry3d after = pushed(before);
    const auto first = banana.target(before, 1000);
    const auto second = banana.target(after, 1001);
    const PoseEstimate estimate = banana.ours(*first, params);
    ASSERT_TRUE(estimate.found) << estimate.status;
    const PoseEstimate tracked =
        trackPose(banana.library, *second, estimate, centroidOf(*second) - centroidOf(*first),
                  params, banana.model(params));
    ASSERT_TRUE(tracked.found) << tracked.status;
    EXPECT_TRUE(tracked.tracked);
    EXPECT_TRUE(tracked.good) << tracked.status;
    const PoseError error = poseError(banana.inTurntableFrame(tracked), after);
    EXPECT_LT(error.degrees, 1.0) << tracked.status;
    EXPECT_LT(error.translationM, 0.0015) << tracked.status;
    // Left where it was, the estimate is 4 deg and 9 mm off.
    EXPECT_GT(poseError(banana.inTurntableFrame(estimate), after).translationM, 0.008);
    EXPECT_LT(tracked.totalMs, 0.3 * estimate.totalMs)
        << tracked.totalMs << " ms tracked, " << estimate.totalMs << " ms estimated";
}

TEST(PoseTracking, AnAmbiguousCupKeepsTheTurnItsEstimateSettled) {
    Library cup(ObjectKind::Cup);
    const ParameterSet params;
    const Eigen::Isometry3d before = paperProtocolMotion();  // the handle behind the cup
    const auto first = cup.target(before, 2000);
    const auto second = cup.target(before, 2001);  // the same place, new noise
    const PoseEstimate estimate = cup.ours(*first, params);
    ASSERT_TRUE(estimate.found && estimate.ambiguous) << estimate.status;
    const PoseEstimate tracked = trackPose(cup.library, *second, estimate, Eigen::Vector3f::Zero(),
                                           params, cup.model(params));
    ASSERT_TRUE(tracked.found) << tracked.status;
    EXPECT_TRUE(tracked.ambiguous);
    EXPECT_EQ(tracked.turnFromVisibility, estimate.turnFromVisibility);
    const PoseError drift =
        poseError(cup.inTurntableFrame(tracked), cup.inTurntableFrame(estimate));
    EXPECT_LT(drift.degrees, 2.0) << tracked.status;
    EXPECT_LT(drift.translationM, 0.002) << tracked.status;
}

TEST(PoseTracking, NothingFoundIsNothingToTrack) {
    Library banana(ObjectKind::Banana);
    const PoseEstimate none;
    const PoseEstimate tracked = trackPose(banana.library, *banana.target(paperProtocolMotion()),
                                           none, Eigen::Vector3f::Zero(), ParameterSet(),
                                           banana.model());
    EXPECT_FALSE(tracked.found);
    EXPECT_NE(tracked.status.find("nothing to track"), std::string::npos) << tracked.status;
}

TEST(PoseStage, KeepsAStillObjectsPoseTracksAPushAndEstimatesAJumpAfresh) {
    Library banana(ObjectKind::Banana);
    PoseStage stage;
    stage.addLibrary(std::make_shared<const TemplateLibrary>(banana.library));
    const Eigen::Isometry3d before = paperProtocolMotion();
    int gathered = 0;
    const auto update = [&](const CloudXYZRGBConstPtr& target) {
        return stage.update(centroidOf(*target), std::nullopt, [&] {
            ++gathered;
            return target;
        });
    };
    const auto first = update(banana.target(before, 1000));
    ASSERT_TRUE(first && first->estimate.found) << (first ? first->estimate.status : "null");
    EXPECT_FALSE(first->estimate.tracked);
    // New noise, the object where it was: the same result, its points not even gathered.
    EXPECT_EQ(update(banana.target(before, 1001)), first);
    EXPECT_EQ(gathered, 1);
    const auto pushedResult = update(banana.target(pushed(before), 1002));
    ASSERT_TRUE(pushedResult && pushedResult->estimate.found);
    EXPECT_TRUE(pushedResult->estimate.tracked) << pushedResult->estimate.status;
    EXPECT_LT(poseError(banana.inTurntableFrame(pushedResult->estimate), pushed(before)).degrees,
              1.0);
    // 6 cm away: another object, or one moved while out of sight, is searched afresh.
    const Eigen::Isometry3d far = Eigen::Translation3d(-0.06, 0.0, 0.0) * before;
    const auto jumped = update(banana.target(far, 1003));
    ASSERT_TRUE(jumped && jumped->estimate.found);
    EXPECT_FALSE(jumped->estimate.tracked);
    EXPECT_LT(poseError(banana.inTurntableFrame(jumped->estimate), far).translationM, 0.0015);
}

TEST(PoseStage, LoadingALibraryLeavesItsModelToTheBackground) {
    Library cup(ObjectKind::Cup);
    PoseStage stage;
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    stage.addLibrary(std::make_shared<const TemplateLibrary>(cup.library));
    const auto added = Clock::now();
    stage.waitForModels();
    const auto built = Clock::now();
    const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
    // The cup's model takes about a second; adding it, well under a tenth of that.
    EXPECT_LT(ms(added - start), 0.1 * ms(built - start))
        << ms(added - start) << " ms to add, " << ms(built - start) << " ms to build";
    const auto target = cup.target(paperProtocolMotion(), 2000);
    const auto result = stage.update(centroidOf(*target), std::nullopt, [&] { return target; });
    ASSERT_TRUE(result && result->estimate.found);
}
