#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pipeline/DetectionEvaluation.h"
#include "sim/SceneLoader.h"

using namespace lasergrasp::core;

TEST(DetectionEvaluation, ReportsEveryFigureForEveryVariantOnTheSameFrames) {
    DetectionEvalOptions options;
    options.frames = 100;
    options.seed = 5;
    ParameterSet slowLock;
    slowLock.set("vision.lock.dwell_frames", 30);  // longer than an episode: never locks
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
        for (const char* key : {"laser_recall", "laser_precision", "laser_px_error_p50",
                                "laser_drowned_frames", "lock_accuracy", "false_lock_rate",
                                "ms_per_frame_p50", "ms_per_frame_p95", "proposal_ms_p50"}) {
            EXPECT_TRUE(d.contains(key)) << name << " lacks " << key;
        }
        EXPECT_EQ(d["frames"], 100);
    }
    const auto& good = report["detectors"]["default"];
    EXPECT_GT(good["laser_recall"].get<double>(), 0.95);
    EXPECT_GT(good["lock_accuracy"].get<double>(), 0.9);
    // Same laser detector on the same frames: identical laser figures.
    EXPECT_EQ(good["laser_recall"], report["detectors"]["never-locks"]["laser_recall"]);
    // A lock that never engages disagrees with the ideal lock whenever that one is locked.
    EXPECT_LT(report["detectors"]["never-locks"]["lock_accuracy"].get<double>(),
              good["lock_accuracy"].get<double>());
}
