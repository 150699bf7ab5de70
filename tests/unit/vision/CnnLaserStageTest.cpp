#include <memory>

#include <gtest/gtest.h>

#include "support/TestData.h"
#include "vision/CnnLaserStage.h"

using namespace lasergrasp::core;
using lasergrasp::test::sourcePath;

namespace {

/// The project-made tiny ONNX model of tests/data, whose classes include "laser" (see
/// tools/make_test_onnx.py): on a white image it reports a laser box at (150, 130, 10, 10).
CnnModelConfig tinyModel(bool withLaser) {
    CnnModelConfig c;
    c.name = "tiny-onnx";
    c.format = CnnModelFormat::Onnx;
    c.modelPath = sourcePath("tests/data/tiny-yolo-rows.onnx");
    c.namesPath = sourcePath("tests/data/tiny-yolo.names");
    c.inputSize = 320;
    c.resize = CnnResizeMode::Letterbox;
    c.classMap = {{"cup", "cup"}, {"sports ball", "ball"}};
    if (withLaser) c.classMap["laser"] = "laser";
    return c;
}

}  // namespace

TEST(CnnLaserStage, GivesTheModelsLaserBoxThroughTheStageInterface) {
    auto cnn = std::make_shared<const CnnDetector>(tinyModel(true));
    std::unique_ptr<LaserDetectorStage> stage = std::make_unique<CnnLaserStage>(cnn);
    EXPECT_EQ(stage->name(), "tiny-onnx");
    const LaserResult found = stage->detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(255)));
    ASSERT_TRUE(found.laser.has_value());
    EXPECT_TRUE(found.laser->isLaser());
    EXPECT_NEAR(found.laser->score, 0.6f, 1e-5f);
    EXPECT_NEAR(found.laser->box.x, 150.0f, 0.5f);
    EXPECT_NEAR(found.laser->box.y, 130.0f, 0.5f);
    EXPECT_EQ(found.status, "laser at (155.0, 135.0), confidence 0.60");
    EXPECT_EQ(found.candidates, 1);

    // Black and square (no letterbox bars): every score is 0.
    const LaserResult none = stage->detect(cv::Mat(320, 320, CV_8UC3, cv::Scalar::all(0)));
    EXPECT_FALSE(none.laser.has_value());
    EXPECT_EQ(none.status, "no laser: the model found no laser box");
    EXPECT_THROW(stage->detect(cv::Mat()), std::invalid_argument);
}

TEST(CnnLaserStage, RefusesAModelWithoutALaserClass) {
    auto cnn = std::make_shared<const CnnDetector>(tinyModel(false));
    try {
        CnnLaserStage stage(cnn);
        FAIL() << "a model without a laser class cannot be the laser stage";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("tiny-onnx"), std::string::npos) << e.what();
    }
    EXPECT_THROW(CnnLaserStage(nullptr), std::invalid_argument);
}

TEST(CnnLaserStage, ConvertsDetectionsTheModelAlreadyMade) {
    Detections d;
    Detection laser;
    laser.laser = true;
    laser.box = {10, 20, 6, 6};
    laser.score = 0.8f;
    d.laser = laser;
    const LaserResult r = laserResultFrom(d);
    ASSERT_TRUE(r.laser.has_value());
    EXPECT_EQ(r.status, "laser at (13.0, 23.0), confidence 0.80");
    EXPECT_FALSE(laserResultFrom(Detections{}).laser.has_value());
}
