#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/SceneError.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "unit/sim/SimTestWorld.h"

using namespace lasergrasp::core;
using namespace lasergrasp::test;

namespace {

/// Two boxes and a ball on the table, seen from 0.7 m above.
Scene threeObjects() {
    Scene scene = flatScene(0.7);
    scene.objects.push_back(placed(1, boxMesh(0.06f, 0.06f, 0.08f), -0.12, 0.05,
                                   Material{{0.1f, 0.3f, 0.7f}, 0.4f, 40.0f}, ObjectKind::Cup));
    scene.objects.push_back(placed(2, sphereMesh(0.035f), 0.1, 0.06,
                                   Material{{0.9f, 0.4f, 0.05f}, 0.3f, 30.0f}, ObjectKind::Orange));
    scene.objects.push_back(
        placed(3, boxMesh(0.1f, 0.05f, 0.03f), 0.0, -0.1, Material{}, ObjectKind::Mouse));
    return scene;
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() &&
           std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

ParameterSet withSeed(int seed) {
    ParameterSet params;
    params.set(param::sim_seed, seed);
    return params;
}

}  // namespace

TEST(SimulatedSource, FramesAreCompleteAndNamed) {
    SimulatedSource source(threeObjects(), ParameterSet{}, false);
    EXPECT_EQ(source.name(), "simulation: test");
    const auto simulated = source.grabWithTruth();
    ASSERT_TRUE(simulated);
    const Frame* frame = &simulated->frame;
    const GroundTruth& truth = simulated->truth;
    EXPECT_TRUE(frame->isValid());
    EXPECT_EQ(frame->sequence, 0u);
    EXPECT_DOUBLE_EQ(frame->timestampS, 0.0);
    EXPECT_EQ(truth.labels.type(), CV_16UC1);
    EXPECT_EQ(truth.labels.size(), frame->color.size());
    ASSERT_EQ(truth.objects.size(), 3u);
    EXPECT_EQ(truth.objects[1].kind, ObjectKind::Orange);
    EXPECT_EQ(truth.objects[1].name, "object2");
    const auto second = source.grab();
    EXPECT_EQ(second->sequence, 1u);
    EXPECT_NEAR(second->timestampS, 1.0 / 30.0, 1e-12) << "the sensor clock at sim.fps";
    // Noise: some depth pixels are invalid (edges) but most of the table is measured.
    const int valid = cv::countNonZero(frame->depth == frame->depth);
    EXPECT_GT(valid, 640 * 480 * 9 / 10);
    EXPECT_LT(valid, 640 * 480);
}

TEST(SimulatedSource, SameSeedGivesIdenticalFramesAndOtherSeedsDiffer) {
    SimulatedSource a(threeObjects(), withSeed(5), false);
    SimulatedSource b(threeObjects(), withSeed(5), false);
    SimulatedSource c(threeObjects(), withSeed(6), false);
    for (int i = 0; i < 3; ++i) {
        const auto sa = a.grabWithTruth();
        const auto sb = b.grabWithTruth();
        const auto fc = c.grab();
        ASSERT_TRUE(sa && sb && fc);
        const Frame& fa = sa->frame;
        const Frame& fb = sb->frame;
        EXPECT_TRUE(sameBits(fa.color, fb.color)) << "frame " << i;
        EXPECT_TRUE(sameBits(fa.depth, fb.depth)) << "frame " << i;
        EXPECT_EQ(sa->truth.laser.pixel, sb->truth.laser.pixel);
        EXPECT_FALSE(sameBits(fa.color, fc->color)) << "frame " << i;
        EXPECT_FALSE(sameBits(fa.depth, fc->depth)) << "frame " << i;
    }
}

TEST(SimulatedSource, GrabAndGrabWithTruthGiveTheSameFrames) {
    // Two identical sources, one grabbed with truth and one without, frame by frame and in a
    // mixed order on the first: frame i is the same image whichever call made it.
    SimulatedSource plain(threeObjects(), withSeed(3), false);
    SimulatedSource withTruth(threeObjects(), withSeed(3), false);
    for (int i = 0; i < 4; ++i) {
        const auto frame = plain.grab();
        const auto simulated = withTruth.grabWithTruth();
        ASSERT_TRUE(frame && simulated) << "frame " << i;
        EXPECT_EQ(frame->sequence, std::uint64_t(i));
        EXPECT_EQ(simulated->frame.sequence, frame->sequence) << "frame " << i;
        EXPECT_DOUBLE_EQ(simulated->frame.timestampS, frame->timestampS) << "frame " << i;
        EXPECT_TRUE(sameBits(simulated->frame.color, frame->color)) << "frame " << i;
        EXPECT_TRUE(sameBits(simulated->frame.depth, frame->depth)) << "frame " << i;
        EXPECT_EQ(simulated->truth.labels.size(), frame->color.size()) << "frame " << i;
    }
    // Mixing the calls on one source keeps the frame index running.
    SimulatedSource mixed(threeObjects(), withSeed(3), false);
    SimulatedSource reference(threeObjects(), withSeed(3), false);
    for (int i = 0; i < 4; ++i) {
        const auto expected = reference.grab();
        const std::optional<Frame> got =
            i % 2 == 0 ? mixed.grab() : std::optional<Frame>(mixed.grabWithTruth()->frame);
        ASSERT_TRUE(expected && got) << "frame " << i;
        EXPECT_EQ(got->sequence, expected->sequence) << "frame " << i;
        EXPECT_TRUE(sameBits(got->color, expected->color)) << "frame " << i;
        EXPECT_TRUE(sameBits(got->depth, expected->depth)) << "frame " << i;
    }
}

TEST(SimulatedSource, GroundTruthBoxesContainTheObjectCentresAndMatchTheLabels) {
    SimulatedSource source(threeObjects(), ParameterSet{}, false);
    const auto simulated = source.grabWithTruth();
    ASSERT_TRUE(simulated);
    const GroundTruth& truth = simulated->truth;
    const CameraIntrinsics& k = simulated->frame.intrinsics;
    for (const ObjectTruth& object : truth.objects) {
        SCOPED_TRACE(object.name);
        ASSERT_GT(object.visiblePixels, 100);
        EXPECT_EQ(object.visiblePixels, cv::countNonZero(truth.labels == object.id));
        // The middle of each object (its origin lifted by a few cm) projects into its box.
        const Eigen::Vector3d centre = object.cameraFromObject * Eigen::Vector3d(0.0, 0.0, 0.02);
        const Eigen::Vector2d pixel = k.project(centre);
        EXPECT_TRUE(object.box.contains(cv::Point(int(pixel.x()), int(pixel.y()))));
        // Tight: every edge row and column of the box holds a label pixel.
        const cv::Mat inside = truth.labels(object.box) == object.id;
        EXPECT_GT(cv::countNonZero(inside.row(0)), 0);
        EXPECT_GT(cv::countNonZero(inside.row(inside.rows - 1)), 0);
        EXPECT_GT(cv::countNonZero(inside.col(0)), 0);
        EXPECT_GT(cv::countNonZero(inside.col(inside.cols - 1)), 0);
        EXPECT_EQ(cv::countNonZero(truth.labels == object.id), object.visiblePixels);
    }
    const Eigen::Isometry3d expected =
        source.scene().worldFromCamera.inverse() * source.scene().objects[0].worldFromObject;
    EXPECT_TRUE(truth.objects[0].cameraFromObject.isApprox(expected));
}

TEST(SimulatedSource, MouseAimPutsTheDotOnThePickedObjectUntilTheScriptResumes) {
    ParameterSet params;
    params.set(param::sim_laser_tremor_deg, 0.0);
    params.set(param::sim_color_noise_sigma, 0.0);
    SimulatedSource source(threeObjects(), params, false);
    const auto first = source.grabWithTruth();
    ASSERT_TRUE(first);
    const ObjectTruth& ball = first->truth.objects[1];
    const cv::Point2f pick(ball.box.x + ball.box.width / 2.0f, ball.box.y + ball.box.height / 2.0f);
    EXPECT_FALSE(source.aimLaserAt({-5.0f, 10.0f}));
    ASSERT_TRUE(source.aimLaserAt(pick));
    const auto aimed = source.grabWithTruth();
    ASSERT_TRUE(aimed);
    const LaserTruth& laser = aimed->truth.laser;
    ASSERT_TRUE(laser.on);
    EXPECT_EQ(laser.hitObjectId, 2);
    ASSERT_TRUE(laser.visible);
    EXPECT_LT(cv::norm(laser.pixel - pick), 4.0) << "the dot lands where the user pointed";
    // The dot is drawn saturated at the reported pixel.
    const cv::Vec3b dot =
        aimed->frame.color.at<cv::Vec3b>(cvRound(laser.pixel.y), cvRound(laser.pixel.x));
    EXPECT_EQ(dot[2], 255);
    EXPECT_GT(std::min(dot[0], dot[1]), 200);

    source.followScript();
    const auto scripted =
        source.grabWithTruth();  // frame 2 of the script: sweeping from the middle
    ASSERT_TRUE(scripted);
    EXPECT_GT(cv::norm(scripted->truth.laser.pixel - laser.pixel), 4.0);
}

TEST(SimulatedSource, ParametersTakeEffectOnTheNextFrame) {
    SimulatedSource source(threeObjects(), ParameterSet{}, false);
    EXPECT_TRUE(source.grabWithTruth()->truth.laser.on);
    ParameterSet off;
    off.set(param::sim_laser_enabled, false);
    off.set(param::sim_noise_enabled, false);
    off.set(param::sim_color_noise_sigma, 0.0);
    source.setParameters(off);
    const auto simulated = source.grabWithTruth();
    ASSERT_TRUE(simulated);
    EXPECT_FALSE(simulated->truth.laser.on);
    // Without noise the depth is the ideal one: the table at exactly 0.7 m in the corner.
    EXPECT_NEAR(simulated->frame.depth.at<float>(5, 5), 0.7f, 1e-5);
}

TEST(SimulatedSource, ScenesItCannotRenderAreRejectedWithTheObjectNamed) {
    Scene zero = threeObjects();
    zero.objects[0].id = 0;
    EXPECT_THROW(SimulatedSource(zero, ParameterSet{}, false), SceneError);
    Scene twice = threeObjects();
    twice.objects[2].id = 1;
    try {
        SimulatedSource source(twice, ParameterSet{}, false);
        FAIL() << "a repeated id must be rejected";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("object3"), std::string::npos) << e.what();
    }
    Scene noMesh = threeObjects();
    noMesh.objects[1].mesh.reset();
    EXPECT_THROW(SimulatedSource(noMesh, ParameterSet{}, false), SceneError);
}

TEST(SimulatedSource, RealtimePacingFollowsSimFps) {
    ParameterSet params;
    params.set(param::sim_fps, 20.0);
    const int frames = 6;
    auto timeGrabs = [&](SimulatedSource& source) {
        source.grab();  // the first frame is due at once
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < frames; ++i) source.grab();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    SimulatedSource unpaced(threeObjects(), params, false);
    const double making = timeGrabs(unpaced) / frames;  // slow under sanitizers
    SimulatedSource paced(threeObjects(), params, true);
    const double seconds = timeGrabs(paced);
    EXPECT_GT(seconds, frames * 0.05 * 0.95) << "never faster than sim.fps";
    EXPECT_LT(seconds, frames * std::max(0.05, making) * 1.5 + 0.05)
        << "no slower than sim.fps or the time to make a frame (generous: the machine is shared)";
}

TEST(SimulatedSource, DemoSceneShowsAllEightObjectsAndALaserDot) {
    SimulatedSource source(demoScene(), ParameterSet{}, false);
    std::optional<SimulatedFrame> frame;
    const int frames = 30;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpuStart = std::clock();
    for (int i = 0; i < frames; ++i) frame = source.grabWithTruth();
    const double wallMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const double cpuMs = 1000.0 * double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    std::cout << "[ measure  ] SimulatedSource demo scene 640x480, render + noise + laser + "
                 "ground truth: "
              << wallMs / frames << " ms per frame wall clock, " << cpuMs / frames
              << " ms CPU (one thread), over " << frames << " frames\n";
    ASSERT_TRUE(frame);
    ASSERT_EQ(frame->truth.objects.size(), 8u);
    std::set<ObjectKind> kinds;
    for (const ObjectTruth& object : frame->truth.objects) {
        EXPECT_GT(object.visiblePixels, 200) << object.name;
        EXPECT_FALSE(object.box.empty()) << object.name;
        kinds.insert(object.kind);
    }
    EXPECT_EQ(kinds.size(), 8u) << "one object of each kind";
    // Frame 29 of the script dwells on the first object: the dot is on it and visible.
    EXPECT_TRUE(frame->truth.laser.visible);
    EXPECT_GT(frame->truth.laser.hitObjectId, 0);
    // Next to the test executable, i.e. in the build tree wherever the test is started from.
    std::error_code error;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
    const std::filesystem::path folder =
        error ? std::filesystem::current_path() : exe.parent_path();
    const std::string path = (folder / "sim_demo_frame.png").string();
    ASSERT_TRUE(cv::imwrite(path, frame->frame.color)) << path;
    std::cout << "[ artifact ] " << path << "\n";
}

TEST(SimulatedSource, AnOpenShutterStreaksAMovingDotAlongItsWay) {
    // How wide the patch the dot lifts is: a still dot's, or the streak of a moving one.
    const auto litPixels = [](double exposureMs) {
        ParameterSet params;
        params.set(param::sim_laser_tremor_deg, 0.0);
        params.set(param::sim_color_noise_sigma, 0.0);
        params.set(param::sim_camera_exposure_ms, exposureMs);
        SimulatedSource source(flatScene(0.7), params, false);
        source.aimLaserAt({300.0f, 240.0f});
        source.grabWithTruth();
        source.aimLaserAt({330.0f, 240.0f});
        const auto moved = source.grabWithTruth();
        params.set(param::sim_laser_enabled, false);
        source.setParameters(params);
        const auto dark = source.grabWithTruth();
        cv::Mat lifted;
        cv::absdiff(moved->frame.color, dark->frame.color, lifted);
        cv::Mat red;
        cv::extractChannel(lifted, red, 2);
        return cv::boundingRect(red >= 40).width;
    };
    const int still = litPixels(0.0);
    const int streak = litPixels(33.0);
    EXPECT_GT(still, 0);
    EXPECT_GT(streak, still + 20) << "30 px of way in one frame";
}
