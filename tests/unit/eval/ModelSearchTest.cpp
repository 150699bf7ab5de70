#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "eval/ModelSearch.h"
#include "eval/SegmentationEvaluation.h"
#include "support/TestData.h"

using namespace lasergrasp::core;

TEST(ModelSearch, FindsPclsMilkCartonInItsRealSceneWithinThreeMillimetres) {
    LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk.pcd");
    LASERGRASP_REQUIRE_SHARED_DATA("pcl/milk_cartoon_all_small_clorox.pcd");
    const auto model = loadModelCloud(lasergrasp::test::sharedDataPath("pcl/milk.pcd"));
    const LabelledScene scene =
        loadMosdScene(lasergrasp::test::sharedDataPath("pcl/milk_cartoon_all_small_clorox.pcd"));
    std::srand(1);
    const ModelSearchResult found = findModelInScene(*model, scene.frame, ParameterSet());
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
