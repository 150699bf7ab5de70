#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "eval/HandTurnedRecording.h"
#include "io/OpenSource.h"
#include "pose/GuidedCapture.h"
#include "support/TempFolder.h"

using namespace lasergrasp::core;

namespace {

constexpr double kDeg = M_PI / 180.0;

class HandTurnedRecording : public lasergrasp::test::TempFolderTest {};

}  // namespace

TEST(HandTurnScript, TurnsUnevenlyWithRestsAHalfTurnAndAnOvershoot) {
    const std::vector<HandTurnFrame> script = handTurnScript(6, 3);
    EXPECT_EQ(script.size(), handTurnScript(6, 3).size());
    EXPECT_FALSE(script.front().handAngleRad);
    double most = 0.0;
    int handFrames = 0;
    for (const HandTurnFrame& f : script) {
        most = std::max(most, f.yawRad);
        handFrames += f.handAngleRad ? 1 : 0;
    }
    EXPECT_GT(handFrames, 30);
    EXPECT_GT(most, 5.0 * 60.0 * kDeg - 4.0 * kDeg);  // the last view's turn, and no full turn
    EXPECT_LT(most, 2.0 * M_PI);
}

TEST_F(HandTurnedRecording, AGuidedCaptureOfItTakesTheMeasuredTurnsOfTheRests) {
    const auto report =
        writeHandTurnedRecording(ObjectKind::Banana, 3, 1, path("banana"), ParameterSet());
    ASSERT_GT(report.frames, 100);
    // Rests: the start, half-way, view 1, past view 2, view 2 (handTurnScript).
    ASSERT_EQ(report.restYawsRad.size(), 5u);
    auto source = openSource(SourceUri::parse("tum:" + path("banana")), {});
    GuidedCapture capture("banana", ObjectKind::Banana, 3, ParameterSet());
    bool handSeen = false;
    while (!capture.state().done) {
        const auto frame = source->grab();
        if (!frame) break;
        handSeen |= capture.update(*frame).hint.rfind("hand in view", 0) == 0;
    }
    ASSERT_TRUE(capture.state().done) << capture.state().hint;
    EXPECT_TRUE(handSeen);
    const TemplateLibrary library = capture.library(source->name());
    ASSERT_EQ(library.k, 3);
    // The views are taken at the rests that end each turn, as measured: within 4 deg.
    EXPECT_NEAR(library.views[1].yawRad / kDeg, report.restYawsRad[2] / kDeg, 4.0);
    EXPECT_NEAR(library.views[2].yawRad / kDeg, report.restYawsRad[4] / kDeg, 4.0);
}

TEST_F(HandTurnedRecording, SixViewsFollowTurnsThatLeaveTheCentroidInPlace) {
    const auto report =
        writeHandTurnedRecording(ObjectKind::Banana, 6, 1, path("banana"), ParameterSet());
    ASSERT_GT(report.frames, 300);
    // Seed 1's rests (handTurnScript): the start; half-way and view 1; past view 2 and view 2;
    // past view 3 and view 3; half-way and view 4; view 5. The turn from half-way to view 1
    // leaves the banana's centroid nearly in place.
    ASSERT_EQ(report.restYawsRad.size(), 10u);
    const std::vector<std::size_t> viewRests{0, 2, 4, 6, 8, 9};
    auto source = openSource(SourceUri::parse("tum:" + path("banana")), {});
    GuidedCapture capture("banana", ObjectKind::Banana, 6, ParameterSet());
    while (!capture.state().done) {
        const auto frame = source->grab();
        if (!frame) break;
        capture.update(*frame);
    }
    ASSERT_TRUE(capture.state().done) << capture.state().hint;
    const TemplateLibrary library = capture.library(source->name());
    ASSERT_EQ(library.k, 6);
    // The views are taken at the rests that end each turn, as measured: within 1.5 deg.
    for (std::size_t i = 1; i < viewRests.size(); ++i) {
        EXPECT_NEAR(library.views[i].yawRad / kDeg, report.restYawsRad[viewRests[i]] / kDeg, 1.5)
            << "view " << i;
    }
}
