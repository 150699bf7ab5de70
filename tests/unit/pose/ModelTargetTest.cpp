#include <cmath>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include "pose/ModelRegistration.h"

using namespace lasergrasp::core;

namespace {

/// A cylinder of radius 4 cm and height 10 cm about z (points 2 mm apart) with, when `handle`,
/// a 3 cm long, 1 cm thick block sticking out along +x.
CloudXYZRGB mug(bool handle) {
    CloudXYZRGB cloud;
    const auto add = [&](float x, float y, float z) {
        pcl::PointXYZRGB p;
        p.x = x, p.y = y, p.z = z;
        cloud.push_back(p);
    };
    for (float z = 0.0f; z <= 0.1f; z += 0.002f) {
        for (int i = 0; i < 126; ++i) {
            const float a = float(2.0 * M_PI * i / 126);
            add(0.04f * std::cos(a), 0.04f * std::sin(a), z);
        }
    }
    if (handle) {
        for (float x = 0.04f; x <= 0.07f; x += 0.002f) {
            for (float z = 0.03f; z <= 0.07f; z += 0.002f) {
                for (float y = -0.005f; y <= 0.005f; y += 0.002f) add(x, y, z);
            }
        }
    }
    return cloud;
}

/// The model placed 70 cm in front of a camera looking along +z, the model's z up (-y) and its
/// +x turned `yawDeg` away from the camera's right.
Eigen::Matrix4f inFrontOfTheCamera(double yawDeg) {
    Eigen::Affine3f m = Eigen::Translation3f(0.0f, 0.0f, 0.7f) *
                        Eigen::AngleAxisf(float(M_PI / 2), Eigen::Vector3f::UnitX()) *
                        Eigen::AngleAxisf(float(yawDeg * M_PI / 180.0), Eigen::Vector3f::UnitZ());
    return m.matrix();
}

/// What the camera sees of `model` placed by `cameraFromModel`: the points nearest it, those
/// whose outward normal (from the z axis) faces it.
CloudXYZRGB seen(const CloudXYZRGB& model, const Eigen::Matrix4f& cameraFromModel) {
    CloudXYZRGB out;
    for (const auto& p : model.points) {
        const Eigen::Vector3f q = (cameraFromModel * p.getVector4fMap()).head<3>();
        const Eigen::Vector3f outward =
            cameraFromModel.block<3, 3>(0, 0) * Eigen::Vector3f(p.x, p.y, 0.0f).normalized();
        if (outward.dot(q) < 0.0f) {
            pcl::PointXYZRGB r = p;
            r.getVector3fMap() = q;
            out.push_back(r);
        }
    }
    return out;
}

}  // namespace

TEST(ModelTarget, AHandleTurnedIntoViewWhereNoneWasSeenIsUnexplained) {
    const ModelTarget model(mug(true), 0.01);
    // The camera saw the mug with its handle straight behind it (turned 90 deg away).
    const CloudXYZRGB observed = seen(mug(true), inFrontOfTheCamera(90.0));
    const std::vector<double> shares = model.unexplainedShares(
        {inFrontOfTheCamera(90.0), inFrontOfTheCamera(0.0)}, observed, 0.006, 0.006);
    const double hidden = shares[0];
    const double shown = shares[1];
    EXPECT_LT(hidden, 0.02);
    EXPECT_GT(shown, 0.05) << "the handle at the side is in view and was not seen";
    // A plain cylinder leaves nothing unexplained however it is turned.
    const ModelTarget plain(mug(false), 0.01);
    EXPECT_LT(plain.unexplainedShares({inFrontOfTheCamera(0.0)}, observed, 0.006, 0.006)[0], 0.02);
    // Nothing observed explains nothing.
    EXPECT_EQ(model.unexplainedShares({inFrontOfTheCamera(0.0)}, CloudXYZRGB(), 0.006, 0.006)[0],
              1.0);
}

namespace {

/// A flat fork-like plate at z = 0 (points `spacing` apart): a 15 cm handle 1 cm wide along +x
/// and a 4 cm head 2.6 cm wide. Every normal points up.
CloudXYZRGB flatUtensil(float spacing) {
    CloudXYZRGB cloud;
    for (float x = 0.0f; x <= 0.19f; x += spacing) {
        const float halfWidth = x < 0.15f ? 0.005f : 0.013f;
        for (float y = -halfWidth; y <= halfWidth; y += spacing) {
            pcl::PointXYZRGB p;
            p.x = x, p.y = y, p.z = 0.0f;
            cloud.push_back(p);
        }
    }
    return cloud;
}

}  // namespace

TEST(ModelTarget, AFlatUtensilSlidAlongItsLengthIsFoundByItsOutline) {
    // A model merged from many views is dense; the observed points are voxelized at 5 mm.
    const ModelTarget model(flatUtensil(0.001f), 0.01);
    CloudXYZRGB observed = flatUtensil(0.001f);
    for (auto& p : observed.points) p.x += 0.006f;
    RegistrationSettings s = RegistrationSettings::fromParameters(ParameterSet());
    s.icpPlanar = true;
    s.icpStartDistanceM = 0.01;
    s.icpMaxDistanceM = 0.005;
    s.voxelLeafM = 0.005;
    s.icpMinEigenvalue = 0.005;
    // The planes hold nothing along the table: point-to-plane alone leaves the slide (no point
    // is taken for beyond the outline).
    s.icpOutlineM = 1.0;
    const RegistrationResult planesOnly = model.refine(observed, Eigen::Matrix4f::Identity(), s);
    ASSERT_TRUE(planesOnly.converged) << planesOnly.status;
    EXPECT_NEAR(planesOnly.transform(0, 3), 0.0f, 1e-4f);
    // Point to point along those directions, of the points beyond the outline (the tines' tips
    // here): the slide is undone to within the 5 mm voxels' resolution of the tips.
    s.icpOutlineM = 0.002;
    const RegistrationResult found = model.refine(observed, Eigen::Matrix4f::Identity(), s);
    ASSERT_TRUE(found.converged) << found.status;
    EXPECT_NEAR(found.transform(0, 3), -0.006f, 0.002f);
    EXPECT_NEAR(found.transform(1, 3), 0.0f, 0.001f);
    EXPECT_NEAR(std::atan2(found.transform(1, 0), found.transform(0, 0)), 0.0f, 0.01f);
}

TEST(ModelTarget, FitnessMeasuresAPlacementWithoutMovingIt) {
    const ModelTarget model(mug(true), 0.01);
    const CloudXYZRGB observed = mug(true);
    RegistrationSettings s = RegistrationSettings::fromParameters(ParameterSet());
    s.voxelLeafM = 0.005;
    s.icpStartDistanceM = 0.02;
    // 8 mm off along x: more than the 3 mm inlier distance for most of the wall.
    Eigen::Matrix4f off = Eigen::Matrix4f::Identity();
    off(0, 3) = 0.008f;
    const RegistrationResult measured = model.fitness(observed, off, s);
    ASSERT_TRUE(measured.converged) << measured.status;
    EXPECT_EQ(measured.transform, off);
    EXPECT_LT(measured.inlierRatio, 0.7);
    const RegistrationResult refined = model.refine(observed, off, s);
    ASSERT_TRUE(refined.converged) << refined.status;
    EXPECT_GT(refined.inlierRatio, 0.95);
    EXPECT_DOUBLE_EQ(model.fitness(observed, refined.transform, s).inlierRatio,
                     refined.inlierRatio);
    // Too few points are said, not measured.
    s.minPoints = 100000;
    EXPECT_FALSE(model.fitness(observed, off, s).converged);
}
