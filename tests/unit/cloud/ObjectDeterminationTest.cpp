#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/ObjectDetermination.h"

using namespace lasergrasp::core;

namespace {

ObjectCluster clusterAt(const Eigen::Vector3f& centroid) {
    ObjectCluster c;
    c.centroid = centroid;
    c.points = 100;
    return c;
}

/// A box of 20 x 20 px centred on the pixel where a camera point projects.
cv::Rect2f boxAround(const Eigen::Vector3f& p, const CameraIntrinsics& k) {
    const Eigen::Vector2d uv = k.project(p.cast<double>());
    return {float(uv.x()) - 10.0f, float(uv.y()) - 10.0f, 20.0f, 20.0f};
}

}  // namespace

TEST(ObjectDetermination, PicksTheClusterWhoseCentroidIsNearestToTheBoxCentre) {
    const CameraIntrinsics k;
    TabletopSegmentation s;
    s.clusters = {clusterAt({-0.10f, 0.05f, 0.70f}), clusterAt({0.02f, 0.04f, 0.80f}),
                  clusterAt({0.05f, 0.04f, 0.80f})};
    // Eq. (1) compares directions, not depths: a box on the ray of cluster 2 picks it even at
    // another depth.
    const auto d = determineObject(boxAround({0.025f, 0.041f, 0.81f}, k), s, k, 0.06);
    ASSERT_TRUE(d.found()) << d.status;
    EXPECT_EQ(d.cluster, 1);
    ASSERT_EQ(d.distances.size(), 3u);
    EXPECT_LT(d.distances[1], d.distances[2]);
    EXPECT_LT(d.distance, 0.01);
    EXPECT_NE(d.status.find("cluster 2 of 3"), std::string::npos) << d.status;
}

TEST(ObjectDetermination, NoClusterWithinTheThresholdIsNoObjectUnderTheLaser) {
    const CameraIntrinsics k;
    TabletopSegmentation s;
    s.clusters = {clusterAt({-0.10f, 0.05f, 0.70f})};
    const auto d = determineObject(boxAround({0.10f, 0.05f, 0.70f}, k), s, k, 0.06);
    EXPECT_FALSE(d.found());
    EXPECT_NE(d.status.find("no object under the laser"), std::string::npos) << d.status;
    // The same box with a looser threshold finds it: the threshold is what decides.
    EXPECT_TRUE(determineObject(boxAround({0.10f, 0.05f, 0.70f}, k), s, k, 0.5).found());
}

TEST(ObjectDetermination, NoClustersSaysWhyAndABadCentroidNeverMatches) {
    const CameraIntrinsics k;
    TabletopSegmentation empty;
    empty.status = "no table plane found";
    const auto none = determineObject({300, 200, 20, 20}, empty, k, 0.06);
    EXPECT_FALSE(none.found());
    EXPECT_EQ(none.status, "no object under the laser: no table plane found");

    TabletopSegmentation behind;
    behind.clusters = {clusterAt({0.0f, 0.0f, -0.5f}), clusterAt({0.0f, 0.0f, 0.0f})};
    EXPECT_FALSE(determineObject({310, 230, 20, 20}, behind, k, 10.0).found());
}

TEST(ObjectDetermination, TheDotsSurfacePointIsTheMedianDepthAroundItsPixel) {
    Frame frame;
    frame.intrinsics = CameraIntrinsics{};
    frame.color = cv::Mat(frame.intrinsics.height, frame.intrinsics.width, CV_8UC3, cv::Scalar(0));
    frame.depth = cv::Mat(frame.color.size(), CV_32FC1, cv::Scalar(0.8f));
    frame.depth(cv::Rect(200, 100, 3, 3)).setTo(std::numeric_limits<float>::quiet_NaN());
    frame.depth.at<float>(102, 203) = 3.0f;  // one stray depth does not move the median
    const auto point = surfacePointAt(frame, {201.0f, 101.0f}, 2);
    ASSERT_TRUE(point);
    EXPECT_FLOAT_EQ(point->z(), 0.8f);
    const Eigen::Vector3d expected = frame.intrinsics.unproject(201.0, 101.0, 0.8);
    EXPECT_NEAR((point->cast<double>() - expected).norm(), 0.0, 1e-6);
    // No valid depth around the pixel, or none at all: no point.
    EXPECT_FALSE(surfacePointAt(frame, {201.0f, 101.0f}, 1));
    frame.depth.release();
    EXPECT_FALSE(surfacePointAt(frame, {201.0f, 101.0f}, 2));
}

TEST(ObjectDetermination, TheClusterHoldingTheDotIsTheNearestWithinTheDistance) {
    const auto cloudAt = [](std::initializer_list<Eigen::Vector3f> points) {
        auto cloud = std::make_shared<CloudXYZRGB>();
        for (const Eigen::Vector3f& p : points) {
            pcl::PointXYZRGB q;
            q.getVector3fMap() = p;
            cloud->push_back(q);
        }
        return cloud;
    };
    TabletopSegmentation s;
    s.clusters = {clusterAt({0.0f, 0.0f, 0.70f}), clusterAt({0.0f, 0.0f, 0.75f})};
    s.clusters[0].cloud = cloudAt({{0.0f, 0.0f, 0.700f}, {0.01f, 0.0f, 0.70f}});
    s.clusters[1].cloud = cloudAt({{0.0f, 0.0f, 0.745f}});
    EXPECT_EQ(clusterHoldingPoint(s, {0.0f, 0.0f, 0.742f}, 0.01f), 1);
    EXPECT_EQ(clusterHoldingPoint(s, {0.0f, 0.0f, 0.703f}, 0.01f), 0);
    EXPECT_EQ(clusterHoldingPoint(s, {0.0f, 0.0f, 0.60f}, 0.01f), -1);
}
