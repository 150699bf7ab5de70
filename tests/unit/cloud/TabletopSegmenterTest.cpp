#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "cloud/TabletopSegmenter.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

using namespace lasergrasp::core;

namespace {

/// Depth of a horizontal table seen by a camera tilted down by `tilt` radians, `height` above.
Frame tableFrame(double height = 0.5, double tilt = 0.8) {
    Frame f;
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 110, 140));
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    // Plane n . p = height in the camera frame, with n the world up axis seen by the camera.
    const Eigen::Vector3d up(0.0, -std::cos(tilt), -std::sin(tilt));
    for (int v = 0; v < 480; ++v) {
        for (int u = 0; u < 640; ++u) {
            const Eigen::Vector3d ray = f.intrinsics.unproject(u, v, 1.0);
            const double denom = -up.dot(ray);
            if (denom > 1e-6) f.depth.at<float>(v, u) = float(height / denom);
        }
    }
    return f;
}

/// Puts a box-shaped object of constant depth in front of the table in an image rectangle.
void addBlock(Frame& f, const cv::Rect& r, double shift) {
    for (int v = r.y; v < r.y + r.height; ++v) {
        for (int u = r.x; u < r.x + r.width; ++u) f.depth.at<float>(v, u) -= float(shift);
    }
}

}  // namespace

TEST(TabletopSegmenter, FindsTheTableAndTwoBlocksWithTheirImageBoxes) {
    Frame f = tableFrame();
    addBlock(f, {200, 250, 40, 50}, 0.05);
    addBlock(f, {400, 220, 30, 30}, 0.04);
    const TabletopSegmentation s = TabletopSegmenter().segment(f);
    ASSERT_TRUE(s.planeFound) << s.status;
    ASSERT_EQ(s.clusters.size(), 2u) << s.status;
    EXPECT_EQ(s.status, "2 objects on the table");
    for (const cv::Rect truth : {cv::Rect(200, 250, 40, 50), cv::Rect(400, 220, 30, 30)}) {
        double best = 0;
        for (const auto& c : s.clusters) {
            best = std::max(best, double((c.box & truth).area()) / (c.box | truth).area());
        }
        EXPECT_GT(best, 0.7) << "no cluster box matches " << truth;
    }
    EXPECT_GE(s.timings.size(), 4u);
}

TEST(TabletopSegmenter, AllNanDepthSaysSo) {
    Frame f = tableFrame();
    f.depth.setTo(std::numeric_limits<float>::quiet_NaN());
    const auto s = TabletopSegmenter().segment(f);
    EXPECT_FALSE(s.planeFound);
    EXPECT_TRUE(s.clusters.empty());
    EXPECT_EQ(s.status, "no valid depth in the working range");
}

TEST(TabletopSegmenter, APlaneOnlyHasNoObjects) {
    const auto s = TabletopSegmenter().segment(tableFrame());
    EXPECT_TRUE(s.planeFound);
    EXPECT_TRUE(s.clusters.empty());
    EXPECT_EQ(s.status, "table found, no objects on it");
}

TEST(TabletopSegmenter, NoDominantPlaneIsReported) {
    Frame f = tableFrame();
    cv::RNG rng(3);
    rng.fill(f.depth, cv::RNG::UNIFORM, 0.4, 1.5);  // a cloud of noise: no plane holds 20%
    const auto s = TabletopSegmenter().segment(f);
    EXPECT_FALSE(s.planeFound);
    EXPECT_EQ(s.status, "no table plane found");
}

TEST(TabletopSegmenter, FindsEveryObjectOfTheSimulatedDemoScene) {
    ParameterSet params;
    SimulatedSource source(demoScene(), params, false);
    const auto frame = source.grab();
    ASSERT_TRUE(frame && frame->truth);
    const auto s = TabletopSegmenter(params).segment(*frame);
    ASSERT_TRUE(s.planeFound) << s.status;
    for (const auto& object : frame->truth->objects) {
        double best = 0;
        for (const auto& c : s.clusters) {
            best =
                std::max(best, double((c.box & object.box).area()) / (c.box | object.box).area());
        }
        // Flat cutlery lies within a few mm of the table: its thinnest parts fall under the
        // height threshold, so its cluster box is smaller than the true one.
        EXPECT_GT(best, 0.5) << object.name << " box " << object.box << " has no matching cluster";
    }
}
