#include <gtest/gtest.h>

#include "sensor/CameraIntrinsics.h"

using namespace lasergrasp::core;

TEST(CameraIntrinsics, ProjectUndoesUnprojectOverTheImage) {
    const CameraIntrinsics k;
    for (double v = 0.0; v < k.height; v += 37.3) {
        for (double u = 0.0; u < k.width; u += 41.7) {
            for (double z : {0.45, 1.0, 3.5}) {
                const Eigen::Vector3d p = k.unproject(u, v, z);
                EXPECT_DOUBLE_EQ(p.z(), z);
                const Eigen::Vector2d back = k.project(p);
                EXPECT_NEAR(back.x(), u, 1e-9);
                EXPECT_NEAR(back.y(), v, 1e-9);
            }
        }
    }
}

TEST(CameraIntrinsics, UnprojectUndoesProjectAndTheCentreIsOnTheAxis) {
    const CameraIntrinsics k;
    const Eigen::Vector3d p(0.12, -0.07, 0.83);
    const Eigen::Vector2d pixel = k.project(p);
    EXPECT_NEAR((k.unproject(pixel.x(), pixel.y(), p.z()) - p).norm(), 0.0, 1e-12);
    const Eigen::Vector3d axis = k.unproject(k.cx, k.cy, 2.0);
    EXPECT_NEAR(axis.x(), 0.0, 1e-12);
    EXPECT_NEAR(axis.y(), 0.0, 1e-12);
    // A point one focal length to the side at unit depth lands fx pixels from the centre.
    EXPECT_NEAR(k.project({1.0, 0.0, 1.0}).x(), k.cx + k.fx, 1e-9);
}

TEST(CameraIntrinsics, RayDirectionIsTheUnitVectorThroughThePixel) {
    const CameraIntrinsics k;
    const Eigen::Vector3d d = k.rayDirection(100.0, 400.0);
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_NEAR(d.cross(k.unproject(100.0, 400.0, 1.0)).norm(), 0.0, 1e-12);
    EXPECT_GT(d.z(), 0.0);
}

TEST(CameraIntrinsics, ContainsExactlyTheImageRectangle) {
    const CameraIntrinsics k;
    EXPECT_TRUE(k.contains(0.0, 0.0));
    EXPECT_TRUE(k.contains(639.9, 479.9));
    EXPECT_FALSE(k.contains(640.0, 0.0));
    EXPECT_FALSE(k.contains(0.0, 480.0));
    EXPECT_FALSE(k.contains(-0.01, 10.0));
    EXPECT_FALSE(k.contains(10.0, -0.01));
}
