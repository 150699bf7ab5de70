#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>
#include <pcl/common/centroid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pose/Registration.h"
#include "support/PoseFixtures.h"
#include "support/TestData.h"

using namespace lasergrasp::core;

namespace {

using lasergrasp::test::kDeg;
using lasergrasp::test::loadMilk;
using lasergrasp::test::makeTransform;
using lasergrasp::test::movedNoisyCopy;
using lasergrasp::test::PoseError;
using lasergrasp::test::poseError;

class RegistrationTest : public ::testing::Test {
protected:
    void SetUp() override {
        LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk.pcd");
        // PCL's prerejective RANSAC draws with std::rand: a fixed seed per test makes a failure
        // reproducible whatever the test order. (Unseeded, the defaults failed 0 of 60 runs on
        // the tilted pose, measured.)
        std::srand(7);
        static const CloudXYZRGB milk = loadMilk();
        milk_ = &milk;
        ASSERT_GT(milk_->size(), 10000u) << "milk.pcd did not load";
    }

    const CloudXYZRGB* milk_ = nullptr;
    RegistrationSettings settings_ = RegistrationSettings::fromParameters(ParameterSet());
};

/// Expects a noisy moved copy of the milk model to be registered back within the paper's
/// accuracy: 2 degrees, 3 mm, and an inlier RMSE near the 1 mm noise.
void expectRecovered(const CloudXYZRGB& milk, const Eigen::Matrix4f& truth,
                     const RegistrationSettings& settings, unsigned seed) {
    const CloudXYZRGB target = movedNoisyCopy(milk, truth, 0.001, seed);
    const RegistrationResult r = registerClouds(milk, target, settings);
    ASSERT_TRUE(r.converged) << r.status;
    const PoseError e = poseError(r.transform, truth);
    EXPECT_LT(e.deg, 2.0) << r.status;
    EXPECT_LT(e.m, 0.003) << r.status;
    EXPECT_GT(r.inlierRmseM, 0.0);
    EXPECT_LT(r.inlierRmseM, 0.002) << r.status;
    EXPECT_GT(r.inlierRatio, 0.9) << r.status;
    EXPECT_NE(r.status.find("registered"), std::string::npos) << r.status;
}

}  // namespace

TEST_F(RegistrationTest, RecoversThePaperTransformOnTheMilkModel) {
    // The paper's protocol: 45 degrees about z, then (10, 10, 0) mm.
    expectRecovered(*milk_, makeTransform({0, 0, 45 * kDeg}, {0.01f, 0.01f, 0.0f}), settings_, 1);
}

TEST_F(RegistrationTest, RecoversATiltedTransformOnTheMilkModel) {
    expectRecovered(*milk_,
                    makeTransform({8 * kDeg, -6 * kDeg, -123 * kDeg}, {-0.03f, 0.02f, 0.015f}),
                    settings_, 2);
}

TEST_F(RegistrationTest, RegistersTheFullModelToHalfOfIt) {
    const Eigen::Matrix4f truth = makeTransform({0, 0, 45 * kDeg}, {0.01f, 0.01f, 0.0f});
    const CloudXYZRGB moved = movedNoisyCopy(*milk_, truth, 0.001, 3);
    // Keep the points above a horizontal plane through the centroid (camera y points down):
    // the gabled top half. The plain lower half of a carton is a box, symmetric under a half
    // turn, so no registration can tell its poses apart; the template library settles that.
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid(moved, centroid);
    CloudXYZRGB half;
    for (const auto& p : moved.points) {
        if (p.y < centroid.y()) half.push_back(p);
    }
    ASSERT_GT(half.size(), moved.size() / 4);
    ASSERT_LT(half.size(), moved.size() * 3 / 4);

    const RegistrationResult r = registerClouds(*milk_, half, settings_);
    ASSERT_TRUE(r.converged) << r.status;
    const PoseError e = poseError(r.transform, truth);
    EXPECT_LT(e.deg, 2.0) << r.status;
    EXPECT_LT(e.m, 0.003) << r.status;
    // About half of the model has a counterpart in the half target.
    EXPECT_GT(r.inlierRatio, 0.3) << r.status;
    EXPECT_LT(r.inlierRatio, 0.8) << r.status;
}

TEST_F(RegistrationTest, BadInputIsReportedNotThrown) {
    lasergrasp::test::expectBadInputReported(
        [&](const CloudXYZRGB& source, const CloudXYZRGB& target) {
            return registerClouds(source, target, settings_);
        },
        *milk_);

    RegistrationSettings broken = settings_;
    broken.voxelLeafM = 0.0;
    const RegistrationResult r = registerClouds(*milk_, *milk_, broken);
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.status.find("voxel leaf"), std::string::npos) << r.status;
}

TEST_F(RegistrationTest, UnrelatedCloudsFailTheCoarseAlignment) {
    // A ball of 3 cm radius: no quarter of the carton lies within the coarse inlier distance of
    // it in any pose. (A flat patch would not do: a carton face fits a plane, measured.)
    CloudXYZRGB ball;
    for (int i = 0; i < 40; ++i) {
        for (int j = 0; j < 80; ++j) {
            const double theta = M_PI * (i + 0.5) / 40.0;
            const double phi = 2.0 * M_PI * j / 80.0;
            pcl::PointXYZRGB p;
            p.x = float(0.03 * std::sin(theta) * std::cos(phi));
            p.y = float(0.03 * std::sin(theta) * std::sin(phi));
            p.z = float(0.03 * std::cos(theta));
            ball.push_back(p);
        }
    }
    RegistrationSettings quick = settings_;
    quick.coarseIterations = 2000;
    const RegistrationResult r = registerClouds(*milk_, ball, quick);
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.status.find("coarse alignment failed"), std::string::npos) << r.status;
}

TEST_F(RegistrationTest, IcpRefinesTheCoarseAlignment) {
    const Eigen::Matrix4f truth = makeTransform({0, 0, 45 * kDeg}, {0.01f, 0.01f, 0.0f});
    const CloudXYZRGB target = movedNoisyCopy(*milk_, truth, 0.001, 4);
    // A loose coarse stage (few iterations, generous inlier distance) leaves 1-3 degrees of
    // error (measured); ICP against the full-resolution target must remove most of it.
    RegistrationSettings loose = settings_;
    loose.coarseIterations = 500;
    loose.coarseMaxDistanceM = 0.02;
    loose.coarseSimilarity = 0.8;
    const RegistrationResult r = registerClouds(*milk_, target, loose);
    ASSERT_TRUE(r.converged) << r.status;
    const PoseError coarse = poseError(r.coarseTransform, truth);
    const PoseError refined = poseError(r.transform, truth);
    EXPECT_LT(refined.deg, 0.5 * coarse.deg)
        << "coarse " << coarse.deg << " deg, refined " << refined.deg << " deg";
    EXPECT_LT(refined.m, coarse.m) << "coarse " << coarse.m << " m, refined " << refined.m << " m";
    EXPECT_LT(refined.deg, 1.0);
    EXPECT_LT(refined.m, 0.0015);

    RegistrationSettings coarseOnly = loose;
    coarseOnly.icpEnabled = false;
    const RegistrationResult c = registerClouds(*milk_, target, coarseOnly);
    ASSERT_TRUE(c.converged) << c.status;
    EXPECT_TRUE(c.transform.isApprox(c.coarseTransform));
    EXPECT_GT(c.inlierRmseM, r.inlierRmseM) << "coarse " << c.status << "; refined " << r.status;
}
