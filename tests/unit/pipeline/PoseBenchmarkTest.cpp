#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pipeline/PoseBenchmark.h"
#include "sim/MeshSymmetry.h"
#include "sim/ProceduralMeshes.h"

using namespace lasergrasp::core;

namespace {

Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double deg) {
    return Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()).matrix();
}

}  // namespace

TEST(PoseBenchmark, RotationErrorIsThePapersFrobeniusRatio) {
    // ||I - Rz(90)||_F = sqrt(4 - 4 cos 90) = 2 and ||I||_F = sqrt(3).
    const RotationError e =
        rotationError(Eigen::Matrix3d::Identity(), rotation({0, 0, 1}, 90.0), false);
    EXPECT_NEAR(e.frobeniusRatio, 2.0 / std::sqrt(3.0), 1e-9);
    EXPECT_NEAR(e.degrees, 90.0, 1e-9);
    EXPECT_NEAR(rotationError(rotation({1, 2, 3}, 30.0), rotation({1, 2, 3}, 30.0), false).degrees,
                0.0, 1e-6);
}

TEST(PoseBenchmark, ABodyOfRevolutionIsNotBlamedForItsTurnButForItsTilt) {
    const Eigen::Matrix3d truth = rotation({0, 0, 1}, 45.0);
    EXPECT_NEAR(rotationError(rotation({0, 0, 1}, 170.0), truth, true).degrees, 0.0, 1e-6);
    const Eigen::Matrix3d tilted = rotation({0, 0, 1}, 100.0) * rotation({1, 0, 0}, 10.0);
    EXPECT_NEAR(rotationError(tilted, truth, true).degrees, 10.0, 1e-6);
    EXPECT_GT(rotationError(tilted, truth, false).degrees, 50.0);
}

TEST(PoseBenchmark, BallAndOrangeAreBodiesOfRevolutionTheOthersAreNot) {
    EXPECT_TRUE(isBodyOfRevolution(makeObjectMesh(ObjectKind::Ball)));
    EXPECT_TRUE(isBodyOfRevolution(makeObjectMesh(ObjectKind::Orange)));
    for (const ObjectKind kind : {ObjectKind::Cup, ObjectKind::Banana, ObjectKind::Fork,
                                  ObjectKind::Mouse, ObjectKind::Toy, ObjectKind::Spoon}) {
        EXPECT_FALSE(isBodyOfRevolution(makeObjectMesh(kind))) << kindName(kind);
    }
    EXPECT_FALSE(isBodyOfRevolution(Mesh()));
}

TEST(PoseBenchmark, ThePaperProtocolAndRandomMotions) {
    const Eigen::Isometry3d paper = paperProtocolMotion();
    EXPECT_TRUE(paper.translation().isApprox(Eigen::Vector3d(0.010, 0.010, 0.0)));
    EXPECT_NEAR(Eigen::AngleAxisd(paper.linear()).angle(), M_PI / 4, 1e-12);
    EXPECT_TRUE(randomMotion(3, 7).isApprox(randomMotion(3, 7)));
    EXPECT_FALSE(randomMotion(3, 7).isApprox(randomMotion(3, 8)));
    for (int i = 0; i < 50; ++i) {
        const Eigen::Isometry3d m = randomMotion(1, i);
        EXPECT_LE(m.translation().head<2>().cwiseAbs().maxCoeff(), 0.03);
        EXPECT_EQ(m.translation().z(), 0.0);
        // Tilts of at most 5 deg about x and y each keep the object's axis within ~7.1 deg.
        EXPECT_LE(std::acos(m.linear()(2, 2)), 7.1 * M_PI / 180.0);
    }
}

TEST(PoseBenchmark, ReportsEveryMethodAndTheTables) {
    PoseBenchOptions options;
    options.objects = {ObjectKind::Mouse};
    options.repeats = 1;
    options.methods = {PoseMethod::VfhOnly, PoseMethod::VfhModelIcp};
    const PoseBenchReport report = runPoseBenchmark(options, ParameterSet());
    const auto json = nlohmann::json::parse(report.json);
    EXPECT_EQ(json["default"], "vfh+model-icp");
    EXPECT_EQ(json["poses"], "paper");
    const auto& ours = json["methods"]["vfh+model-icp"];
    EXPECT_LT(ours["E_r"].get<double>(), 0.03);
    EXPECT_LT(ours["P_r_mm"].get<double>(), 1.5);
    EXPECT_EQ(ours["success_rate"], 1.0);
    EXPECT_TRUE(ours["objects"]["mouse"].contains("euler_deg_mean"));
    // Each estimate against its truth: the paper's 45 deg and (10, 10, 0) mm.
    const auto& estimates = ours["objects"]["mouse"]["estimates"];
    ASSERT_EQ(estimates.size(), 1u);
    EXPECT_NEAR(estimates[0]["truth_euler_deg"][2].get<double>(), 45.0, 1e-6);
    EXPECT_NEAR(estimates[0]["truth_translation_mm"][0].get<double>(), 10.0, 1e-6);
    EXPECT_NEAR(estimates[0]["euler_deg"][2].get<double>(), 45.0, 5.0);
    EXPECT_EQ(estimates[0]["success"], true);
    // VFH alone is one template step (60 deg) from the truth at best: 15 deg off here.
    EXPECT_GT(json["methods"]["vfh"]["rotation_error_deg_p50"].get<double>(), 10.0);
    EXPECT_NE(report.markdown.find("| mouse |"), std::string::npos) << report.markdown;
    EXPECT_NE(report.markdown.find("### vfh+model-icp"), std::string::npos);
}
