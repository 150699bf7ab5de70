#include <cmath>

#include <gtest/gtest.h>
#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>

#include "cloud/ClusterPixels.h"
#include "cloud/TabletopSegmenter.h"
#include "pose/GuidedCapture.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedTurntable.h"

using namespace lasergrasp::core;

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d turn(double deg) {
    return Eigen::Isometry3d(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()));
}

/// The object of `kind` alone on the simulated turntable.
struct Bench {
    explicit Bench(ObjectKind kind)
        : turntable(demoScene(), objectOfKind(demoScene(), kind).id, ParameterSet()) {}

    /// The largest cluster's pixels at full resolution (camera frame), turned by `deg`.
    CloudXYZRGBConstPtr pixels(double deg, int take) {
        const Frame frame = turntable.frame(turn(deg), take);
        const TabletopSegmentation s = TabletopSegmenter().segment(frame);
        EXPECT_FALSE(s.clusters.empty()) << s.status;
        return clusterPointsAtFullResolution(frame, s, 0, ParameterSet());
    }

    /// The largest cluster of the frame turned by `deg` (camera frame) and the table plane.
    std::pair<CloudXYZRGBConstPtr, Eigen::Vector4f> cluster(double deg, int take) {
        const TabletopSegmentation s =
            TabletopSegmenter().segment(turntable.frame(turn(deg), take));
        EXPECT_FALSE(s.clusters.empty()) << s.status;
        return {s.clusters.front().cloud, s.plane};
    }

    SimulatedTurntable turntable;
};

CloudXYZRGB inFrame(const CloudXYZRGB& cloud, const Eigen::Isometry3d& cameraFromTurntable) {
    CloudXYZRGB out;
    pcl::transformPointCloud(cloud, out, cameraFromTurntable.inverse().matrix().cast<float>());
    return out;
}

}  // namespace

TEST(GuidedCapture, TurntableFrameOnThePlaneStandsOnTheTableUnderTheObject) {
    // Table z = -1 seen from the origin, normal given pointing away from the camera.
    const Eigen::Vector4f plane(0.0f, 0.0f, -1.0f, -1.0f);
    const Eigen::Isometry3d frame =
        turntableFrameOnPlane(plane, Eigen::Vector3f(0.2f, 0.1f, -0.9f));
    EXPECT_TRUE(frame.translation().isApprox(Eigen::Vector3d(0.2, 0.1, -1.0), 1e-6));
    EXPECT_TRUE(frame.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-6));
    EXPECT_NEAR(frame.linear().determinant(), 1.0, 1e-9);
}

TEST(GuidedCapture, TurnCentreIsWhereTheMotionsTurnedAbout) {
    const Eigen::Vector2d centre(0.03, -0.02);
    std::vector<TableMotion> motions(1);
    for (const double deg : {50.0, 130.0}) {
        TableMotion m;
        m.yawRad = deg * kDeg;
        m.shiftM = (Eigen::Matrix2d::Identity() - Eigen::Rotation2Dd(m.yawRad).matrix()) * centre;
        motions.push_back(m);
    }
    const auto found = turnCentre(motions);
    ASSERT_TRUE(found);
    EXPECT_TRUE(found->isApprox(centre, 1e-9));
    EXPECT_FALSE(turnCentre({TableMotion{}, TableMotion{0.05, {0.0, 0.0}}}));
}

TEST(GuidedCapture, MeasuresTheTurnOfABananaAboutAnAxisOffItsVisibleCentroid) {
    Bench bench(ObjectKind::Banana);
    const auto [first, plane] = bench.cluster(0.0, 1);
    // The visible side's centroid is nearer the camera than the banana's axis: the frame is off.
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid(*first, centroid);
    const Eigen::Isometry3d frame = turntableFrameOnPlane(plane, centroid.head<3>());
    const auto settings = GuidedCaptureSettings::fromParameters(ParameterSet());
    TurnReference reference;
    reference.add(inFrame(*first, frame), TableMotion{}, settings.inlierM);
    for (const double deg : {31.0, -47.0, 62.0}) {
        const MeasuredTurn measured =
            reference.measure(inFrame(*bench.cluster(deg, 2).first, frame), settings, 0.03);
        EXPECT_NEAR(measured.motion.yawRad / kDeg, deg, 3.0) << "turned by " << deg;
        EXPECT_GT(measured.inlierRatio, 0.8) << "turned by " << deg;
    }
}

TEST(GuidedCapture, MeasuresATurnAboutAKnownAxisToADegreeFromEveryPixel) {
    // The segmentation's voxel centroids sit on a grid fixed to the camera, the same in every
    // view, and hold ICP back towards no turn by 2 or 3 degrees; every pixel's point does not.
    Bench bench(ObjectKind::Banana);
    const Eigen::Isometry3d axis = bench.turntable.cameraFromTurntable();
    const auto settings = GuidedCaptureSettings::fromParameters(ParameterSet());
    TurnReference reference;
    reference.add(inFrame(*bench.pixels(0.0, 1), axis), TableMotion{}, settings.inlierM);
    for (const double deg : {5.0, 10.0, 33.0, 45.0, 60.0}) {
        const MeasuredTurn measured =
            reference.measure(inFrame(*bench.pixels(deg, 2), axis), settings, 0.0);
        EXPECT_NEAR(measured.motion.yawRad / kDeg, deg, 1.0) << "turned by " << deg;
    }
}
