// Every recorded source type on real files from ../shared/data: the TUM frame, the Kinect
// frame (PNG/TIFF, its organized PCD), mOSD scenes, a video written from real frames.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "io/DepthImage.h"
#include "io/OpenSource.h"
#include "io/SourceError.h"
#include "io/TumSequence.h"
#include "support/SourceFiles.h"
#include "support/TempFolder.h"
#include "support/TestData.h"

using namespace lasergrasp::core;
using lasergrasp::test::sharedDataPath;
namespace fs = std::filesystem;

namespace {

class RecordedSources : public lasergrasp::test::TempFolderTest {
protected:
    std::string tumFolder(int frames, const std::string& intrinsics = "") {
        return lasergrasp::test::writeRealTumFolder(path("tum"), frames, intrinsics);
    }

    static std::string errorOf(const std::string& uri) { return lasergrasp::test::openError(uri); }
};

constexpr const char* kRosDefault = R"({"fx":525,"fy":525,"cx":319.5,"cy":239.5})";

}  // namespace

TEST_F(RecordedSources, TumSequenceGivesColourAndMetricDepthOfTheRealFrame) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    const auto source = openSource(SourceUri::parse("tum:" + tumFolder(3, kRosDefault)), {});
    const auto frame = source->grab();
    ASSERT_TRUE(frame) << source->lastError();
    ASSERT_TRUE(frame->isValid());
    ASSERT_TRUE(frame->hasDepth());
    EXPECT_DOUBLE_EQ(frame->intrinsics.fx, 525.0);
    const cv::Mat raw = cv::imread(sharedDataPath("tum-frame/depth.png"), cv::IMREAD_UNCHANGED);
    int checked = 0;
    for (int v = 0; v < raw.rows; v += 37) {
        for (int u = 0; u < raw.cols; u += 41) {
            const auto units = raw.at<std::uint16_t>(v, u);
            const float z = frame->depth.at<float>(v, u);
            if (units == 0) {
                EXPECT_TRUE(std::isnan(z));
            } else {
                EXPECT_FLOAT_EQ(z, float(units / 5000.0));
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 50);
    EXPECT_EQ(source->info().frameCount, 3u);
    EXPECT_NEAR(source->info().rateHz, 30.0, 0.01);
}

TEST_F(RecordedSources, TumIntrinsicsComeFromTheFolderTheUriOrTheFreiburgName) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/depth.png");
    const std::string dir = tumFolder(1);
    EXPECT_NE(errorOf("tum:" + dir).find("intrinsics are unknown"), std::string::npos);
    const auto fr1 = openSource(SourceUri::parse("tum:" + dir + "?camera=freiburg1"), {});
    EXPECT_DOUBLE_EQ(fr1->grab()->intrinsics.fx, 517.3);
    const auto given = openSource(SourceUri::parse("tum:" + dir + "?fx=1&fy=2&cx=3&cy=4"), {});
    EXPECT_DOUBLE_EQ(given->grab()->intrinsics.cy, 4.0);
    fs::rename(dir, path("rgbd_dataset_freiburg3_long_office"));
    const auto named =
        openSource(SourceUri::parse("tum:" + path("rgbd_dataset_freiburg3_long_office")), {});
    EXPECT_DOUBLE_EQ(named->grab()->intrinsics.fx, 535.4);
}

TEST_F(RecordedSources, TumPairsByNearestTimeWithin20ms) {
    const std::string dir = path("pairs");
    write("pairs/rgb.txt", "1.000 rgb/a.png\n1.100 rgb/b.png\n1.200 rgb/c.png\n");
    write("pairs/depth.txt", "0.995 depth/a.png\n1.130 depth/b.png\n1.205 depth/c.png\n");
    write("pairs/intrinsics.json", kRosDefault);
    TumSequence tum(SourceUri::parse("tum:" + dir));
    EXPECT_EQ(tum.size(), 2u) << "b's depth is 30 ms away";
    EXPECT_EQ(tum.unpaired(), 1u);
    EXPECT_NEAR(tum.timestampS(1), 0.2, 1e-9);
}

TEST_F(RecordedSources, BrokenTumFoldersAreClearErrorsNamingTheFile) {
    EXPECT_NE(errorOf("tum:" + path("absent")).find("no such folder"), std::string::npos);
    write("only-rgb/rgb.txt", "1.0 rgb/a.png\n");
    EXPECT_NE(errorOf("tum:" + path("only-rgb")).find("no depth.txt"), std::string::npos);
    write("bad/rgb.txt", "1.0 rgb/a.png\nnot a line\n");
    write("bad/depth.txt", "1.0 depth/a.png\n");
    EXPECT_NE(errorOf("tum:" + path("bad")).find("rgb.txt, line 2"), std::string::npos);
    write("far/rgb.txt", "1.0 rgb/a.png\n");
    write("far/depth.txt", "2.0 depth/a.png\n");
    EXPECT_NE(errorOf("tum:" + path("far")).find("within 20 ms"), std::string::npos);
}

TEST_F(RecordedSources, TumDepthOfAnotherSizeOrTypeIsAnErrorOfThatFrame) {
    LASERGRASP_REQUIRE_SHARED_DATA("tum-frame/color.png");
    write("odd/rgb.txt", "1.0 rgb.png\n2.0 rgb.png\n");
    write("odd/depth.txt", "1.0 small.png\n2.0 colour-as-depth.png\n");
    write("odd/intrinsics.json", kRosDefault);
    fs::copy_file(sharedDataPath("tum-frame/color.png"), path("odd/rgb.png"));
    fs::copy_file(sharedDataPath("tum-frame/color.png"), path("odd/colour-as-depth.png"));
    cv::imwrite(path("odd/small.png"), cv::Mat(240, 320, CV_16UC1, cv::Scalar(5000)));
    const auto source = openSource(SourceUri::parse("tum:" + path("odd")), {});
    EXPECT_FALSE(source->grab());
    EXPECT_NE(source->lastError().find("small.png: depth image of another size"), std::string::npos)
        << source->lastError();
    source->playback()->seek(1);
    EXPECT_FALSE(source->grab());
    EXPECT_NE(source->lastError().find("must be 16-bit"), std::string::npos);
}

TEST_F(RecordedSources, ImageFoldersAreColourOnlyAndMustKeepOneSize) {
    LASERGRASP_REQUIRE_SHARED_DATA("kinect-frame/rgb.tiff");
    const cv::Mat kinect = cv::imread(sharedDataPath("kinect-frame/rgb.tiff"));
    fs::create_directories(path("images"));
    cv::imwrite(path("images/0001.png"), kinect);
    cv::imwrite(path("images/0002.jpg"), kinect);
    write("images/notes.txt", "not an image");
    const auto source = openSource(SourceUri::parse("images:" + path("images") + "?fps=15"), {});
    EXPECT_EQ(source->info().frameCount, 2u);
    EXPECT_FALSE(source->info().hasDepth);
    EXPECT_NEAR(source->info().rateHz, 15.0, 1e-9);
    const auto first = source->grab();
    ASSERT_TRUE(first);
    EXPECT_TRUE(first->isValid());
    EXPECT_FALSE(first->hasDepth());
    EXPECT_EQ(cv::norm(first->color, kinect, cv::NORM_INF), 0.0) << "PNG is lossless";
    cv::Mat small;
    cv::resize(kinect, small, {320, 240});
    cv::imwrite(path("images/0003.png"), small);
    const auto mixed = openSource(SourceUri::parse("images:" + path("images")), {});
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(mixed->grab());
    EXPECT_FALSE(mixed->grab());
    EXPECT_NE(mixed->lastError().find("0003.png: 320x240, but the first image is 640x480"),
              std::string::npos)
        << mixed->lastError();
    fs::create_directories(path("empty"));
    EXPECT_NE(errorOf("images:" + path("empty")).find("no PNG"), std::string::npos);
}

TEST_F(RecordedSources, AVideoWrittenFromRealFramesPlaysBackFrameByFrame) {
    LASERGRASP_REQUIRE_SHARED_DATA("kinect-frame/rgb.tiff");
    const cv::Mat kinect = cv::imread(sharedDataPath("kinect-frame/rgb.tiff"));
    cv::VideoWriter writer(path("clip.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                           kinect.size());
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 10; ++i) {
        cv::Mat shifted;
        cv::warpAffine(kinect, shifted, cv::Mat_<double>({2, 3}, {1, 0, double(i), 0, 1, 0}),
                       kinect.size());
        writer.write(shifted);
    }
    writer.release();
    const auto source = openSource(SourceUri::parse("video:" + path("clip.avi")), {});
    EXPECT_EQ(source->info().frameCount, 10u);
    EXPECT_NEAR(source->info().rateHz, 25.0, 0.01);
    int frames = 0;
    while (const auto frame = source->grab()) {
        EXPECT_TRUE(frame->isValid());
        EXPECT_EQ(frame->color.size(), kinect.size());
        EXPECT_LT(cv::norm(frame->color(cv::Rect(20, 0, 600, 480)),
                           kinect(cv::Rect(20 - frames, 0, 600, 480)), cv::NORM_L1) /
                      (600.0 * 480 * 3),
                  6.0)
            << "frame " << frames << " is the real frame moved by " << frames << " px";
        ++frames;
    }
    EXPECT_EQ(frames, 10);
    source->playback()->seek(7);
    EXPECT_EQ(source->grab()->sequence, 7u);
    write("not-a-video.avi", "garbage");
    EXPECT_NE(errorOf("video:" + path("not-a-video.avi")).find("OpenCV cannot open"),
              std::string::npos);
    EXPECT_NE(errorOf("video:" + path("absent.avi")).find("no such video file"), std::string::npos);
}

TEST_F(RecordedSources, OrganizedPcdFilesGiveTheKinectFrameWithFittedIntrinsics) {
    LASERGRASP_REQUIRE_SHARED_DATA("kinect-frame/cloud.pcd");
    fs::create_directories(path("pcd"));
    fs::copy_file(sharedDataPath("kinect-frame/cloud.pcd"), path("pcd/frame.pcd"));
    const auto source = openSource(SourceUri::parse("pcd:" + path("pcd")), {});
    const auto frame = source->grab();
    ASSERT_TRUE(frame) << source->lastError();
    ASSERT_TRUE(frame->isValid());
    EXPECT_NEAR(frame->intrinsics.fx, 525.0, 1.0) << "intrinsics.xml says 525";
    EXPECT_NEAR(frame->intrinsics.cx, 320.0, 1.0);
    const cv::Mat mm = cv::imread(sharedDataPath("kinect-frame/depth.tiff"), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mm.size(), frame->depth.size());
    int agree = 0, valid = 0;
    for (int v = 0; v < mm.rows; v += 13) {
        for (int u = 0; u < mm.cols; u += 17) {
            const float z = frame->depth.at<float>(v, u);
            if (mm.at<std::uint16_t>(v, u) == 0 || std::isnan(z)) continue;
            ++valid;
            agree += std::abs(z - mm.at<std::uint16_t>(v, u) * 0.001f) < 0.002f;
        }
    }
    EXPECT_GT(valid, 300);
    EXPECT_GT(agree, 0.98 * valid) << "the PCD's z is the depth image's";
}

TEST_F(RecordedSources, MosdScenesPlayAsAPcdFolder) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn");
    const auto source = openSource(SourceUri::parse("pcd:" + sharedDataPath("mosd/learn")), {});
    EXPECT_EQ(source->info().frameCount, 10u);
    const auto frame = source->grab();
    ASSERT_TRUE(frame) << source->lastError();
    EXPECT_TRUE(frame->isValid());
    EXPECT_EQ(frame->color.size(), cv::Size(640, 480));
    EXPECT_NEAR(frame->intrinsics.fx, 525.0, 15.0);
}

TEST_F(RecordedSources, AnUnorganizedCloudSaysItHasNoImage) {
    LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk_color.pcd");
    fs::create_directories(path("pcd"));
    fs::copy_file(sharedDataPath("pcl/milk_color.pcd"), path("pcd/milk.pcd"));
    write("pcd/garbage.pcd", "garbage");
    const auto source = openSource(SourceUri::parse("pcd:" + path("pcd")), {});
    EXPECT_FALSE(source->grab());
    EXPECT_NE(source->lastError().find("garbage.pcd"), std::string::npos) << source->lastError();
    source->playback()->seek(1);
    EXPECT_FALSE(source->grab());
    EXPECT_NE(source->lastError().find("unorganized cloud"), std::string::npos)
        << source->lastError();
}
