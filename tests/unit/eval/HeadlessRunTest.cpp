#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "eval/HeadlessRun.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

using namespace lasergrasp::core;

TEST(HeadlessRun, ReportsTheSegmentationsStepsAndTheFramesWithTheLockedObject) {
    const ParameterSet params;
    const HeadlessRunReport report =
        runHeadless(std::make_unique<SimulatedSource>(demoScene(), params, false),
                    std::make_unique<Pipeline>(params), 20, true);
    ASSERT_EQ(report.frames, 20u) << report.lastError;
    for (const char* stage : {"laser", "segmentation", "segmentation/clusters",
                              "segmentation/plane", "segmentation/concave split"}) {
        ASSERT_TRUE(report.stageMs.count(stage)) << stage;
        EXPECT_GT(report.stageMs.at(stage).second, 0.0) << stage;
    }
    // The demo's laser comes to rest on an object within the 20 frames; on every frame locked
    // from then on, Eq. (1) finds the object's cluster.
    EXPECT_GT(report.lockedFrames, 0u);
    EXPECT_EQ(report.determinedFrames, report.lockedFrames);
    const auto json = nlohmann::json::parse(report.toJson());
    EXPECT_EQ(json["locked_frames"].get<std::uint64_t>(), report.lockedFrames);
    EXPECT_TRUE(json["stages_ms"].contains("segmentation/clusters"));
    // The first lock comes once the dot has settled and the dwell has passed: not at once.
    EXPECT_GE(report.firstLockFrame, 3);
    EXPECT_GT(report.firstLockS, 0.0);
    EXPECT_EQ(json["first_lock_frame"].get<std::int64_t>(), report.firstLockFrame);
}

TEST(HeadlessRun, ScoresTheLockAgainstTheSimulationsTruthOnFramesWhoseDotRests) {
    const ParameterSet params;
    auto simulation = std::make_unique<SimulatedSource>(demoScene(), params, false);
    SimulatedSource* truth = simulation.get();
    const HeadlessRunReport report =
        runHeadless(std::move(simulation), std::make_unique<Pipeline>(params), 40, true, truth);
    ASSERT_EQ(report.frames, 40u) << report.lastError;
    // The scripted dot rests on its first object from about frame 6 (0.2 s) on.
    EXPECT_GT(report.restingFrames, 20u);
    EXPECT_LE(report.restingFrames, report.frames);
    EXPECT_EQ(report.lockedWhileResting, report.restingFrames);
    const auto json = nlohmann::json::parse(report.toJson());
    EXPECT_EQ(json["resting_frames"].get<std::uint64_t>(), report.restingFrames);

    // Without the truth there is nothing to score against.
    const HeadlessRunReport blind =
        runHeadless(std::make_unique<SimulatedSource>(demoScene(), params, false),
                    std::make_unique<Pipeline>(params), 10, true);
    EXPECT_EQ(blind.restingFrames, 0u);
}
