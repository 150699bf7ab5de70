#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eval/RealLockEvaluation.h"
#include "support/TestData.h"

using namespace lasergrasp::core;

namespace {

nlohmann::json runOn(const std::vector<std::string>& scenes, const ParameterSet& params,
                     int framesPerAim = 8, std::uint64_t seed = 1) {
    RealLockOptions options;
    options.framesPerAim = framesPerAim;
    options.seed = seed;
    return nlohmann::json::parse(runRealLockEvaluation(scenes, params, options));
}

}  // namespace

TEST(RealLockEvaluation, TheDotPaintedOnEachRealBoxLocksThatBox) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn/learn0.pcd");
    const auto report =
        runOn({lasergrasp::test::sharedDataPath("mosd/learn/learn0.pcd")}, ParameterSet());
    EXPECT_EQ(report["aims"], 2);  // two boxes
    EXPECT_EQ(report["aims_locked_right"], 2);
    EXPECT_EQ(report["aims_locked_wrong"], 0);
    EXPECT_GT(report["laser_recall"].get<double>(), 0.9);
    EXPECT_EQ(report["lock"]["lock_precision"], 1.0);
    EXPECT_GT(report["lock"]["lock_recall"].get<double>(), 0.95);
    // Locked after the dwell: 3 frames at 30 Hz, the first at 0.
    EXPECT_NEAR(report["time_to_lock_ms_p50"].get<double>(), 2000.0 / 30.0, 1e-6);
}

TEST(RealLockEvaluation, TheDotOnTheLowerOfTwoStackedBoxesLocksTheLowerOne) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn/learn17.pcd");
    const std::vector<std::string> stacked = {
        lasergrasp::test::sharedDataPath("mosd/learn/learn17.pcd")};
    // Seed 2 aims at the lower box where the upper one's box covers it too.
    const auto report = runOn(stacked, ParameterSet(), 8, 2);
    EXPECT_EQ(report["aims"], 2);
    EXPECT_EQ(report["aims_locked_right"], 2) << report["aimed"].dump();
    EXPECT_EQ(report["lock"]["lock_precision"], 1.0);
    // By the paper's rule the smaller box, the upper one, takes the dot aimed at the lower: the
    // ideal lock agrees with it, the user does not.
    ParameterSet paperRule;
    paperRule.set(param::vision_lock_dot_on_object_m, 0.0);
    const auto paper = runOn(stacked, paperRule, 8, 2);
    EXPECT_EQ(paper["aims_locked_wrong"], 1) << paper["aimed"].dump();
    EXPECT_LT(paper["lock"]["lock_precision"].get<double>(), 0.9);
    EXPECT_EQ(paper["lock_ideal_rule"]["lock_precision"], 1.0);
}

TEST(RealLockEvaluation, AnUnreadableSceneIsListedAndTheRestGoOn) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn/learn0.pcd");
    const auto report =
        runOn({"/nonexistent/scene.pcd", lasergrasp::test::sharedDataPath("mosd/learn/learn0.pcd")},
              ParameterSet(), 4);
    ASSERT_EQ(report["failed_scenes"].size(), 1u);
    EXPECT_EQ(report["failed_scenes"][0]["scene"], "/nonexistent/scene.pcd");
    EXPECT_FALSE(report["failed_scenes"][0]["error"].get<std::string>().empty());
    EXPECT_EQ(report["scenes"], 1);
    EXPECT_EQ(report["aims"], 2);
}
