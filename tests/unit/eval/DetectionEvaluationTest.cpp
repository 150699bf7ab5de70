#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eval/DetectionEvaluation.h"
#include "sim/SceneLoader.h"

using namespace lasergrasp::core;

TEST(DetectionEvaluation, ReportsEveryFigureForEveryVariantOnTheSameFrames) {
    DetectionEvalOptions options;
    options.frames = 100;
    options.seed = 5;
    ParameterSet slowLock;
    slowLock.set(param::vision_lock_dwell_frames, 30);  // longer than an episode: never locks
    options.variants = {{"default", ParameterSet()}, {"never-locks", slowLock}};
    options.defaultVariant = "default";
    const auto report =
        nlohmann::json::parse(runDetectionEvaluation(demoScene(), ParameterSet(), options));

    EXPECT_EQ(report["default"], "default");
    int caseFrames = 0;
    for (const auto& [name, c] : report["cases"].items()) caseFrames += c["frames"].get<int>();
    EXPECT_EQ(caseFrames, 100);
    for (const char* name : {"default", "never-locks"}) {
        const auto& d = report["detectors"][name];
        for (const char* key :
             {"laser_recall", "laser_precision", "laser_px_error_p50", "laser_drowned_frames",
              "lock_precision", "lock_recall", "false_lock_rate", "lock_accuracy_forgiven",
              "time_to_lock_ms_p50", "time_to_lock_ms_p95", "lock_arrivals", "ms_per_frame_p50",
              "ms_per_frame_p95", "stages"}) {
            EXPECT_TRUE(d.contains(key)) << name << " lacks " << key;
        }
        EXPECT_EQ(d["frames"], 100);
        // The whole detection path includes the depth proposals the default lock needs.
        EXPECT_GE(d["ms_per_frame_p50"].get<double>(),
                  d["stages"]["proposals"]["ms_p50"].get<double>());
    }
    const auto& good = report["detectors"]["default"];
    const auto& never = report["detectors"]["never-locks"];
    EXPECT_GT(good["laser_recall"].get<double>(), 0.95);
    EXPECT_GT(good["lock_precision"].get<double>(), 0.9);
    EXPECT_GT(good["lock_recall"].get<double>(), 0.8);
    EXPECT_LT(good["false_lock_rate"].get<double>(), 0.1);
    // Locking takes the dwell (3 frames at 30 Hz: the lock holds on the third frame on it).
    ASSERT_FALSE(good["time_to_lock_ms_p50"].is_null());
    EXPECT_GE(good["time_to_lock_ms_p50"].get<double>(), 2000.0 / 30.0 - 1e-6);
    EXPECT_GT(good["lock_arrivals"].get<int>(), 0);
    // Same laser detector on the same frames: identical laser figures.
    EXPECT_EQ(good["laser_recall"], never["laser_recall"]);
    // A lock that never engages holds nothing, so it misses every stay the ideal lock took.
    EXPECT_EQ(never["locked_frames"], 0);
    EXPECT_EQ(never["lock_recall"].get<double>(), 0.0);
    EXPECT_EQ(never["lock_arrivals_missed"], never["lock_arrivals"]);
    EXPECT_TRUE(never["time_to_lock_ms_p50"].is_null());
    // The forgiving agreement counts both-off frames as right, so it never drops to 0 here.
    EXPECT_GT(never["lock_accuracy_forgiven"].get<double>(), 0.0);
    EXPECT_LT(never["lock_accuracy_forgiven"].get<double>(),
              good["lock_accuracy_forgiven"].get<double>());
}

TEST(DetectionEvaluation, ARandomCameraSeesTheSameCasesThroughOtherPixels) {
    DetectionEvalOptions options;
    options.frames = 60;
    options.seed = 3;
    options.variants = {{"default", ParameterSet()}};
    options.defaultVariant = "default";
    const auto ideal =
        nlohmann::json::parse(runDetectionEvaluation(demoScene(), ParameterSet(), options));
    options.randomCamera = true;
    const auto random =
        nlohmann::json::parse(runDetectionEvaluation(demoScene(), ParameterSet(), options));
    EXPECT_EQ(ideal["camera"], "parameters");
    EXPECT_EQ(random["camera"], "random per episode");
    EXPECT_EQ(ideal["cases"], random["cases"]);
    EXPECT_NE(ideal["detectors"]["default"]["laser_px_error_p50"],
              random["detectors"]["default"]["laser_px_error_p50"]);
}

TEST(DetectionEvaluation, ARandomCameraDrawsTheSpotAndAGreenPointerInSomeEpisodes) {
    ParameterSet params;
    cv::RNG rng(11);
    int green = 0;
    std::set<double> spots;
    for (int episode = 0; episode < 60; ++episode) {
        randomiseCamera(params, rng);
        green += params.get(param::sim_laser_color) == "green" ? 1 : 0;
        const double spot = params.get(param::sim_laser_spot_radius_mm);
        EXPECT_GE(spot, 0.4);
        EXPECT_LE(spot, 1.5);
        spots.insert(spot);
    }
    EXPECT_GT(green, 10);
    EXPECT_LT(green, 30);
    EXPECT_GT(spots.size(), 50u);
}

TEST(DetectionEvaluation, TheDetectorFollowsThePointerColourUnlessItsVariantSaysNot) {
    DetectionEvalOptions options;
    options.frames = 120;
    options.seed = 4;
    options.randomCamera = true;
    ParameterSet red;
    red.set(param::vision_laser_color, std::string("red"));
    options.variants = {{"follows", red}, {"stays-red", red, false}};
    options.defaultVariant = "follows";
    std::set<std::string> colours;
    forEachEvaluationFrame(demoScene(), ParameterSet(), options,
                           [&](const EvaluationFrame& f) { colours.insert(f.pointerColor); });
    ASSERT_EQ(colours.size(), 2u) << "this seed draws both pointers in 6 episodes";
    const auto report =
        nlohmann::json::parse(runDetectionEvaluation(demoScene(), ParameterSet(), options));
    EXPECT_GT(report["detectors"]["follows"]["laser_recall"].get<double>(),
              report["detectors"]["stays-red"]["laser_recall"].get<double>() + 0.05)
        << "a red detector misses the green dots";
}
