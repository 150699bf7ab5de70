#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <opencv2/imgcodecs.hpp>

#include "cloud/DepthToCloud.h"
#include "support/TestData.h"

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

TEST(DepthToCloud, MatchesPclsOwnCloudOfARealKinectFrameWithinAMillimetre) {
    LASERGRASP_REQUIRE_SHARED_DATA("kinect-frame/cloud.pcd");
    const cv::Mat depthMm = cv::imread(lasergrasp::test::sharedDataPath("kinect-frame/depth.tiff"),
                                       cv::IMREAD_UNCHANGED);
    const cv::Mat rgb = cv::imread(lasergrasp::test::sharedDataPath("kinect-frame/rgb.tiff"));
    ASSERT_EQ(depthMm.type(), CV_16UC1);
    ASSERT_FALSE(rgb.empty());
    pcl::PointCloud<pcl::PointXYZRGBA> reference;
    ASSERT_EQ(
        pcl::io::loadPCDFile(lasergrasp::test::sharedDataPath("kinect-frame/cloud.pcd"), reference),
        0);
    ASSERT_EQ(reference.width, 640u);
    ASSERT_EQ(reference.height, 480u);

    Frame frame;  // intrinsics.xml: fx = fy = 525, cx = 320, cy = 240, depth in millimetres
    frame.intrinsics.fx = frame.intrinsics.fy = 525.0;
    frame.intrinsics.cx = 320.0;
    frame.intrinsics.cy = 240.0;
    depthMm.convertTo(frame.depth, CV_32F, 0.001);
    frame.depth.setTo(std::numeric_limits<float>::quiet_NaN(), depthMm == 0);
    frame.color = rgb;
    const auto cloud = depthToCloud(frame, 1);

    int compared = 0, validityDiffers = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
        const auto& a = cloud->points[i];
        const auto& b = reference.points[i];
        if (std::isfinite(a.z) != std::isfinite(b.z)) ++validityDiffers;
        if (!std::isfinite(a.z) || !std::isfinite(b.z)) continue;
        worst = std::max(worst, double((a.getVector3fMap() - b.getVector3fMap()).norm()));
        ++compared;
    }
    EXPECT_GT(compared, 200000);
    EXPECT_EQ(validityDiffers, 0);
    EXPECT_LE(worst, 0.001) << "largest point difference " << worst << " m";
    std::cout << compared << " valid points compared, largest difference " << worst * 1000.0
              << " mm\n";
}
