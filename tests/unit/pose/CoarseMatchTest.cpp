#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pose/CoarseMatch.h"
#include "support/PoseFixtures.h"
#include "support/TestData.h"

using namespace lasergrasp::core;
using lasergrasp::test::kDeg;
using lasergrasp::test::movedNoisyCopy;
using lasergrasp::test::turnAboutVertical;

namespace {

/// Where a household object sits in front of a Kinect-like camera.
const Eigen::Vector3f kObjectCentre(0.0f, 0.0f, 0.7f);

class CoarseMatchTest : public ::testing::Test {
protected:
    void SetUp() override {
        LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk.pcd");
        static const CloudXYZRGB milk = lasergrasp::test::loadMilk(kObjectCentre);
        milk_ = &milk;
        ASSERT_GT(milk_->size(), 10000u) << "milk.pcd did not load";
    }

    /// The milk model turned by `deg` about the vertical axis through its centre, with 1 mm noise.
    VfhDescriptor turnedVfh(double deg, unsigned seed) const {
        return computeVfh(
            movedNoisyCopy(*milk_, turnAboutVertical(deg * kDeg, kObjectCentre), 0.001, seed),
            settings_);
    }

    const CloudXYZRGB* milk_ = nullptr;
    VfhSettings settings_ = VfhSettings::fromParameters(ParameterSet());
};

VfhDescriptor oneHot(std::size_t bin, float value) {
    VfhDescriptor d{};
    d[bin] = value;
    return d;
}

}  // namespace

TEST(MatchVfhTest, ChiSquareOnUnitSumHistograms) {
    // Scale does not matter (histograms are normalized); disjoint histograms are 2 apart.
    const std::vector<VfhDescriptor> templates = {oneHot(1, 3.0f), oneHot(0, 100.0f)};
    const CoarseMatchResult r = matchVfh(oneHot(0, 1.0f), templates);
    ASSERT_EQ(r.best, 1) << r.status;
    ASSERT_EQ(r.distances.size(), 2u);
    EXPECT_NEAR(r.distances[0], 2.0, 1e-12);
    EXPECT_NEAR(r.distances[1], 0.0, 1e-12);
    EXPECT_NEAR(r.margin, 1.0, 1e-12);
    EXPECT_NE(r.status.find("template 1 of 2"), std::string::npos) << r.status;

    // Half the mass moved to another bin: (0.5^2)/1.5 + (0.5^2)/0.5.
    VfhDescriptor half{};
    half[0] = half[2] = 1.0f;
    const CoarseMatchResult h = matchVfh(oneHot(0, 1.0f), {half});
    EXPECT_NEAR(h.distances[0], 0.25 / 1.5 + 0.25 / 0.5, 1e-12);
    EXPECT_EQ(h.margin, 0.0) << "one template: no runner-up to be sure against";
}

TEST(MatchVfhTest, BadInputIsReported) {
    const VfhDescriptor good = oneHot(0, 1.0f);
    VfhDescriptor nan{};
    nan.fill(std::numeric_limits<float>::quiet_NaN());

    const CoarseMatchResult none = matchVfh(good, {});
    EXPECT_EQ(none.best, -1);
    EXPECT_NE(none.status.find("no templates"), std::string::npos) << none.status;

    const CoarseMatchResult nanTarget = matchVfh(nan, {good});
    EXPECT_EQ(nanTarget.best, -1);
    EXPECT_NE(nanTarget.status.find("not finite"), std::string::npos) << nanTarget.status;

    const CoarseMatchResult zeroTarget = matchVfh(VfhDescriptor{}, {good});
    EXPECT_EQ(zeroTarget.best, -1) << zeroTarget.status;

    // A broken template is never chosen, even though it comes first.
    const CoarseMatchResult skipped = matchVfh(good, {nan, oneHot(1, 1.0f)});
    EXPECT_EQ(skipped.best, 1) << skipped.status;
    EXPECT_TRUE(std::isnan(skipped.distances[0]));

    const CoarseMatchResult allNan = matchVfh(good, {nan, nan});
    EXPECT_EQ(allNan.best, -1);
    EXPECT_NE(allNan.status.find("no template has a finite VFH"), std::string::npos)
        << allNan.status;
}

TEST(ComputeVfhTest, TooFewPointsGiveANonFiniteDescriptor) {
    CloudXYZRGB empty, tiny, allNan;
    for (int i = 0; i < 5; ++i) {
        pcl::PointXYZRGB p;
        p.x = 0.01f * float(i);
        p.y = 0.0f;
        p.z = 0.7f;
        tiny.push_back(p);
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        allNan.push_back(p);
    }
    allNan.is_dense = true;  // a lying flag must not let NaN through
    for (const CloudXYZRGB* c : {&empty, &tiny, &allNan}) {
        VfhDescriptor d{};
        EXPECT_NO_THROW(d = computeVfh(*c, VfhSettings::fromParameters(ParameterSet())));
        EXPECT_TRUE(std::isnan(d[0]));
        EXPECT_EQ(matchVfh(d, {oneHot(0, 1.0f)}).best, -1);
    }
}

TEST_F(CoarseMatchTest, NoisyCopyIsNearerThanTurnedCopies) {
    const VfhDescriptor model = computeVfh(*milk_, settings_);
    ASSERT_TRUE(std::isfinite(model[0]));
    const std::vector<VfhDescriptor> candidates = {turnedVfh(0, 1), turnedVfh(60, 2),
                                                   turnedVfh(120, 3), turnedVfh(180, 4)};
    const CoarseMatchResult r = matchVfh(model, candidates);
    ASSERT_EQ(r.best, 0) << r.status;
    for (std::size_t i = 1; i < candidates.size(); ++i) {
        EXPECT_LT(r.distances[0], r.distances[i]) << "turned by " << 60 * i << " deg";
    }
    EXPECT_GT(r.margin, 0.2) << r.status;
}

TEST_F(CoarseMatchTest, PicksTheTemplateNearestInTurn) {
    // Six equiangular templates, as a k = 6 library; each target is 5 degrees past a template.
    std::vector<VfhDescriptor> templates;
    for (int i = 0; i < 6; ++i) templates.push_back(turnedVfh(60.0 * i, 10 + i));
    for (int i = 0; i < 6; ++i) {
        const CoarseMatchResult r = matchVfh(turnedVfh(60.0 * i + 5.0, 20 + i), templates);
        EXPECT_EQ(r.best, i) << "target at " << 60 * i + 5 << " deg: " << r.status;
        EXPECT_EQ(r.distances.size(), templates.size());
        EXPECT_GT(r.margin, 0.0) << r.status;
    }
}
