#include <gtest/gtest.h>

#include "sensor/Frame.h"

using namespace lasergrasp::core;

TEST(Frame, ValidWithAColourImageAndAnyDepthOfTheRightSizeAndType) {
    Frame f;
    EXPECT_FALSE(f.isValid());
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
    EXPECT_TRUE(f.isValid()) << "colour only (a video)";
    EXPECT_FALSE(f.hasDepth());
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.0f));
    EXPECT_TRUE(f.isValid());
    EXPECT_TRUE(f.hasDepth());
    f.color = cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(0));
    EXPECT_FALSE(f.isValid()) << "colour must be BGR";
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
    f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000));
    EXPECT_FALSE(f.isValid()) << "depth must be metric float";
    f.depth = cv::Mat(240, 320, CV_32FC1, cv::Scalar(1.0f));
    EXPECT_FALSE(f.isValid()) << "size must match the intrinsics";
}

TEST(Frame, SharedFramesAreImmutableValues) {
    Frame f;
    f.sequence = 7;
    f.timestampS = 0.25;
    f.color = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(3));
    const FramePtr shared = std::make_shared<const Frame>(f);
    // The published copy does not see later changes to the fields it was copied from.
    f.sequence = 8;
    f.timestampS = 0.5;
    EXPECT_EQ(shared->sequence, 7u);
    EXPECT_DOUBLE_EQ(shared->timestampS, 0.25);
    // cv::Mat copies share their pixels: a producer that draws into a published image must clone
    // it first (reassigning the Mat, as every producer does, leaves the published copy alone).
    f.color = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(9));
    EXPECT_EQ(shared->color.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 3, 3));
}
