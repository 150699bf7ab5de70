#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sim/CameraPipeline.h"
#include "sim/LaserPointer.h"

using namespace lasergrasp::core;

namespace {

CameraPipelineSettings idealCamera() {
    return CameraPipelineSettings::fromParameters(ParameterSet());
}

/// A dot of the pointer of `color` at power 1 on a mid-grey cloth, through `camera`.
cv::Mat dotThrough(const std::string& color, const CameraPipelineSettings& camera) {
    ParameterSet params;
    params.set(param::sim_laser_color, color);
    cv::Mat image(120, 160, CV_8UC3, cv::Scalar(70, 80, 75));
    LaserPointer::drawDot(image, {80.4f, 60.6f}, 1.8,
                          DotLight::of(LaserSettings::fromParameters(params)));
    cv::RNG rng(1);
    CameraPipeline(camera, image.size(), 1).develop(image, rng);
    return image;
}

/// The brightest value of channel `c` within 2 px of the dot's centre.
int peak(const cv::Mat& image, int c) {
    double most = 0.0;
    cv::Mat channel;
    cv::extractChannel(image(cv::Rect(78, 58, 5, 5)), channel, c);
    cv::minMaxLoc(channel, nullptr, &most);
    return int(most);
}

}  // namespace

TEST(CameraPipeline, AnIdealCameraChangesNothing) {
    cv::Mat image(48, 64, CV_8UC3);
    cv::randu(image, 0, 256);
    const cv::Mat before = image.clone();
    CameraPipeline camera(idealCamera(), image.size(), 3);
    EXPECT_EQ(camera.expose(image, 0.5), 1.0);
    cv::RNG rng(2);
    camera.develop(image, rng);
    EXPECT_EQ(cv::norm(image, before, cv::NORM_INF), 0.0);
}

TEST(CameraPipeline, TheBayerMosaicKeepsAFlatColourAndSmearsAnEdge) {
    CameraPipelineSettings s = idealCamera();
    s.bayer = true;
    cv::Mat flat(40, 40, CV_8UC3, cv::Scalar(40, 120, 200));
    cv::RNG rng(1);
    CameraPipeline(s, flat.size(), 1).develop(flat, rng);
    const cv::Vec3b inside = flat.at<cv::Vec3b>(20, 21);
    EXPECT_NEAR(inside[0], 40, 2);
    EXPECT_NEAR(inside[1], 120, 2);
    EXPECT_NEAR(inside[2], 200, 2);
    cv::Mat edge(40, 40, CV_8UC3, cv::Scalar::all(0));
    edge(cv::Rect(20, 0, 20, 40)).setTo(cv::Scalar(0, 0, 255));
    CameraPipeline(s, edge.size(), 1).develop(edge, rng);
    EXPECT_GT(edge.at<cv::Vec3b>(20, 19)[2], 40) << "red bleeds across the edge";
}

TEST(CameraPipeline, AGreenDotClipsGreenOnlyAndCompressionLowersTheRest) {
    const cv::Mat ideal = dotThrough("green", idealCamera());
    EXPECT_EQ(peak(ideal, 1), 255);
    EXPECT_LT(peak(ideal, 0), 250) << "blue is lifted, not clipped";
    EXPECT_LT(peak(ideal, 2), 250) << "red is lifted, not clipped";
    EXPECT_GT(peak(ideal, 0), 150);
    CameraPipelineSettings webcam = idealCamera();
    webcam.chroma420 = true;
    webcam.jpegQuality = 75;
    const cv::Mat compressed = dotThrough("green", webcam);
    EXPECT_GE(peak(compressed, 1), 235);
    EXPECT_LT(peak(compressed, 0), peak(ideal, 0)) << "colour smeared over 2x2 pixels";
}

TEST(CameraPipeline, ARedDotAtPowerOneKeepsItsWhiteCore) {
    const cv::Mat ideal = dotThrough("red", idealCamera());
    for (int c = 0; c < 3; ++c) EXPECT_GE(peak(ideal, c), 245) << "channel " << c;
}

TEST(CameraPipeline, AutoExposureBrightensADarkSceneOverFrames) {
    CameraPipelineSettings s = idealCamera();
    s.autoExposure = true;
    CameraPipeline camera(s, cv::Size(32, 32), 1);
    double gain = 1.0;
    for (int i = 0; i < 40; ++i) {
        cv::Mat dark(32, 32, CV_8UC3, cv::Scalar::all(40));
        const double next = camera.expose(dark, i / 30.0);
        EXPECT_GE(next, gain) << "frame " << i;
        gain = next;
    }
    EXPECT_NEAR(gain, s.exposureTarget / 40.0, 0.1);
}

TEST(CameraPipeline, FlickerSwingsTheLampLitPatchOnly) {
    CameraPipelineSettings s = idealCamera();
    s.flickerAmplitude = 0.3;
    s.flickerHz = 2.0;
    CameraPipeline camera(s, cv::Size(160, 120), 5);
    double lowest = 255.0;
    double highest = 0.0;
    cv::Mat sum(120, 160, CV_64FC1, cv::Scalar(0.0));
    for (int i = 0; i < 15; ++i) {
        cv::Mat frame(120, 160, CV_8UC3, cv::Scalar::all(100));
        camera.expose(frame, i / 30.0);
        const double mean = cv::mean(frame)[0];
        lowest = std::min(lowest, mean);
        highest = std::max(highest, mean);
    }
    EXPECT_GT(highest - lowest, 2.0) << "the patch's light swings";
    cv::Mat frame(120, 160, CV_8UC3, cv::Scalar::all(100));
    camera.expose(frame, 0.125);  // the swing's peak at 2 Hz
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    double least = 0.0;
    double most = 0.0;
    cv::minMaxLoc(grey, &least, &most);
    EXPECT_NEAR(least, 100.0, 2.0) << "far from the lamp nothing changes";
    EXPECT_GT(most, 120.0) << "under the lamp the light rises by up to 30 %";
}
