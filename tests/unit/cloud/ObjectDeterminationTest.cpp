#include <gtest/gtest.h>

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
