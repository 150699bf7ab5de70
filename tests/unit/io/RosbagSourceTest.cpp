// A ROS 1 bag the test writes from the real TUM frame with librosbag, read back as a source.
#ifdef LASERGRASP_WITH_ROS

#include <cmath>

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/OpenSource.h"
#include "io/SourceError.h"
#include "support/SourceFiles.h"
#include "support/TempFolder.h"
#include "support/TestData.h"

using namespace lasergrasp::core;
using lasergrasp::test::sharedDataPath;

namespace {

sensor_msgs::Image imageMessage(const cv::Mat& pixels, const std::string& encoding, double t) {
    sensor_msgs::Image m;
    m.header.stamp = ros::Time(t);
    m.width = std::uint32_t(pixels.cols), m.height = std::uint32_t(pixels.rows);
    m.encoding = encoding;
    m.step = std::uint32_t(pixels.cols * pixels.elemSize());
    const cv::Mat packed = pixels.isContinuous() ? pixels : pixels.clone();
    m.data.assign(packed.data, packed.data + packed.total() * packed.elemSize());
    return m;
}

class RosbagSource : public lasergrasp::test::TempFolderTest {
protected:
    /// A bag of `frames` real TUM frames at 30 Hz: rgb8 colour, 16UC1 depth (mm), CameraInfo.
    std::string tumBag(int frames, const std::string& depthEncoding = "16UC1",
                       double depthReceivedLateS = 0.004) {
        const cv::Mat bgr = cv::imread(sharedDataPath("tum-frame/color.png"));
        const cv::Mat units =
            cv::imread(sharedDataPath("tum-frame/depth.png"), cv::IMREAD_UNCHANGED);
        cv::Mat rgb, mm;
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        units.convertTo(mm, CV_16UC1, 1000.0 / 5000.0);
        rosbag::Bag bag;
        bag.open(path("tum.bag"), rosbag::bagmode::Write);
        sensor_msgs::CameraInfo info;
        info.K = {525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0};
        for (int i = 0; i < frames; ++i) {
            const double t = 10.0 + i / 30.0;
            bag.write("/camera/rgb/image_rect_color", ros::Time(t), imageMessage(rgb, "rgb8", t));
            bag.write("/camera/depth_registered/image_raw", ros::Time(t + depthReceivedLateS),
                      imageMessage(mm, depthEncoding, t));
            bag.write("/camera/rgb/camera_info", ros::Time(t), info);
        }
        bag.close();
        expectedColour_ = bgr;
        expectedMm_ = mm;
        return path("tum.bag");
    }

    cv::Mat expectedColour_, expectedMm_;
};

}  // namespace

TEST_F(RosbagSource, FindsTheTopicsByTypeAndGivesTheRealFrameBack) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    const auto source = openSource(SourceUri::parse("rosbag:" + tumBag(4)), {});
    EXPECT_NE(source->name().find("/camera/depth_registered/image_raw"), std::string::npos);
    EXPECT_EQ(source->info().frameCount, 4u);
    EXPECT_NEAR(source->info().rateHz, 30.0, 0.01);
    const auto frame = source->grab();
    ASSERT_TRUE(frame) << source->lastError();
    ASSERT_TRUE(frame->isValid());
    EXPECT_EQ(cv::norm(frame->color, expectedColour_, cv::NORM_INF), 0.0);
    EXPECT_DOUBLE_EQ(frame->intrinsics.fx, 525.0);
    EXPECT_DOUBLE_EQ(frame->intrinsics.cy, 239.5);
    const cv::Point p(320, 300);
    const auto mm = expectedMm_.at<std::uint16_t>(p);
    ASSERT_GT(mm, 0);
    EXPECT_FLOAT_EQ(frame->depth.at<float>(p), float(mm * 0.001));
}

TEST_F(RosbagSource, ColourAndDepthArePairedByTheirStampsNotByWhenTheBagGotThem) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    // Depth reaches the recorder 50 ms after its colour image (a busy driver): more than the
    // 20 ms pairing window in bag time, the same instant in the messages' stamps.
    const auto source = openSource(SourceUri::parse("rosbag:" + tumBag(4, "16UC1", 0.05)), {});
    EXPECT_EQ(source->info().frameCount, 4u);
    const auto frame = source->grab();
    ASSERT_TRUE(frame) << source->lastError();
    EXPECT_TRUE(frame->hasDepth());
}

TEST_F(RosbagSource, NamedTopicsAreUsedAndAColourTopicAloneIsColourOnly) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    const std::string bag = tumBag(2);
    const auto named = openSource(
        SourceUri::parse("rosbag:" + bag + "?rgb=/camera/rgb/image_rect_color&depth="), {});
    EXPECT_TRUE(named->grab()->hasDepth()) << "an empty depth option still finds it by type";
    {
        rosbag::Bag colourOnly;
        colourOnly.open(path("colour.bag"), rosbag::bagmode::Write);
        colourOnly.write("/usb_cam/image_raw", ros::Time(1.0),
                         imageMessage(expectedColour_, "bgr8", 1.0));
    }
    const auto colour = openSource(SourceUri::parse("rosbag:" + path("colour.bag")), {});
    EXPECT_FALSE(colour->info().hasDepth);
    const auto frame = colour->grab();
    ASSERT_TRUE(frame) << colour->lastError();
    EXPECT_TRUE(frame->isValid());
    EXPECT_FALSE(frame->hasDepth());
    try {
        openSource(SourceUri::parse("rosbag:" + bag + "?rgb=/nothing"), {});
        FAIL() << "a topic the bag lacks must not open";
    } catch (const SourceError& e) {
        EXPECT_NE(std::string(e.what()).find("no messages on /nothing"), std::string::npos);
    }
}

TEST_F(RosbagSource, CompressedColourAndCompressedDepthAreRead) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    tumBag(1);  // for the expected images
    std::vector<std::uint8_t> jpeg, png;
    cv::imencode(".jpg", expectedColour_, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
    cv::imencode(".png", expectedMm_, png);
    {
        rosbag::Bag bag;
        bag.open(path("compressed.bag"), rosbag::bagmode::Write);
        sensor_msgs::CompressedImage colour;
        colour.format = "rgb8; jpeg compressed bgr8";
        colour.data = jpeg;
        sensor_msgs::CompressedImage depth;
        depth.format = "16UC1; compressedDepth png";
        depth.data.assign(12, 0);  // compressed_depth_image_transport's ConfigHeader
        depth.data.insert(depth.data.end(), png.begin(), png.end());
        sensor_msgs::CameraInfo info;
        info.K = {525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0};
        bag.write("/camera/rgb/image_raw/compressed", ros::Time(5.0), colour);
        bag.write("/camera/depth/image_raw/compressedDepth", ros::Time(5.001), depth);
        bag.write("/camera/rgb/camera_info", ros::Time(5.0), info);
    }
    const auto source = openSource(SourceUri::parse("rosbag:" + path("compressed.bag")), {});
    const auto frame = source->grab();
    ASSERT_TRUE(frame) << source->lastError();
    ASSERT_TRUE(frame->isValid());
    // JPEG at quality 95 differs by about 2 levels per channel (6.2 per pixel here); swapped
    // channels or a wrong decode by tens.
    EXPECT_LT(cv::norm(frame->color, expectedColour_, cv::NORM_L1) / double(frame->color.total()),
              10.0);
    const cv::Point p(320, 300);
    EXPECT_FLOAT_EQ(frame->depth.at<float>(p), float(expectedMm_.at<std::uint16_t>(p) * 0.001));
}

TEST_F(RosbagSource, BadBagsAndEncodingsAreClearErrors) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    const auto error = lasergrasp::test::openError;
    write("garbage.bag", "not a bag at all");
    EXPECT_NE(error("rosbag:" + path("garbage.bag")).find("not a readable ROS 1 bag"),
              std::string::npos);
    {
        rosbag::Bag bag;
        bag.open(path("info-only.bag"), rosbag::bagmode::Write);
        bag.write("/camera/rgb/camera_info", ros::Time(1.0), sensor_msgs::CameraInfo());
    }
    const std::string noImages = error("rosbag:" + path("info-only.bag"));
    EXPECT_NE(noImages.find("no image topic of colour"), std::string::npos) << noImages;
    EXPECT_NE(noImages.find("/camera/rgb/camera_info"), std::string::npos) << "lists the topics";
    const auto odd = openSource(
        SourceUri::parse("rosbag:" + tumBag(1) +
                         "?rgb=/camera/rgb/image_rect_color&depth=/camera/rgb/image_rect_color"),
        {});
    EXPECT_FALSE(odd->grab());
    EXPECT_NE(odd->lastError().find("depth encoding 'rgb8'"), std::string::npos)
        << odd->lastError();
}

#endif  // LASERGRASP_WITH_ROS
