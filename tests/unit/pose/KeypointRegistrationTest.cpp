#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pose/KeypointRegistration.h"
#include "support/PoseFixtures.h"
#include "support/TestData.h"

using namespace lasergrasp::core;
using lasergrasp::test::kDeg;
using lasergrasp::test::movedNoisyCopy;
using lasergrasp::test::PoseError;
using lasergrasp::test::poseError;
using lasergrasp::test::turnAboutVertical;

namespace {

const Eigen::Vector3f kObjectCentre(0.0f, 0.0f, 0.7f);

/// 15 degrees about the vertical axis through the object, then (10, 10, 0) mm.
Eigen::Matrix4f knownTransform() {
    Eigen::Matrix4f t = turnAboutVertical(15 * kDeg, kObjectCentre);
    t.topRightCorner<3, 1>() += Eigen::Vector3f(0.01f, 0.01f, 0.0f);
    return t;
}

/// The status with the counts the stage inspector shows, for failure messages.
std::string describe(const RegistrationResult& r) {
    return r.status + " (keypoints " + std::to_string(r.sourceKeypoints) + " / " +
           std::to_string(r.targetKeypoints) + ", correspondences " +
           std::to_string(r.correspondences) + ", grouped " +
           std::to_string(r.groupedCorrespondences) + ")";
}

class KeypointRegistrationTest : public ::testing::Test {
protected:
    void SetUp() override {
        LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk.pcd");
        std::srand(11);  // Hough grouping and SAC-IA draw with std::rand
        static const CloudXYZRGB milk = lasergrasp::test::loadMilk(kObjectCentre);
        milk_ = &milk;
        ASSERT_GT(milk_->size(), 10000u) << "milk.pcd did not load";
    }

    /// Registers `source` to its moved noisy copy, expects the known transform back, and
    /// records the time of every stage (see the XML output, --gtest_output=xml).
    void expectRecovered(const CloudXYZRGB& source, unsigned seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        const Eigen::Matrix4f truth = knownTransform();
        const CloudXYZRGB target = movedNoisyCopy(source, truth, 0.001, seed);
        const RegistrationResult r = registerByKeypoints(source, target, settings_);
        double total = 0.0;
        for (const auto& t : r.timings) {
            RecordProperty("ms_" + t.stage, std::to_string(t.ms));
            total += t.ms;
        }
        RecordProperty("ms_total", std::to_string(total));
        ASSERT_TRUE(r.converged) << describe(r);
        const PoseError e = poseError(r.transform, truth, kObjectCentre);
        EXPECT_LT(e.deg, 2.0) << describe(r);
        EXPECT_LT(e.m, 0.003) << describe(r);
        EXPECT_NE(r.status.find("registered"), std::string::npos) << describe(r);
        EXPECT_GT(r.sourceKeypoints, 0);
        EXPECT_GT(r.targetKeypoints, 0);
        EXPECT_GE(r.correspondences, r.groupedCorrespondences);
        EXPECT_GE(r.groupedCorrespondences, 3);
        EXPECT_GT(r.inlierRatio, 0.5) << describe(r);
        EXPECT_GT(r.inlierRmseM, 0.0);
        EXPECT_TRUE(r.coarseTransform.isApprox(r.transform));
        for (const char* stage : {"downsample", "normals", "keypoints", "features", "frames",
                                  "correspondences", "grouping", "alignment", "fitness"}) {
            EXPECT_TRUE(std::any_of(r.timings.begin(), r.timings.end(),
                                    [&](const StageTiming& t) { return t.stage == stage; }))
                << "no timing for " << stage;
        }
    }

    const CloudXYZRGB* milk_ = nullptr;
    KeypointSettings settings_ = KeypointSettings::fromParameters(ParameterSet());
};

}  // namespace

TEST_F(KeypointRegistrationTest, RecoversAKnownTransformOnTheMilkModel) {
    // Keypoints sit on voxel centroids and the transform rests on a few dozen of them, so the
    // error varies with the noise draw: 10 of 10 draws within 1.6 deg, 1.7 mm (measured).
    expectRecovered(*milk_, 1);
    expectRecovered(*milk_, 2);
}

TEST_F(KeypointRegistrationTest, BadInputIsReportedNotThrown) {
    lasergrasp::test::expectBadInputReported(
        [&](const CloudXYZRGB& source, const CloudXYZRGB& target) {
            return registerByKeypoints(source, target, settings_);
        },
        *milk_);

    // A flat 10 x 10 cm patch: plenty of points, no curvature for SIFT3D to find.
    CloudXYZRGB flat;
    for (int i = 0; i < 50; ++i) {
        for (int j = 0; j < 50; ++j) {
            pcl::PointXYZRGB p;
            p.x = 0.002f * float(i);
            p.y = 0.002f * float(j);
            p.z = 0.7f;
            flat.push_back(p);
        }
    }
    const RegistrationResult f = registerByKeypoints(flat, *milk_, settings_);
    EXPECT_FALSE(f.converged);
    EXPECT_NE(f.status.find("SIFT3D keypoints"), std::string::npos) << f.status;

    KeypointSettings broken = settings_;
    broken.houghBinSizeM = 0.0;
    const RegistrationResult r = registerByKeypoints(*milk_, *milk_, broken);
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.status.find("invalid keypoint settings"), std::string::npos) << r.status;
}
