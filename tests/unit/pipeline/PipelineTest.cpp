#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pipeline/Pipeline.h"

using namespace lasergrasp::core;

namespace {
FramePtr makeFrame(float depth) {
    Frame f;
    f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
    f.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(depth));
    return std::make_shared<const Frame>(std::move(f));
}
}  // namespace

TEST(Pipeline, BuildsTheDisplayCloudAtTheConfiguredStride) {
    ParameterSet params;
    params.set("cloud.display_stride", 2);
    Pipeline pipeline(params);
    const FrameResult r = pipeline.process(makeFrame(1.0f));
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_TRUE(r.cloud);
    EXPECT_EQ(r.cloud->width, 320u);
    EXPECT_EQ(r.cloud->height, 240u);
    EXPECT_EQ(r.status, "cloud: 76800 points");
    ASSERT_EQ(r.timings.size(), 1u);
    EXPECT_EQ(r.timings[0].stage, "cloud");
}

TEST(Pipeline, AllNanDepthIsAClearStateNotAnError) {
    Pipeline pipeline;
    const FrameResult r = pipeline.process(makeFrame(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.status, "no valid depth in this frame");
}

TEST(Pipeline, InvalidFrameIsAnErrorWithAMessage) {
    Pipeline pipeline;
    Frame empty;
    const FrameResult r = pipeline.process(std::make_shared<const Frame>(empty));
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error.find("colour or depth"), std::string::npos);
    EXPECT_FALSE(pipeline.process(nullptr).ok());
}
