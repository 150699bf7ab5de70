#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "eval/FootageEvaluation.h"
#include "io/OpenSource.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "support/TempFolder.h"

using namespace lasergrasp::core;

namespace {
class FootageEvaluation : public lasergrasp::test::TempFolderTest {};
}  // namespace

TEST_F(FootageEvaluation, ScoresTheDetectorInSequenceOnAColourOnlyRecording) {
    // Simulated footage written as an image folder (colour only), labelled from its truth:
    // half the frames with the dot on the table-top objects, half with the laser off.
    ParameterSet on, off;
    off.set(param::sim_laser_enabled, false);
    std::map<std::uint64_t, LaserLabel> labels;
    std::filesystem::create_directories(path("frames"));
    for (int i = 0; i < 16; ++i) {
        SimulatedSource source(demoScene(), i < 8 ? on : off, false);
        std::optional<SimulatedFrame> frame;
        for (int k = 0; k <= i; ++k) frame = source.grabWithTruth();
        char name[32];
        std::snprintf(name, sizeof name, "frames/%03d.png", i);
        cv::imwrite(path(name), frame->frame.color);
        const LaserTruth& laser = frame->truth.laser;
        labels[std::uint64_t(i)] = {laser.visible, laser.pixel, std::nullopt};
    }
    const auto source = openSource(SourceUri::parse("images:" + path("frames")), {});
    const FootageScore score = evaluateFootage(*source, labels, ParameterSet());
    EXPECT_EQ(score.frames, 16);
    EXPECT_EQ(score.labelled, 16);
    EXPECT_EQ(score.dotless + score.visible, 16);
    EXPECT_GE(score.visible, 6);
    EXPECT_GE(score.hits4, score.visible - 1) << score.toJson();
    EXPECT_LE(score.falseOnDotless, 1) << score.toJson();
    EXPECT_EQ(score.msPerFrame.size(), 16u);
    EXPECT_NE(score.toJson().find("\"fp_rate\""), std::string::npos);
}
