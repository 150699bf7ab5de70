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
