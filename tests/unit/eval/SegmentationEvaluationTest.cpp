#include <filesystem>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "eval/SegmentationEvaluation.h"
#include "support/TestData.h"

using namespace lasergrasp::core;

TEST(SegmentationEvaluation, ReadsAnMosdSceneWithFittedIntrinsicsAndObjectLabels) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn/learn0.pcd");
    const LabelledScene scene =
        loadMosdScene(lasergrasp::test::sharedDataPath("mosd/learn/learn0.pcd"));
    EXPECT_EQ(scene.name, "learn0");
    EXPECT_EQ(scene.frame.depth.size(), cv::Size(640, 480));
    // The Kinect's focal length; the fit is exact up to the files' float rounding.
    EXPECT_NEAR(scene.frame.intrinsics.fx, 525.0, 15.0);
    EXPECT_NEAR(scene.frame.intrinsics.cx, 320.0, 5.0);
    double lo = 0, hi = 0;
    cv::minMaxLoc(scene.objectIds, &lo, &hi);
    EXPECT_EQ(lo, 0);
    EXPECT_EQ(hi, 3);  // two boxes: ids 2 and 3
}

TEST(SegmentationEvaluation, TwoSeparateBoxesOfMosdAreFoundWithHighIou) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn/learn0.pcd");
    const auto report = nlohmann::json::parse(runMosdSegmentationEvaluation(
        {lasergrasp::test::sharedDataPath("mosd/learn/learn0.pcd")}, ParameterSet()));
    EXPECT_EQ(report["overall"]["objects"], 2);
    EXPECT_EQ(report["overall"]["clusters"], 2);
    EXPECT_GT(report["overall"]["mean_iou"].get<double>(), 0.9);
    EXPECT_EQ(report["overall"]["under_segmented"], 0);
    EXPECT_TRUE(report["stages_ms_p50"].contains("plane"));
}

TEST(SegmentationEvaluation, BadMosdFilesAreClearErrors) {
    const auto dir = std::filesystem::temp_directory_path() / "lasergrasp-mosd-test";
    std::filesystem::create_directories(dir);
    const std::string flat = (dir / "flat.pcd").string();
    pcl::PointCloud<pcl::PointXYZRGBL> unorganized;
    unorganized.push_back(pcl::PointXYZRGBL());
    pcl::io::savePCDFileASCII(flat, unorganized);
    EXPECT_THROW(
        {
            try {
                loadMosdScene(flat);
            } catch (const std::runtime_error& e) {
                EXPECT_NE(std::string(e.what()).find("unorganized cloud"), std::string::npos)
                    << e.what();
                throw;
            }
        },
        std::runtime_error);
    EXPECT_THROW(loadMosdScene((dir / "missing.pcd").string()), std::runtime_error);
    std::filesystem::remove(flat);
    EXPECT_THROW(mosdScenePaths(dir.string()), std::runtime_error);  // no scenes left
}

TEST(SegmentationEvaluation, SimulatedScenesAreSegmentedAndTheLockedObjectDetermined) {
    SimSegmentationOptions options;
    options.scenes = 1;
    options.seed = 4;
    const auto report =
        nlohmann::json::parse(runSimSegmentationEvaluation(options, ParameterSet()));
    const auto& overall = report["overall"];
    EXPECT_GE(overall["objects"].get<int>(), 4);
    EXPECT_EQ(overall["clusters"], overall["objects"]);
    EXPECT_GT(overall["mean_iou"].get<double>(), 0.85);
    EXPECT_GT(overall["determination"]["locked_frames"].get<int>(), 8);
    EXPECT_GE(overall["determination"]["accuracy"].get<double>(), 0.9);
}

TEST(SegmentationEvaluation, StackedBoxesOfMosdAreSplitAtTheirConcaveEdge) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn/learn17.pcd");
    const std::vector<std::string> scene = {
        lasergrasp::test::sharedDataPath("mosd/learn/learn17.pcd")};
    const auto split = nlohmann::json::parse(runMosdSegmentationEvaluation(scene, ParameterSet()));
    // Judged per box: the far end of this table stands 5-6 mm above the organized path's
    // plane and gives a small cluster of its own there, which neither box is part of.
    EXPECT_EQ(split["overall"]["over_segmented"], 0);
    EXPECT_EQ(split["overall"]["under_segmented"], 0);
    EXPECT_GT(split["overall"]["mean_iou"].get<double>(), 0.85);

    ParameterSet euclideanOnly;
    euclideanOnly.set(param::cloud_split_enabled, false);
    const auto merged = nlohmann::json::parse(runMosdSegmentationEvaluation(scene, euclideanOnly));
    EXPECT_EQ(merged["overall"]["under_segmented"], 1);  // Euclidean clusters cannot part them
    EXPECT_LT(merged["overall"]["mean_iou"].get<double>(), 0.6);
}

TEST(SegmentationEvaluation, TheOrganizedSearchSegmentsTheRealScenesAsWellAsTheVoxelGrid) {
    LASERGRASP_REQUIRE_SHARED_DATA("mosd/learn");
    const auto scenes = mosdScenePaths(lasergrasp::test::sharedDataPath("mosd/learn"));
    ParameterSet voxel;
    voxel.set(param::cloud_method, std::string("voxel"));
    const auto organizedReport =
        nlohmann::json::parse(runMosdSegmentationEvaluation(scenes, ParameterSet()));
    const auto voxelReport = nlohmann::json::parse(runMosdSegmentationEvaluation(scenes, voxel));
    const auto& a = organizedReport["overall"];
    const auto& b = voxelReport["overall"];
    EXPECT_GE(a["mean_iou"].get<double>(), b["mean_iou"].get<double>() - 0.01);
    EXPECT_GT(a["mean_iou"].get<double>(), 0.92);
    EXPECT_LE(a["under_segmented"].get<int>(), b["under_segmented"].get<int>());
    EXPECT_LE(a["over_segmented"].get<int>(), b["over_segmented"].get<int>());
}
