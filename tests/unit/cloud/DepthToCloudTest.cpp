#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/DepthToCloud.h"

using namespace lasergrasp::core;

TEST(DepthToCloud, UnprojectsEveryPixelWithItsColourAndKeepsNanInvalid) {
    Frame f;
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));  // BGR
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0f));
    f.depth.at<float>(100, 200) = std::numeric_limits<float>::quiet_NaN();
    f.depth.at<float>(300, 500) = 0.8f;
    const auto cloud = depthToCloud(f, 1);
    ASSERT_EQ(cloud->width, 640u);
    ASSERT_EQ(cloud->height, 480u);
    EXPECT_FALSE(cloud->is_dense);
    const auto& p = cloud->at(500, 300);  // (column, row)
    const auto expected = f.intrinsics.unproject(500, 300, 0.8);
    EXPECT_NEAR(p.x, expected.x(), 1e-6);
    EXPECT_NEAR(p.y, expected.y(), 1e-6);
    EXPECT_FLOAT_EQ(p.z, 0.8f);
    EXPECT_EQ(p.r, 30);
    EXPECT_EQ(p.b, 10);
    EXPECT_TRUE(std::isnan(cloud->at(200, 100).z));
}

TEST(DepthToCloud, StrideDecimatesButStaysOrganized) {
    Frame f;
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(1.0f));
    const auto cloud = depthToCloud(f, 3);
    EXPECT_EQ(cloud->width, 214u);  // ceil(640 / 3)
    EXPECT_EQ(cloud->height, 160u);
    const auto expected = f.intrinsics.unproject(3 * 5, 3 * 7, 1.0);
    EXPECT_NEAR(cloud->at(5, 7).x, expected.x(), 1e-6);
    EXPECT_NEAR(cloud->at(5, 7).y, expected.y(), 1e-6);
}
