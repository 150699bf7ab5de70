#include <cmath>
#include <iostream>
#include <limits>
#include <map>

#include <gtest/gtest.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <QTest>

#include "DemoResults.h"
#include "cloud/ClusterPixels.h"
#include "ui/CloudView.h"

namespace lasergrasp::ui {
namespace {

using test::demoResult;
using test::demoTruth;
using test::kDemoCup;
using test::kDemoTable;

/// The ground-truth object id (`truth` of `frame`) at the pixel each point of `cloud` projects to;
/// -1 for points without depth.
std::vector<int> truthAtPoints(const core::CloudXYZRGB& cloud, const core::Frame& frame,
                               const core::GroundTruth& truth) {
    std::vector<int> ids(cloud.size(), -1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3f p = cloud.points[i].getVector3fMap();
        if (!p.allFinite() || p.z() <= 0.0f) continue;
        const Eigen::Vector2d uv = frame.intrinsics.project(p.cast<double>());
        const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
        if (frame.intrinsics.contains(u, v)) ids[i] = truth.labels.at<std::uint16_t>(v, u);
    }
    return ids;
}

/// cloud.plane.distance_m, the table's reach, at its default.
double planeDistance() {
    return core::ParameterSet().get(core::param::cloud_plane_distance_m);
}

/// What core decided for the result's frame: its cluster label image.
cv::Mat labelsOf(const core::FrameResult& result, const core::TabletopSegmentation& segmentation) {
    return core::clusterLabelImage(*result.frame, segmentation, core::ParameterSet());
}

/// An independent reference classifyPoints() is checked against, by brute force in 3D: a point
/// above the table (cloud.object.min_height_m, or the lower grow height) belongs to the cluster
/// with the nearest cluster point (k-d tree), when that lies within one voxel leaf (a surface
/// point's distance to its voxel's centroid, plus the noise).
std::vector<int> referenceClusters(const core::CloudXYZRGB& cloud,
                                   const core::TabletopSegmentation& segmentation) {
    const core::ParameterSet params;
    const double minHeightM = std::min(params.get(core::param::cloud_object_min_height_m),
                                       params.get(core::param::cloud_object_grow_height_m));
    const double voxelLeafM = params.get(core::param::cloud_voxel_leaf_m);
    auto all = std::make_shared<core::CloudXYZRGB>();
    std::vector<int> owner;
    for (std::size_t k = 0; k < segmentation.clusters.size(); ++k) {
        *all += *segmentation.clusters[k].cloud;
        owner.resize(all->size(), int(k));
    }
    pcl::KdTreeFLANN<pcl::PointXYZRGB> tree;
    tree.setInputCloud(all);
    std::vector<int> clusterOf(cloud.size(), -1);
    std::vector<int> index(1);
    std::vector<float> distance2(1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const auto& p = cloud.points[i];
        const Eigen::Vector3f xyz = p.getVector3fMap();
        if (!xyz.allFinite()) continue;
        const float height = segmentation.plane.head<3>().dot(xyz) + segmentation.plane[3];
        if (height > minHeightM && tree.nearestKSearch(p, 1, index, distance2) == 1 &&
            distance2[0] <= voxelLeafM * voxelLeafM) {
            clusterOf[i] = owner[std::size_t(index[0])];
        }
    }
    return clusterOf;
}

/// How the roles of a cloud's points agree with the brute-force reference and with the
/// ground truth of the object `locked`.
struct RoleAgreement {
    std::map<int, double> clusterIou;  ///< per cluster: IoU of its points with the reference's
    double iou = 0.0;                  ///< the same over all clusters' points
    double selectedOnLocked = 0.0;     ///< share of the Selected points that show the object
    double tableOnObjects = 0.0;       ///< share of the Table points that show some object
    int table = 0;
};

RoleAgreement agreement(const core::CloudXYZRGB& cloud, const core::FrameResult& result,
                        const core::GroundTruth& groundTruth) {
    std::vector<int> clusterOf;
    const auto roles = classifyPoints(
        cloud, *result.segmentation, labelsOf(result, *result.segmentation),
        result.determination.cluster, result.frame->intrinsics, planeDistance(), &clusterOf);
    EXPECT_EQ(roles.size(), cloud.size());
    const auto reference = referenceClusters(cloud, *result.segmentation);
    const auto truth = truthAtPoints(cloud, *result.frame, groundTruth);
    const int locked = groundTruth.laser.hitObjectId;
    int selected = 0, selectedOnLocked = 0, tableOnObjects = 0;
    std::map<int, int> both, either;
    RoleAgreement a;
    for (std::size_t i = 0; i < roles.size(); ++i) {
        if (truth[i] < 0) {
            EXPECT_EQ(roles[i], PointRole::Other) << "a point without depth has no role";
            continue;
        }
        if (roles[i] == PointRole::Selected) {
            ++selected;
            selectedOnLocked += truth[i] == locked;
            EXPECT_EQ(clusterOf[i], result.determination.cluster);
        } else if (roles[i] == PointRole::Table) {
            ++a.table;
            tableOnObjects += truth[i] != 0;
            EXPECT_EQ(clusterOf[i], -1);
        }
        if (clusterOf[i] >= 0 && clusterOf[i] == reference[i]) ++both[clusterOf[i]];
        if (clusterOf[i] >= 0) ++either[clusterOf[i]];
        if (reference[i] >= 0 && reference[i] != clusterOf[i]) ++either[reference[i]];
    }
    int allBoth = 0, allEither = 0;
    for (const auto& [cluster, n] : either) {
        a.clusterIou[cluster] = double(both[cluster]) / n;
        allBoth += both[cluster];
        allEither += n;
    }
    a.iou = double(allBoth) / std::max(1, allEither);
    a.selectedOnLocked = double(selectedOnLocked) / std::max(1, selected);
    a.tableOnObjects = double(tableOnObjects) / std::max(1, a.table);
    double worst = 1.0;
    for (const auto& [cluster, iou] : a.clusterIou) worst = std::min(worst, iou);
    std::cout << "cluster IoU with the reference " << a.iou << ", worst " << worst
              << ", selected points on the locked object " << a.selectedOnLocked
              << ", table points on objects " << a.tableOnObjects << "\n";
    return a;
}

// Measured on the demo scene (8 clusters), with the roles read from core's cluster label image:
// raw, IoU with the reference 0.977 over all cluster points, worst cluster 0.958, 0.996 of the
// selected points on the cup, 0.002 of the table points on an object; filtered: 0.951, 0.919,
// 0.994, 0.002.
void expectRolesAgreeWithTruth(const core::CloudXYZRGB& cloud, const core::FrameResult& result,
                               const core::GroundTruth& truth) {
    const RoleAgreement a = agreement(cloud, result, truth);
    EXPECT_EQ(a.clusterIou.size(), result.segmentation->clusters.size());
    EXPECT_GT(a.iou, 0.92);
    for (const auto& [cluster, iou] : a.clusterIou) {
        EXPECT_GT(iou, 0.75) << "cluster " << cluster;  // small ones are mostly boundary
    }
    EXPECT_GT(a.selectedOnLocked, 0.97);
    EXPECT_LT(a.tableOnObjects, 0.01);
    EXPECT_GT(a.table, int(cloud.size()) / 4) << "the table is most of the demo scene";
}

TEST(CloudViewRolesTest, TheLockedCupsDisplayPointsAreTheSelectedOnes) {
    const auto result = demoResult(kDemoCup);
    const core::GroundTruth& truth = demoTruth(kDemoCup);
    ASSERT_TRUE(result && result->ok() && result->frame);
    ASSERT_FALSE(truth.labels.empty());
    ASSERT_EQ(truth.labels.size(), result->frame->color.size());
    ASSERT_TRUE(result->determination.found()) << result->determination.status;
    ASSERT_GT(truth.laser.hitObjectId, 0);
    expectRolesAgreeWithTruth(*result->cloud, *result, truth);
}

TEST(CloudViewRolesTest, TheFilteredCloudGetsTheSameRoles) {
    const auto result = demoResult(kDemoCup);
    ASSERT_TRUE(result && result->segmentation && result->segmentation->filtered);
    ASSERT_TRUE(result->determination.found()) << result->determination.status;
    expectRolesAgreeWithTruth(*result->segmentation->filtered, *result, demoTruth(kDemoCup));
}

TEST(CloudViewRolesTest, WithoutAPlaneOrClustersNothingIsTableOrObject) {
    const auto result = demoResult(kDemoTable);
    ASSERT_TRUE(result && result->segmentation);
    EXPECT_FALSE(result->determination.found());
    core::TabletopSegmentation noPlane = *result->segmentation;
    noPlane.planeFound = false;
    const auto k = result->frame->intrinsics;
    for (const PointRole role : classifyPoints(*result->cloud, noPlane, labelsOf(*result, noPlane),
                                               -1, k, planeDistance())) {
        ASSERT_EQ(role, PointRole::Other);
    }

    // A cluster without a cloud, one point at the camera's centre, NaN and negative depth.
    core::TabletopSegmentation odd = *result->segmentation;
    odd.clusters.resize(2);
    odd.clusters[0].cloud = nullptr;
    auto strange = std::make_shared<core::CloudXYZRGB>();
    for (const float z : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
        pcl::PointXYZRGB p;
        p.x = p.y = 0.0f;
        p.z = z;
        strange->push_back(p);
    }
    odd.clusters[1].cloud = strange;
    const cv::Mat oddLabels = labelsOf(*result, odd);
    const auto roles = classifyPoints(*strange, odd, oddLabels, 1, k, planeDistance());
    ASSERT_EQ(roles.size(), 3u);
    EXPECT_EQ(roles[2], PointRole::Other);  // NaN
    core::CameraIntrinsics none = k;
    none.width = 0;
    for (const PointRole role :
         classifyPoints(*result->cloud, odd, oddLabels, 1, none, planeDistance())) {
        ASSERT_EQ(role, PointRole::Other);
    }
    EXPECT_TRUE(classifyPoints(core::CloudXYZRGB(), odd, oddLabels, 0, k, planeDistance()).empty());
    // Labels of another size (a stale result) are no cluster's: nothing is Cluster.
    for (const PointRole role :
         classifyPoints(*result->cloud, *result->segmentation,
                        cv::Mat(2, 2, CV_32SC1, cv::Scalar(1)), -1, k, planeDistance())) {
        ASSERT_NE(role, PointRole::Cluster);
    }

    // Nothing locked: clusters, but none of them selected.
    const auto unlocked =
        classifyPoints(*result->cloud, *result->segmentation,
                       labelsOf(*result, *result->segmentation), -1, k, planeDistance());
    int clusters = 0;
    for (const PointRole role : unlocked) {
        ASSERT_NE(role, PointRole::Selected);
        clusters += role == PointRole::Cluster;
    }
    EXPECT_GT(clusters, 1000);
}

TEST(CloudViewTest, ShowsTheRawOrTheFilteredCloudAndSaysWhatItShows) {
    CloudView view;
    view.resize(640, 480);
    view.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
    EXPECT_EQ(view.pointCount(), 0u);
    EXPECT_TRUE(view.statusText().isEmpty());

    const auto result = demoResult(kDemoCup);
    ASSERT_TRUE(result && result->segmentation);
    view.setResult(result);
    EXPECT_EQ(view.pointCount(), result->cloud->size());
    EXPECT_TRUE(view.statusText().startsWith("Raw cloud: " +
                                             QString::fromStdString(result->segmentation->status)))
        << view.statusText().toStdString();
    EXPECT_TRUE(view.statusText().contains("object: cluster")) << view.statusText().toStdString();
    view.setShowFiltered(true);
    EXPECT_TRUE(view.showsFiltered());
    EXPECT_EQ(view.pointCount(), result->segmentation->filtered->size());
    EXPECT_TRUE(view.statusText().startsWith("Filtered cloud")) << view.statusText().toStdString();

    // A pipeline error: no segmentation, no cloud; the view says why and shows nothing.
    auto failed = std::make_shared<core::FrameResult>();
    failed->error = "the frame has no colour or depth image of the camera's size";
    view.setResult(failed);
    EXPECT_EQ(view.pointCount(), 0u);
    EXPECT_TRUE(
        view.statusText().replace('\n', ' ').contains(QString::fromStdString(failed->error)))
        << view.statusText().toStdString();
    view.setShowFiltered(false);
    EXPECT_EQ(view.pointCount(), 0u);
    view.setResult(nullptr);
    EXPECT_TRUE(view.statusText().isEmpty());
}

}  // namespace
}  // namespace lasergrasp::ui
