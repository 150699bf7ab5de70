#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/Paths.h"
#include "eval/LaserWeightFit.h"
#include "sim/SceneLoader.h"
#include "vision/LaserWeights.h"

using namespace lasergrasp::core;

TEST(LaserWeightFit, SeparatesTheDotFromOtherCandidatesAndWritesAWeightsFile) {
    LaserFitOptions options;
    options.seeds = {};
    options.idealSeeds = {3};  // 4 episodes of the random camera may show no dot it finds
    options.framesPerSeed = 80;
    // The ideal camera clips every channel of the dot: no tinted core to fit on.
    options.kept = {LaserCoreKind::Tinted};
    options.keptFrom = resolveResourcePath(ParameterSet().get(param::vision_laser_weights));
    const LaserFitResult fit =
        fitLaserWeights(loadSceneOrDemo("demo").scene, ParameterSet(), options);
    const LaserFitCounts& plain = fit.of(LaserCoreKind::Plain);
    EXPECT_GT(plain.dots, 20);
    EXPECT_GT(plain.others, plain.dots);
    EXPECT_GT(plain.dotsAboveHalf, 0.8);
    EXPECT_GT(plain.othersBelowHalf, 0.8);
    EXPECT_DOUBLE_EQ(fit.weights.merged.roundness, 0.0)
        << "a merged core's roundness is not its own";
    EXPECT_NE(fit.weights.provenance.find("sim.seed 3 (the parameters' camera)"), std::string::npos)
        << fit.weights.provenance;

    const auto file = std::filesystem::temp_directory_path() / "lasergrasp-fit-weights.json";
    std::ofstream(file) << fit.toJson("a unit test");
    const LaserWeightSet loaded = loadLaserWeights(file.string());
    EXPECT_NEAR(loaded.plain.bias, fit.weights.plain.bias, 1e-3);
    EXPECT_NE(loaded.provenance.find("a unit test"), std::string::npos);
}

TEST(LaserWeightFit, ACostlierFalseDotAsksMoreEvidenceAndKeptSetsAreNotRefitted) {
    LaserFitOptions options;
    options.seeds = {3};
    options.framesPerSeed = 90;  // the random camera: dots and others overlap
    const Scene scene = loadSceneOrDemo("demo").scene;

    const auto kept = std::filesystem::temp_directory_path() / "lasergrasp-kept-weights.json";
    std::ofstream(kept) << R"({"schema": 1, "provenance": {"fitted_on": "a test"},
        "plain": {"halo_median": 1, "halo_upper": 1, "roundness": 1, "saturated_near": 1,
                  "saturated_far": 1, "bias": -1},
        "merged": {"halo_median": 0.5, "halo_upper": 0.25, "roundness": 0, "saturated_near": 2,
                   "saturated_far": 3, "bias": -7.5},
        "tinted": {"halo_median": 0.1, "halo_upper": 0.2, "roundness": 0.3, "saturated_near": 0.4,
                   "saturated_far": 0.5, "bias": -9}})";
    options.kept = {LaserCoreKind::Merged};
    options.keptFrom = kept.string();
    const LaserFitResult balanced = fitLaserWeights(scene, ParameterSet(), options);

    options.falseDotCost = 9.0;
    const LaserFitResult strict = fitLaserWeights(scene, ParameterSet(), options);
    EXPECT_GT(strict.of(LaserCoreKind::Plain).othersBelowHalf,
              balanced.of(LaserCoreKind::Plain).othersBelowHalf);
    EXPECT_LT(strict.of(LaserCoreKind::Plain).dotsAboveHalf,
              balanced.of(LaserCoreKind::Plain).dotsAboveHalf);
    EXPECT_DOUBLE_EQ(strict.weights.merged.bias, -7.5);
    EXPECT_DOUBLE_EQ(strict.weights.merged.saturatedFar, 3.0);
    EXPECT_GT(strict.of(LaserCoreKind::Tinted).dots, 0) << "the random camera tints some cores";
    EXPECT_NE(strict.weights.tinted.bias, -9.0);
    EXPECT_NE(strict.weights.provenance.find("weigh 9 times"), std::string::npos)
        << strict.weights.provenance;
    const nlohmann::json file = nlohmann::json::parse(strict.toJson("a unit test"));
    EXPECT_FALSE(file["fit"].contains("merged"));
    EXPECT_TRUE(file["fit"].contains("plain"));
    EXPECT_NE(file["provenance"]["merged"].get<std::string>().find(kept.string()),
              std::string::npos);
    EXPECT_TRUE(file["fit"].contains("tinted"));
}

TEST(LaserWeightFit, SaysSoWhenThereIsNoDotToFitOn) {
    ParameterSet off;
    off.set(param::sim_laser_enabled, false);
    LaserFitOptions options;
    options.seeds = {1};
    options.framesPerSeed = 10;
    options.randomCamera = false;
    try {
        fitLaserWeights(loadSceneOrDemo("demo").scene, off, options);
        ADD_FAILURE() << "fitted without a dot";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("no dot"), std::string::npos) << e.what();
    }
}
