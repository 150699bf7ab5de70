#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sim/LaserPointer.h"
#include "vision/AddedLight.h"

using namespace lasergrasp::core;

namespace {

/// A beige table (sigma 2 noise, `seed`) with a clipped white highlight at (300, 200).
cv::Mat tableWithHighlight(int seed) {
    cv::Mat image(240, 400, CV_8UC3, cv::Scalar(170, 195, 220));
    cv::Mat noise(image.size(), CV_16SC3);
    cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::Mat wide;
    image.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(image, CV_8UC3);
    cv::circle(image, {300, 200}, 6, cv::Scalar::all(255), cv::FILLED);
    return image;
}

/// The colour of a red pointer's halo (B, G, R shares).
const cv::Vec3f kRedHalo(0.1f, 0.1f, 1.0f);

/// Feeds `frames` noisy frames of the static scene, learning each one (no dot).
void learnScene(AddedLight& model, int frames) {
    for (int i = 0; i < frames; ++i) {
        model.measure(tableWithHighlight(100 + i));
        model.learn(std::nullopt);
    }
}

}  // namespace

TEST(AddedLight, IsReadyOnlyAfterSteadyFramesAndTheHighlightAddsNothing) {
    AddedLight model;
    learnScene(model, 3);
    model.measure(tableWithHighlight(7));
    EXPECT_FALSE(model.ready()) << "4 steady frames are needed";
    model.learn(std::nullopt);
    model.measure(tableWithHighlight(8));
    EXPECT_TRUE(model.ready());
    EXPECT_LT(model.peakNear({300.f, 200.f}, 6), 40.0) << "a static highlight adds no light";
    EXPECT_LT(model.changedShare(), 0.001);
}

TEST(AddedLight, MeasuresTheDotsLightEvenInsideAHighlightAndOnlyThere) {
    AddedLight model;
    learnScene(model, 10);
    cv::Mat frame = tableWithHighlight(50);
    LaserPointer::drawDot(frame, {306.f, 200.f}, 2.0, 1.0);  // half on the clipped highlight
    LaserPointer::drawDot(frame, {100.f, 100.f}, 2.0, 1.0);
    model.measure(frame);
    ASSERT_TRUE(model.ready());
    // At most 85 + 60 + 35 on this beige before the 8-bit sensor clips.
    EXPECT_GT(model.peakNear({100.f, 100.f}, 2), 150.0);
    EXPECT_GT(model.peakNear({306.f, 200.f}, 3), 100.0) << "the unclipped side of the dot shows";
    EXPECT_LT(model.peakNear({200.f, 50.f}, 10), 40.0) << "nothing changed there";
}

TEST(AddedLight, TheGuardKeepsAStillDotOutOfTheBackground) {
    AddedLight guarded, unguarded;
    learnScene(guarded, 6);
    learnScene(unguarded, 6);
    const cv::Point2f dot(150.f, 120.f);
    for (int i = 0; i < 80; ++i) {
        cv::Mat frame = tableWithHighlight(200 + i);
        LaserPointer::drawDot(frame, dot, 2.0, 1.0);
        guarded.measure(frame);
        guarded.learn(dot);
        unguarded.measure(frame);
        unguarded.learn(std::nullopt);
    }
    EXPECT_GT(guarded.peakNear(dot, 2), 150.0) << "still new after 80 frames";
    EXPECT_LT(unguarded.peakNear(dot, 2), 60.0) << "absorbed at 5 % per frame without the guard";
}

TEST(AddedLight, ASceneThatChangesAsAWholeIsLearntAgain) {
    // A textured table, then the camera bumped by 15 px: most pixels change, not by one gain.
    cv::Mat blocks(24, 40, CV_8UC3), texture;
    cv::randu(blocks, cv::Scalar::all(40), cv::Scalar::all(220));
    cv::resize(blocks, texture, {400, 240}, 0, 0, cv::INTER_NEAREST);
    AddedLight model;
    for (int i = 0; i < 10; ++i) {
        model.measure(texture);
        model.learn(std::nullopt);
    }
    cv::Mat bumped;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 15, 0, 1, 0);
    cv::warpAffine(texture, bumped, shift, texture.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    model.measure(bumped);
    EXPECT_FALSE(model.ready());
    EXPECT_GT(model.changedShare(), 0.05);
    model.learn(std::nullopt);
    for (int i = 0; i < 4; ++i) {
        model.measure(bumped);
        model.learn(std::nullopt);
    }
    model.measure(bumped);
    EXPECT_TRUE(model.ready()) << "the new scene is the background now";
    EXPECT_LT(model.peakNear({100.f, 100.f}, 5), 40.0);
}

TEST(AddedLight, AWebcamsNoiseAloneNeverLearnsTheSceneAgain) {
    // Noise of sigma 15 per channel (a noisy webcam, photon noise at these levels): about one
    // pixel in seven adds 40 levels (B + G + R) by chance, far over the 1 % that means "the
    // scene moved"; block means of 16 pixels take it down to sigma 4.
    AddedLight model;
    const cv::Mat table(240, 400, CV_8UC3, cv::Scalar(150, 160, 170));
    for (int i = 0; i < 12; ++i) {
        cv::Mat noise(table.size(), CV_16SC3), wide, noisy;
        cv::RNG(300 + i).fill(noise, cv::RNG::NORMAL, 0, 15);
        table.convertTo(wide, CV_16SC3);
        wide += noise;
        wide.convertTo(noisy, CV_8UC3);
        model.measure(noisy);
        model.learn(std::nullopt);
    }
    EXPECT_TRUE(model.ready()) << "changed share " << model.changedShare();
    EXPECT_LT(model.changedShare(), 0.01);
}

TEST(AddedLight, FollowsAnExposureStepWithoutLosingTheDot) {
    AddedLightSettings settings = AddedLightSettings::fromParameters(ParameterSet());
    AddedLight following(settings);
    settings.followGain = false;
    AddedLight restarting(settings);
    learnScene(following, 10);
    learnScene(restarting, 10);
    // Auto exposure opens by 15 % while the dot is on the table.
    cv::Mat frame;
    tableWithHighlight(60).convertTo(frame, CV_8UC3, 1.15);
    LaserPointer::drawDot(frame, {100.f, 100.f}, 2.0, 1.0);
    following.measure(frame);
    restarting.measure(frame);
    EXPECT_FALSE(restarting.ready()) << "the whole image brightened";
    ASSERT_TRUE(following.ready()) << "changed share " << following.changedShare();
    // At most 60 + 31 + 2 on the brighter table (195, 224, 253) before the sensor clips.
    EXPECT_GT(following.peakNear({100.f, 100.f}, 2), 80.0) << "the dot still adds its light";
    EXPECT_LT(following.peakNear({200.f, 50.f}, 10), 40.0) << "the brighter table adds none";
}

TEST(AddedLight, FollowsALampFlickeringOnPartOfTheTable) {
    AddedLightSettings settings = AddedLightSettings::fromParameters(ParameterSet());
    AddedLight following(settings);
    settings.gainCellPx = 0;  // one gain for the whole image
    AddedLight global(settings);
    learnScene(following, 10);
    learnScene(global, 10);
    // A lamp brightens a soft patch a third of the image across by up to 20 %, as
    // sim.camera.flicker_amplitude does, while the dot is on the table outside it.
    cv::Mat frame = tableWithHighlight(70), light;
    cv::Mat patch(frame.size(), CV_32FC1);
    for (int y = 0; y < patch.rows; ++y) {
        for (int x = 0; x < patch.cols; ++x) {
            const double d2 = (x - 150.0) * (x - 150.0) + (y - 120.0) * (y - 120.0);
            patch.at<float>(y, x) = float(1.0 + 0.2 * std::exp(-0.5 * d2 / (65.0 * 65.0)));
        }
    }
    frame.convertTo(light, CV_32FC3);
    cv::Mat gain3;
    cv::merge(std::vector<cv::Mat>{patch, patch, patch}, gain3);
    light = light.mul(gain3);
    light.convertTo(frame, CV_8UC3);
    LaserPointer::drawDot(frame, {340.f, 60.f}, 2.0, 1.0);
    following.measure(frame);
    global.measure(frame);
    EXPECT_FALSE(global.ready()) << "one gain cannot follow the patch: changed share "
                                 << global.changedShare();
    ASSERT_TRUE(following.ready()) << "changed share " << following.changedShare();
    EXPECT_GT(following.peakNear({340.f, 60.f}, 2), 80.0) << "the dot still adds its light";
    EXPECT_LT(following.peakNear({150.f, 120.f}, 10), 40.0) << "the lamp's patch adds none";
}

TEST(AddedLight, AClippedHighlightAddsNothingWhenTheExposureCloses) {
    AddedLight model;
    learnScene(model, 10);
    // Auto exposure closes by 15 %: the table darkens, the highlight is still clipped (its
    // light was far above the clipping level).
    cv::Mat frame;
    tableWithHighlight(61).convertTo(frame, CV_8UC3, 0.85);
    cv::circle(frame, {300, 200}, 6, cv::Scalar::all(255), cv::FILLED);
    model.measure(frame);
    ASSERT_TRUE(model.ready()) << "changed share " << model.changedShare();
    EXPECT_LT(model.peakNear({300.f, 200.f}, 3), 40.0) << "the clipped highlight adds nothing";
}

TEST(AddedLight, BadImagesThrowAndADisabledModelIsNeverReady) {
    AddedLight model;
    EXPECT_THROW(model.measure(cv::Mat()), std::invalid_argument);
    EXPECT_THROW(model.measure(cv::Mat(10, 10, CV_8UC1)), std::invalid_argument);
    AddedLightSettings off = AddedLightSettings::fromParameters(ParameterSet());
    off.enabled = false;
    AddedLight disabled(off);
    learnScene(disabled, 10);
    disabled.measure(tableWithHighlight(1));
    EXPECT_FALSE(disabled.ready());
    EXPECT_EQ(disabled.peakNear({10.f, 10.f}, 3), 0.0);
}

TEST(AddedLight, ADotInTheFirstFrameLeavesItsPlaceUnknownUntilItMoves) {
    AddedLight model;
    const cv::Point2f dot(150.f, 120.f);
    cv::Mat first = tableWithHighlight(1);
    LaserPointer::drawDot(first, dot, 2.0, 1.0);
    model.measure(first);
    model.learn(dot);
    EXPECT_FALSE(model.knownNear(dot, 3)) << "the first background holds the dot's light";
    EXPECT_TRUE(model.knownNear({300.f, 200.f}, 3));
    model.measure(tableWithHighlight(2));
    model.learn(cv::Point2f(60.f, 60.f));  // the dot is elsewhere now
    EXPECT_TRUE(model.knownNear(dot, 3));
}

TEST(AddedLight, CentresADotHalfOnAClippedHighlightOnTheLightItAdds) {
    AddedLight model;
    learnScene(model, 10);
    cv::Mat frame = tableWithHighlight(60);
    const cv::Point2f truth(304.3f, 203.6f);  // its core and one side of its halo clip
    LaserPointer::drawDot(frame, truth, 1.5, 1.0);
    model.measure(frame);
    ASSERT_TRUE(model.ready());
    const cv::Point2f start(302.0f, 202.0f);
    // drawDot's halo: sigma 1.5 r + 0.8.
    const cv::Point2f found = model.spotCentre(start, 3.05, 3, kRedHalo);
    EXPECT_LT(cv::norm(found - truth), 0.5) << found;
    // The centroid of the added light is pulled away from the clipped side.
    cv::Mat added = model.added()(cv::Rect(292, 192, 25, 25)).clone();
    const cv::Moments m = cv::moments(cv::max(added, 0.0f));
    const cv::Point2f centroid(float(292 + m.m10 / m.m00), float(192 + m.m01 / m.m00));
    EXPECT_GT(cv::norm(centroid - truth), 1.0) << centroid;
}

TEST(AddedLight, SpotCentreKeepsTheStartWithoutAnyAddedLight) {
    AddedLight model;
    const cv::Point2f start(50.0f, 60.0f);
    EXPECT_EQ(model.spotCentre(start, 2.6, 3, kRedHalo), start) << "nothing measured yet";
    learnScene(model, 10);
    model.measure(tableWithHighlight(61));
    const cv::Point2f found = model.spotCentre(start, 2.6, 3, kRedHalo);
    EXPECT_LE(cv::norm(found - start), 3.0 * std::sqrt(2.0)) << "stays within the search";
}
