#include <gtest/gtest.h>

#include "sensor/Frame.h"

using namespace lasergrasp::core;

TEST(Frame, ValidOnlyWithBothImagesOfTheRightSizeAndType) {
    Frame f;
    EXPECT_FALSE(f.isValid());
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
    EXPECT_FALSE(f.isValid()) << "no depth";
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.0f));
    EXPECT_TRUE(f.isValid());
    f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000));
    EXPECT_FALSE(f.isValid()) << "depth must be metric float";
    f.depth = cv::Mat(240, 320, CV_32FC1, cv::Scalar(1.0f));
    EXPECT_FALSE(f.isValid()) << "size must match the intrinsics";
}

TEST(Frame, SharedFramesAreImmutableValues) {
    Frame f;
    f.sequence = 7;
    f.truth = GroundTruth{};
    f.truth->laser.hitObjectId = 3;
    const FramePtr shared = std::make_shared<const Frame>(f);
    f.truth->laser.hitObjectId = 4;  // the published copy does not see later changes
    EXPECT_EQ(shared->truth->laser.hitObjectId, 3);
    EXPECT_EQ(shared->sequence, 7u);
}
