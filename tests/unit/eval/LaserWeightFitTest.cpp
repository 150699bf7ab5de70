#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eval/LaserWeightFit.h"
#include "sim/SceneLoader.h"
#include "vision/LaserWeights.h"

using namespace lasergrasp::core;

TEST(LaserWeightFit, SeparatesTheDotFromOtherCandidatesAndWritesAWeightsFile) {
    LaserFitOptions options;
    options.seeds = {3};
    options.framesPerSeed = 80;
    options.randomCamera = false;  // 4 episodes of the random camera may show no dot it finds
    const LaserFitResult fit =
        fitLaserWeights(loadSceneOrDemo("demo").scene, ParameterSet(), options);
    EXPECT_GT(fit.plain.dots, 20);
    EXPECT_GT(fit.plain.others, fit.plain.dots);
    EXPECT_GT(fit.plain.dotsAboveHalf, 0.8);
    EXPECT_GT(fit.plain.othersBelowHalf, 0.8);
    EXPECT_DOUBLE_EQ(fit.weights.merged.roundness, 0.0)
        << "a merged core's roundness is not its own";
    EXPECT_NE(fit.weights.provenance.find("sim.seed 3"), std::string::npos);

    const auto file = std::filesystem::temp_directory_path() / "lasergrasp-fit-weights.json";
    std::ofstream(file) << fit.toJson("a unit test");
    const LaserWeightSet loaded = loadLaserWeights(file.string());
    EXPECT_NEAR(loaded.plain.bias, fit.weights.plain.bias, 1e-3);
    EXPECT_NE(loaded.provenance.find("a unit test"), std::string::npos);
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
