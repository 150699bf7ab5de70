#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "sim/Rasterizer.h"
#include "unit/sim/SimTestWorld.h"

using namespace lasergrasp::core;
using namespace lasergrasp::test;

namespace {

/// Whether two float images are identical bit for bit (NaN included).
bool sameBits(const cv::Mat& a, const cv::Mat& b) {
    return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
           std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

/// Pixels of the object that look like a specular highlight: bright and nearly grey.
int highlightPixels(const RenderOutput& out, int id) {
    int count = 0;
    for (int y = 0; y < out.color.rows; ++y) {
        for (int x = 0; x < out.color.cols; ++x) {
            if (out.labels.at<std::uint16_t>(y, x) != id) continue;
            const cv::Vec3b c = out.color.at<cv::Vec3b>(y, x);
            const int lo = std::min({c[0], c[1], c[2]});
            const int hi = std::max({c[0], c[1], c[2]});
            if (lo > 200 && hi - lo < 60) ++count;
        }
    }
    return count;
}

}  // namespace

TEST(Rasterizer, PlaneSeenStraightDownHasTheCameraHeightAsDepth) {
    const Rasterizer rasterizer{CameraIntrinsics{}};
    const RenderOutput out = rasterizer.render(flatScene(0.8));
    ASSERT_EQ(out.depth.size(), cv::Size(640, 480));
    ASSERT_EQ(out.color.type(), CV_8UC3);
    ASSERT_EQ(out.labels.type(), CV_16UC1);
    double worst = 0.0;
    for (int y = 0; y < 480; ++y) {
        for (int x = 0; x < 640; ++x) {
            const float z = out.depth.at<float>(y, x);
            ASSERT_TRUE(std::isfinite(z)) << "hole at " << x << "," << y;
            worst = std::max(worst, std::abs(z - 0.8));
        }
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_EQ(cv::countNonZero(out.labels), 0) << "the table has label 0";
}

TEST(Rasterizer, TiltedPlaneDepthIsTheRayPlaneIntersection) {
    // A 20 m table: its near corners lie behind the camera, so triangles are clipped.
    Scene scene = flatScene(0.4);
    scene.table.width = 20.0;
    scene.table.depth = 20.0;
    scene.worldFromCamera = lookAt({0.0, -0.5, 0.4}, {0.0, 2.0, 0.0});  // 9 degrees down
    const CameraIntrinsics k;
    const RenderOutput out = Rasterizer(k).render(scene);
    const Eigen::Matrix3d r = scene.worldFromCamera.linear();
    const Eigen::Vector3d o = scene.worldFromCamera.translation();
    int compared = 0;
    int sky = 0;
    for (int y = 0; y < k.height; y += 7) {
        for (int x = 0; x < k.width; x += 7) {
            const Eigen::Vector3d ray = r * k.unproject(x, y, 1.0);  // camera z = 1
            const double t = ray.z() < 0.0 ? -o.z() / ray.z() : -1.0;
            const Eigen::Vector3d hit = o + t * ray;
            const float z = out.depth.at<float>(y, x);
            if (t > 0.0 && std::abs(hit.x()) < 9.9 && std::abs(hit.y()) < 9.9) {
                ASSERT_TRUE(std::isfinite(z)) << x << "," << y;
                EXPECT_NEAR(z, t, 1e-4 * t) << x << "," << y;
                ++compared;
            } else if (t < 0.0) {
                EXPECT_TRUE(std::isnan(z)) << "above the horizon at " << x << "," << y;
                ++sky;
            }
        }
    }
    EXPECT_GT(compared, 2000);
    EXPECT_GT(sky, 100) << "the view should include the horizon";
}

TEST(Rasterizer, BoxLabelsAndDepthMatchItsProjection) {
    Scene scene = flatScene(0.8);
    scene.objects.push_back(placed(5, boxMesh(0.1f, 0.1f, 0.05f), 0.0, 0.0));
    const RenderOutput out = Rasterizer{CameraIntrinsics{}}.render(scene);
    // The top face at 0.75 m: 0.05 m half-width -> 38.0 px, i.e. columns 282..357, 76 px.
    EXPECT_EQ(out.labels.at<std::uint16_t>(240, 320), 5);
    EXPECT_NEAR(out.depth.at<float>(240, 320), 0.75, 1e-5);
    EXPECT_EQ(out.labels.at<std::uint16_t>(240, 282), 5);
    EXPECT_EQ(out.labels.at<std::uint16_t>(240, 357), 5);
    EXPECT_EQ(out.labels.at<std::uint16_t>(240, 280), 0);
    EXPECT_EQ(out.labels.at<std::uint16_t>(240, 359), 0);
    EXPECT_NEAR(out.depth.at<float>(240, 370), 0.8, 1e-5) << "table beside the box";
    EXPECT_NEAR(cv::countNonZero(out.labels == 5), 76 * 76, 76 * 2);
    EXPECT_NEAR(out.cosIncidence.at<float>(240, 320), 1.0, 1e-4) << "top face seen head-on";
}

TEST(Rasterizer, GlossyObjectShowsDesaturatedHighlightsAndMatteOneDoesNot) {
    Scene scene = flatScene(0.6);
    const Material glossy{{0.8f, 0.05f, 0.04f}, 0.8f, 60.0f};
    const Material matte{{0.8f, 0.05f, 0.04f}, 0.0f, 60.0f};
    scene.objects.push_back(placed(1, sphereMesh(0.04f), -0.06, 0.0, glossy));
    scene.objects.push_back(placed(2, sphereMesh(0.04f), 0.06, 0.0, matte));
    const RenderOutput out = Rasterizer{CameraIntrinsics{}}.render(scene);
    EXPECT_GT(highlightPixels(out, 1), 5);
    EXPECT_EQ(highlightPixels(out, 2), 0);
    const cv::Scalar matteMean = cv::mean(out.color, out.labels == 2);
    EXPECT_GT(matteMean[2], 2.0 * matteMean[1]) << "the matte sphere is red (BGR order)";
}

TEST(Rasterizer, ObjectsShadowTheTableFromTheLight) {
    Scene scene = flatScene(0.8);
    scene.lights = {Light{{0.6, 0.0, 0.4}, 0.8f}};  // low, so the shadow falls beside the ball
    const Rasterizer rasterizer{CameraIntrinsics{}};
    const RenderOutput bare = rasterizer.render(scene);
    scene.objects.push_back(placed(1, sphereMesh(0.04f), 0.0, 0.0));
    const RenderOutput shaded = rasterizer.render(scene);
    // Where the line from the light through the sphere's centre meets the table.
    const Eigen::Vector3d light = scene.lights[0].positionWorld;
    const Eigen::Vector3d centre(0.0, 0.0, 0.04);
    const Eigen::Vector3d onTable =
        light + (light.z() / (light.z() - centre.z())) * (centre - light);
    const CameraIntrinsics k;
    const Eigen::Vector2d pixel = k.project(scene.worldFromCamera.inverse() * onTable);
    const cv::Point p(int(std::lround(pixel.x())), int(std::lround(pixel.y())));
    ASSERT_EQ(shaded.labels.at<std::uint16_t>(p), 0) << "the shadow must be visible beside it";
    const cv::Vec3b lit = bare.color.at<cv::Vec3b>(p);
    const cv::Vec3b dark = shaded.color.at<cv::Vec3b>(p);
    EXPECT_LT(dark[1] + 40, lit[1]) << "shadowed table is darker";
    const cv::Point farAway(600, 40);
    EXPECT_EQ(bare.color.at<cv::Vec3b>(farAway), shaded.color.at<cv::Vec3b>(farAway));
}

TEST(Rasterizer, NothingInViewGivesNanDepthZeroLabelsAndDarkBackground) {
    Scene scene = flatScene(0.8);
    scene.worldFromCamera = lookAt({0.0, 0.0, 0.8}, {0.0, 1.0, 2.0});  // looking up and away
    const RenderOutput out = Rasterizer{CameraIntrinsics{}}.render(scene);
    EXPECT_EQ(cv::countNonZero(out.depth == out.depth), 0) << "every depth is NaN";
    EXPECT_EQ(cv::countNonZero(out.labels), 0);
    double maxLevel = 0.0;
    cv::minMaxLoc(out.color.reshape(1), nullptr, &maxLevel);
    EXPECT_LT(maxLevel, 60.0);
}

TEST(Rasterizer, BrokenTrianglesAreSkippedAndTheRestIsDrawn) {
    auto mesh = std::make_shared<Mesh>(*boxMesh(0.1f, 0.1f, 0.05f));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int n = int(mesh->vertices.size());
    mesh->vertices.emplace_back(nan, 0.0f, 0.0f);
    mesh->triangles.emplace_back(n, 0, 1);       // a NaN vertex
    mesh->triangles.emplace_back(0, 1, n + 50);  // an index out of range
    mesh->triangles.emplace_back(-1, 0, 1);
    mesh->normals.clear();  // no normals: flat shading from the faces
    Scene scene = flatScene(0.8);
    scene.objects.push_back(placed(3, mesh, 0.0, 0.0));
    const RenderOutput out = Rasterizer{CameraIntrinsics{}}.render(scene);
    EXPECT_EQ(out.labels.at<std::uint16_t>(240, 320), 3);
    EXPECT_NEAR(cv::countNonZero(out.labels == 3), 76 * 76, 76 * 2);
}

TEST(Rasterizer, SameSceneGivesIdenticalImages) {
    Scene scene = flatScene(0.7);
    scene.objects.push_back(
        placed(1, sphereMesh(0.05f), 0.05, 0.02, Material{{0.2f, 0.6f, 0.2f}, 0.5f, 30.0f}));
    const Rasterizer rasterizer{CameraIntrinsics{}};
    const RenderOutput a = rasterizer.render(scene);
    const RenderOutput b = rasterizer.render(scene);
    EXPECT_TRUE(sameBits(a.color, b.color));
    EXPECT_TRUE(sameBits(a.depth, b.depth));
    EXPECT_TRUE(sameBits(a.labels, b.labels));
}
