#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "eval/ModelSearch.h"
#include "eval/SegmentationEvaluation.h"
#include "support/TestData.h"

using namespace lasergrasp::core;

namespace {

/// PCL's milk carton model and its real scene (../shared/data/pcl), searched with the
/// registration's draws seeded.
class MilkCartonSearch : public ::testing::Test {
protected:
    void SetUp() override {
        LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk.pcd");
        LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk_cartoon_all_small_clorox.pcd");
        model = loadModelCloud(lasergrasp::test::sharedDataPath("pcl/milk.pcd"));
        scene = loadMosdScene(
            lasergrasp::test::sharedDataPath("pcl/milk_cartoon_all_small_clorox.pcd"));
    }
    ModelSearchResult search(const CloudXYZRGB& searched) const {
        std::srand(1);
        return findModelInScene(searched, scene.frame, ParameterSet());
    }
    CloudXYZRGBConstPtr model;
    LabelledScene scene;
};

/// The model centred on its centroid and turned: a model in a frame of its own, as a captured or
/// CAD model is, not in the scene's camera frame it was cut from.
CloudXYZRGB inItsOwnFrame(const CloudXYZRGB& model, const Eigen::AngleAxisf& turn) {
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid(model, centroid);  // skips non-finite points
    CloudXYZRGB moved;
    pcl::transformPointCloud(model, moved,
                             Eigen::Affine3f(turn * Eigen::Translation3f(-centroid.head<3>())));
    return moved;
}

}  // namespace

TEST_F(MilkCartonSearch, FindsPclsMilkCartonInItsRealSceneWithinThreeMillimetres) {
    const ModelSearchResult found = search(*model);
    ASSERT_GE(found.cluster, 0) << found.status;
    EXPECT_GT(found.clusters, 3);  // the carton, the cartoon figure, the bottle, ...
    EXPECT_LE(found.registration.inlierRmseM, 0.003) << found.status;
    EXPECT_GT(found.registration.inlierRatio, 0.9) << found.status;
    // The carton fits one object clearly better than any other.
    for (int i = 0; i < found.clusters; ++i) {
        if (i != found.cluster) {
            EXPECT_LT(found.inlierRatios[std::size_t(i)], 0.6) << "object " << i;
        }
    }
}

TEST_F(MilkCartonSearch, AModelInItsOwnFrameIsFoundInTheRightObjectOrNotFoundNeverInAWrongOne) {
    const int carton = search(*model).cluster;
    ASSERT_GE(carton, 0);
    const Eigen::AngleAxisf turns[] = {{0.0f, Eigen::Vector3f::UnitY()},
                                       {1.2f, Eigen::Vector3f::UnitY()},
                                       {2.5f, Eigen::Vector3f::UnitX()},
                                       {3.1f, Eigen::Vector3f::UnitZ()},
                                       {-1.9f, Eigen::Vector3f(1, 1, 0).normalized()}};
    int found = 0;
    for (const Eigen::AngleAxisf& turn : turns) {
        const ModelSearchResult r = search(inItsOwnFrame(*model, turn));
        EXPECT_TRUE(r.cluster == -1 || r.cluster == carton)
            << "turned " << turn.angle() << " rad: " << r.status;
        if (r.cluster == -1) {
            EXPECT_EQ(r.status.rfind("not found: ", 0), 0u) << r.status;
        }
        found += r.cluster == carton;
        std::printf("turned %.1f rad: %s\n", turn.angle(), r.status.c_str());
    }
    EXPECT_GE(found, 1) << "the acceptance rule must not refuse every fit";
}

TEST(ModelSearch, AMissingOrEmptyModelIsAClearError) {
    try {
        loadModelCloud("/nonexistent/milk.pcd");
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/milk.pcd: file not found");
    }
    EXPECT_THROW(loadModelCloud(lasergrasp::test::sourcePath("CMakeLists.txt")),
                 std::runtime_error);
}
