#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "vision/Preprocessor.h"

using namespace lasergrasp::core;

namespace {
cv::Vec3b hsvOf(const cv::Vec3b& bgr) {
    cv::Mat px(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hsv;
    cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
    return hsv.at<cv::Vec3b>(0, 0);
}

ParameterSet onlySaturation() {
    ParameterSet p;
    p.set(param::vision_preprocess_median_enabled, false);
    return p;
}
}  // namespace

TEST(Preprocessor, LiftsWeakSaturationByTheBoostAsHandComputed) {
    // BGR (100, 110, 120): V = 120, S = 255 * (120 - 100) / 120 = 42.5 -> 43 (not weak).
    // BGR (110, 115, 120): S = 255 * 10 / 120 = 21.25 -> 21 (weak) -> 71 after the lift.
    cv::Mat img(1, 2, CV_8UC3);
    img.at<cv::Vec3b>(0, 0) = {100, 110, 120};
    img.at<cv::Vec3b>(0, 1) = {110, 115, 120};
    ASSERT_EQ(hsvOf(img.at<cv::Vec3b>(0, 0))[1], 43);
    ASSERT_EQ(hsvOf(img.at<cv::Vec3b>(0, 1))[1], 21);
    const cv::Mat out = Preprocessor(onlySaturation()).apply(img);
    EXPECT_NEAR(hsvOf(out.at<cv::Vec3b>(0, 0))[1], 43, 1) << "S >= 40 is left alone";
    EXPECT_NEAR(hsvOf(out.at<cv::Vec3b>(0, 1))[1], 71, 2) << "0 < S < 40 gets S + 50";
    EXPECT_NEAR(hsvOf(out.at<cv::Vec3b>(0, 1))[2], 120, 1) << "V is unchanged";
}

TEST(Preprocessor, GreyAndSaturatedPixelsAreUnchanged) {
    cv::Mat img(1, 2, CV_8UC3);
    img.at<cv::Vec3b>(0, 0) = {128, 128, 128};  // S = 0: not in the open range
    img.at<cv::Vec3b>(0, 1) = {0, 0, 255};      // pure red, S = 255
    const cv::Mat out = Preprocessor(onlySaturation()).apply(img);
    EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(128, 128, 128));
    EXPECT_EQ(out.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 255));
}

TEST(Preprocessor, MedianRemovesSaltAndPepperAndStepsCanBeSwitchedOff) {
    cv::Mat img(9, 9, CV_8UC3, cv::Scalar(50, 60, 70));
    img.at<cv::Vec3b>(4, 4) = {255, 255, 255};  // salt
    img.at<cv::Vec3b>(2, 6) = {0, 0, 0};        // pepper
    ParameterSet p;
    p.set(param::vision_preprocess_saturation_enabled, false);
    const cv::Mat filtered = Preprocessor(p).apply(img);
    EXPECT_EQ(filtered.at<cv::Vec3b>(4, 4), cv::Vec3b(50, 60, 70));
    EXPECT_EQ(filtered.at<cv::Vec3b>(2, 6), cv::Vec3b(50, 60, 70));

    p.set(param::vision_preprocess_median_enabled, false);
    const cv::Mat untouched = Preprocessor(p).apply(img);
    EXPECT_EQ(cv::norm(untouched, img, cv::NORM_INF), 0.0);
    EXPECT_NE(untouched.data, img.data) << "the input is never modified in place";
}
