#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/WholeFile.h"
#include "eval/LaserSpotFit.h"
#include "sim/SceneLoader.h"
#include "vision/LearnedLaserDetector.h"

using namespace lasergrasp::core;

TEST(LaserSpotFit, LearnsTheDotFromTheRandomisedSimulationAndWritesAModelThatLoads) {
    LaserSpotFitOptions options;
    options.seeds = {3};
    options.framesPerSeed = 80;
    options.trees = 30;
    const LaserSpotFitResult fit =
        fitLaserSpotModel(loadSceneOrDemo("demo").scene, ParameterSet(), options);
    EXPECT_GT(fit.dots, 20);
    EXPECT_GT(fit.others, 10 * fit.dots) << "a frame has many more spots than dots";
    EXPECT_GT(fit.dotsAboveHalf, 0.9);
    EXPECT_GT(fit.othersBelowHalf, 0.9);
    EXPECT_NE(fit.model->provenance().find("sim.seed 3"), std::string::npos)
        << fit.model->provenance();

    const auto dir = std::filesystem::temp_directory_path() / "lasergrasp-spot-fit";
    std::filesystem::remove_all(dir);
    const std::string path = (dir / "model.json").string();
    saveLaserSpotModel(*fit.model, path, fit.fitJson(), "a unit test");
    const nlohmann::json written = nlohmann::json::parse(readWholeFile(path));
    EXPECT_EQ(written["fit"]["dots"], fit.dots);
    EXPECT_EQ(written["provenance"]["checked_on"], "a unit test");
    ParameterSet params;
    params.set(param::vision_laser_detector, std::string("learned"));
    params.set(param::vision_laser_learned_model, path);
    EXPECT_EQ(makeLaserDetector(params)->name(), "laser-learned");
}
