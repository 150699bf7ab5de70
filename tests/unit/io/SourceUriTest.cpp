#include <gtest/gtest.h>

#include "io/SourceError.h"
#include "io/SourceUri.h"

using namespace lasergrasp::core;

TEST(SourceUri, SplitsSchemeLocationAndOptions) {
    const SourceUri uri = SourceUri::parse("rosbag:/data/run 1.bag?rgb=/camera/rgb&depth=/d");
    EXPECT_EQ(uri.scheme, "rosbag");
    EXPECT_EQ(uri.location, "/data/run 1.bag");
    EXPECT_EQ(uri.option("rgb"), "/camera/rgb");
    EXPECT_EQ(uri.option("depth"), "/d");
    EXPECT_EQ(uri.option("info", "none"), "none");
    EXPECT_EQ(SourceUri::parse(uri.text()).query, uri.query);
    EXPECT_EQ(SourceUri::parse("openni2:").location, "");
    EXPECT_EQ(SourceUri::parse("openni2").scheme, "openni2");
}

TEST(SourceUri, UnknownSchemesAndBadOptionsAreClearErrors) {
    try {
        SourceUri::parse("/data/video.avi");
        FAIL() << "a path without a scheme must not parse";
    } catch (const SourceError& e) {
        EXPECT_NE(std::string(e.what()).find("video:"), std::string::npos) << e.what();
    }
    EXPECT_THROW(SourceUri::parse("tum:/x?camera"), SourceError);
    EXPECT_THROW(SourceUri::parse("tum:/x?=1"), SourceError);
}

TEST(SourceUri, IntrinsicsNeedAllFourNumbers) {
    EXPECT_FALSE(SourceUri::parse("tum:/x").intrinsics());
    const auto c = SourceUri::parse("tum:/x?fx=500&fy=501&cx=320&cy=240").intrinsics();
    ASSERT_TRUE(c);
    EXPECT_DOUBLE_EQ(c->fy, 501.0);
    EXPECT_THROW(SourceUri::parse("tum:/x?fx=500&fy=501&cx=320").intrinsics(), SourceError);
    EXPECT_THROW(SourceUri::parse("tum:/x?fx=a&fy=1&cx=1&cy=1").intrinsics(), SourceError);
}
