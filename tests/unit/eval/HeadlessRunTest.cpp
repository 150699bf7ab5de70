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
}
