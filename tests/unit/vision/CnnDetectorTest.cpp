#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <opencv2/imgproc.hpp>

#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "support/TestData.h"
#include "vision/CnnDetector.h"
#include "vision/YoloDecoding.h"

using namespace lasergrasp::core;
using lasergrasp::test::sharedDataPath;
using lasergrasp::test::sourcePath;

namespace {

const std::string kYoloDir = "models/yolo-fastest-1.1-coco";
const std::string kShippedConfig = "resources/models/yolo-fastest-1.1-coco.json";
// A real Kinect tabletop of the mOSD set: two white cups, a biscuit tin, a yellow bowl.
const std::string kCupsScene = "mosd/learn/learn38.pcd";

float iou(const cv::Rect2f& a, const cv::Rect2f& b) {
    const float inter = (a & b).area();
    return inter / (a.area() + b.area() - inter);
}

void expectBox(const cv::Rect2f& actual, const cv::Rect2f& expected, float tol = 1e-3f) {
    EXPECT_NEAR(actual.x, expected.x, tol);
    EXPECT_NEAR(actual.y, expected.y, tol);
    EXPECT_NEAR(actual.width, expected.width, tol);
    EXPECT_NEAR(actual.height, expected.height, tol);
}

/// A [1, rows, cols] float tensor, as ONNX models return.
cv::Mat tensor3(int rows, int cols, const std::vector<float>& values) {
    cv::Mat m(std::vector<int>{1, rows, cols}, CV_32F);
    std::copy(values.begin(), values.end(), m.ptr<float>());
    return m;
}

/// A file with this content in the test's temporary folder.
std::string writeTemp(const std::string& name, const std::string& content) {
    const auto path = std::filesystem::path(::testing::TempDir()) / ("cnn-" + name);
    std::ofstream(path, std::ios::binary) << content;
    return path.string();
}

/// n reproducible random bytes: a corrupt file's content.
std::string randomBytes(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::string bytes(n, '\0');
    for (char& ch : bytes) ch = static_cast<char>(rng());
    return bytes;
}

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Expects `f` to throw CnnModelError with every one of `parts` in its message.
template <typename F>
void expectModelError(F&& f, const std::vector<std::string>& parts) {
    try {
        f();
        ADD_FAILURE() << "no CnnModelError thrown";
    } catch (const CnnModelError& e) {
        for (const auto& part : parts) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
                << "'" << part << "' missing from: " << e.what();
        }
    }
}

CnnModelConfig shippedConfig() {
    return loadCnnModelConfig(sourcePath(kShippedConfig), sharedDataPath(""));
}

CnnModelConfig tinyOnnxConfig(const std::string& file) {
    CnnModelConfig c;
    c.name = "tiny-onnx";
    c.format = CnnModelFormat::Onnx;
    c.modelPath = sourcePath("tests/data/" + file);
    c.namesPath = sourcePath("tests/data/tiny-yolo.names");
    c.inputSize = 320;
    c.resize = CnnResizeMode::Letterbox;
    c.classMap = {{"cup", "cup"}, {"sports ball", "ball"}, {"laser", "laser"}};
    return c;
}

/// A real organized Kinect cloud of the mOSD set as a BGR image, and the pixel boxes of its
/// labelled objects (object id = label / 10; labels below 20 are invalid points and the table).
struct LabelledImage {
    cv::Mat bgr;
    std::map<int, cv::Rect2f> objectBoxes;
};

LabelledImage loadMosdScene(const std::string& path) {
    pcl::PointCloud<pcl::PointXYZRGBL> cloud;
    if (pcl::io::loadPCDFile(path, cloud) != 0 || cloud.height <= 1) {
        ADD_FAILURE() << path << ": cannot read an organized cloud";
        return {};
    }
    LabelledImage out;
    out.bgr.create(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_8UC3);
    std::map<int, cv::Rect> boxes;
    for (int y = 0; y < out.bgr.rows; ++y) {
        for (int x = 0; x < out.bgr.cols; ++x) {
            const auto& p = cloud.at(x, y);
            out.bgr.at<cv::Vec3b>(y, x) = {p.b, p.g, p.r};
            const int id = static_cast<int>(p.label / 10);
            if (id < 2) continue;
            const cv::Rect pixel(x, y, 1, 1);
            boxes[id] = boxes.count(id) ? (boxes[id] | pixel) : pixel;
        }
    }
    for (const auto& [id, box] : boxes) out.objectBoxes[id] = cv::Rect2f(box);
    return out;
}

}  // namespace

// ---------------------------------------------------------------- box geometry and decoding

TEST(YoloDecoding, DarknetRowNormalisedCentreBoxBecomesPixelRectAsHandComputed) {
    // 640x480 image stretched to 320x320. cx = 0.5 * 640 = 320, w = 0.25 * 640 = 160 -> x 240..400;
    // cy = 0.25 * 480 = 120, h = 0.5 * 480 = 240 -> y 0..240. A box reaching past the right edge
    // (cx = 0.95 -> 608, w = 0.2 -> 128: x 544..672) is clipped to x 544..640.
    const cv::Mat out = (cv::Mat_<float>(2, 7) << 0.5f, 0.25f, 0.25f, 0.5f, 0.9f, 0.0f, 0.8f,  //
                         0.95f, 0.5f, 0.2f, 0.1f, 0.7f, 0.6f, 0.0f);
    const auto g = YoloInputGeometry::make({640, 480}, 320, CnnResizeMode::Stretch);
    const auto c = decodeYoloOutput(out, YoloLayout::DarknetRows, g, 0.25f);
    ASSERT_EQ(c.size(), 2u);
    expectBox(c[0].box, {240, 0, 160, 240});
    EXPECT_EQ(c[0].classId, 1);
    EXPECT_FLOAT_EQ(c[0].score, 0.8f);  // OpenCV's Darknet scores already include objectness
    expectBox(c[1].box, {544, 216, 96, 48});
    EXPECT_EQ(c[1].classId, 0);
}

TEST(YoloDecoding, LetterboxGeometryAsHandComputed) {
    // 640x480 into 320: scale 0.5, resized 320x240, (320 - 240) / 2 = 40 px of grey on top.
    const auto land = YoloInputGeometry::make({640, 480}, 320, CnnResizeMode::Letterbox);
    EXPECT_FLOAT_EQ(land.scaleX, 0.5f);
    EXPECT_FLOAT_EQ(land.scaleY, 0.5f);
    EXPECT_FLOAT_EQ(land.padX, 0.0f);
    EXPECT_FLOAT_EQ(land.padY, 40.0f);
    // Input box centre (160, 120), 80x80 -> image x (120 / 0.5) = 240..400, y (80 - 40) / 0.5 =
    // 80..240.
    expectBox(land.toImageRect(160, 120, 80, 80), {240, 80, 160, 160});
    // Portrait: the padding goes left and right.
    const auto portrait = YoloInputGeometry::make({480, 640}, 320, CnnResizeMode::Letterbox);
    EXPECT_FLOAT_EQ(portrait.padX, 40.0f);
    EXPECT_FLOAT_EQ(portrait.padY, 0.0f);
    // A box wholly inside the padding has no image pixels.
    EXPECT_LE(land.toImageRect(160, 10, 20, 10).height, 0.0f);
}

TEST(YoloDecoding, InputBlobIsRgbUnitRangeWithGreyLetterboxBars) {
    const cv::Mat blue(480, 640, CV_8UC3, cv::Scalar(255, 0, 0));
    const auto g = YoloInputGeometry::make(blue.size(), 320, CnnResizeMode::Letterbox);
    const cv::Mat blob = makeYoloInputBlob(blue, g);
    ASSERT_EQ(blob.dims, 4);
    EXPECT_EQ(blob.size[1], 3);
    EXPECT_EQ(blob.size[2], 320);
    auto at = [&](int channel, int y, int x) { return blob.ptr<float>(0, channel)[y * 320 + x]; };
    EXPECT_FLOAT_EQ(at(2, 160, 160), 1.0f);  // blue is the last channel in RGB order
    EXPECT_FLOAT_EQ(at(0, 160, 160), 0.0f);
    EXPECT_NEAR(at(0, 10, 160), 114.0f / 255.0f, 1e-6f);   // the bar above the image
    EXPECT_NEAR(at(2, 300, 160), 114.0f / 255.0f, 1e-6f);  // and below
}

TEST(YoloDecoding, OnnxLayoutIsToldFromTheShape) {
    const int classes = 4;
    EXPECT_EQ(onnxOutputLayout(cv::Mat(std::vector<int>{1, 100, 9}, CV_32F), classes),
              YoloLayout::RowsWithObjectness);
    EXPECT_EQ(onnxOutputLayout(cv::Mat(std::vector<int>{1, 8, 100}, CV_32F), classes),
              YoloLayout::ColumnsNoObjectness);
    expectModelError(
        [&] {
            onnxOutputLayout(cv::Mat(std::vector<int>{1, 10, 7}, CV_32F), classes);
        },
        {"[1 x 10 x 7]", "C = 4"});
    EXPECT_EQ(yoloClassCount(cv::Mat(std::vector<int>{1, 8, 100}, CV_32F),
                             YoloLayout::ColumnsNoObjectness),
              4);
}

TEST(YoloDecoding, OnnxRowsMultiplyObjectnessAndColumnsDoNot) {
    // Same two candidates in both layouts, in input pixels (stretch 320 -> 640x480: x * 2,
    // y * 1.5). Row 0: objectness 0.5 x class 1 prob 0.8 = 0.4. Row 1: 0.9 x 0.2 = 0.18 < 0.25.
    const cv::Mat rows = tensor3(2, 7,
                                 {100, 100, 20, 40, 0.5f, 0.1f, 0.8f,  //
                                  200, 50, 10, 10, 0.9f, 0.2f, 0.0f});
    const auto g = YoloInputGeometry::make({640, 480}, 320, CnnResizeMode::Stretch);
    const auto r = decodeYoloOutput(rows, YoloLayout::RowsWithObjectness, g, 0.25f);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FLOAT_EQ(r[0].score, 0.4f);
    EXPECT_EQ(r[0].classId, 1);
    expectBox(r[0].box, {180, 120, 40, 60});

    const cv::Mat columns = tensor3(6, 2,
                                    {100, 200,  //
                                     100, 50,   //
                                     20, 10,    //
                                     40, 10,    //
                                     0.1f, 0.18f, 0.4f, 0.0f});
    const auto c = decodeYoloOutput(columns, YoloLayout::ColumnsNoObjectness, g, 0.25f);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FLOAT_EQ(c[0].score, 0.4f);
    EXPECT_EQ(c[0].classId, 1);
    expectBox(c[0].box, r[0].box);
}

TEST(YoloDecoding, RowsWithNaNOrInfinityAreSkipped) {
    const float nan = std::nanf("");
    const float inf = std::numeric_limits<float>::infinity();
    const cv::Mat out = (cv::Mat_<float>(4, 6) << nan, 0.5f, 0.1f, 0.1f, 0.9f, 0.9f,  //
                         0.5f, 0.5f, inf, 0.1f, 0.9f, 0.9f,                           //
                         0.5f, 0.5f, 0.1f, 0.1f, 0.9f, nan,                           //
                         0.5f, 0.5f, 0.1f, 0.1f, 0.9f, 0.7f);
    const auto g = YoloInputGeometry::make({100, 100}, 320, CnnResizeMode::Stretch);
    const auto c = decodeYoloOutput(out, YoloLayout::DarknetRows, g, 0.25f);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_FLOAT_EQ(c[0].score, 0.7f);
    // Too few columns to hold any class score is refused rather than read past the row.
    EXPECT_THROW(
        decodeYoloOutput(cv::Mat(3, 5, CV_32F, cv::Scalar(0.5)), YoloLayout::DarknetRows, g, 0.25f),
        std::invalid_argument);
}

TEST(YoloDecoding, NmsRemovesDuplicatesWithinAClassOnly) {
    // Raw Darknet rows (C = 2: class 0 "cup", class 1 "sports ball") on a 320x320 image:
    // two overlapping cups (IoU 0.82), a ball on top of the first cup, a cup far away.
    const cv::Mat out = (cv::Mat_<float>(4, 7) << 0.30f, 0.30f, 0.20f, 0.20f, 0.9f, 0.90f, 0,  //
                         0.31f, 0.31f, 0.20f, 0.20f, 0.9f, 0.80f, 0,                           //
                         0.30f, 0.30f, 0.20f, 0.20f, 0.9f, 0, 0.70f,                           //
                         0.80f, 0.80f, 0.10f, 0.10f, 0.9f, 0.50f, 0);
    const auto g = YoloInputGeometry::make({320, 320}, 320, CnnResizeMode::Stretch);
    const auto raw = decodeYoloOutput(out, YoloLayout::DarknetRows, g, 0.25f);
    ASSERT_EQ(raw.size(), 4u);
    const auto kept = suppressNonMaxima(raw, 0.25f, 0.45f);
    ASSERT_EQ(kept.size(), 3u);
    EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
    EXPECT_EQ(kept[0].classId, 0);
    expectBox(kept[0].box, {64, 64, 64, 64});
    EXPECT_EQ(kept[1].classId, 1);  // the ball survives the better cup on the same spot
    EXPECT_FLOAT_EQ(kept[2].score, 0.5f);
    // A looser threshold keeps the duplicate: IoU (60.8^2) / (2 * 64^2 - 60.8^2) = 0.82.
    EXPECT_EQ(suppressNonMaxima(raw, 0.25f, 0.9f).size(), 4u);
}

// ---------------------------------------------------------------- class map and names

TEST(CnnClassMap, MapsSportsBallToBallAndIgnoresPerson) {
    const CnnClassMap map({"person", "sports ball", "cup", "laser dot"},
                          {{"sports ball", "ball"}, {"cup", "cup"}, {"laser dot", "laser"}},
                          "test");
    EXPECT_TRUE(map.ignored(0));
    EXPECT_EQ(map.kind(1), ObjectKind::Ball);
    EXPECT_EQ(map.kind(2), ObjectKind::Cup);
    EXPECT_TRUE(map.laser(3));
    EXPECT_FALSE(map.kind(3).has_value());
    EXPECT_TRUE(map.hasLaser());
    EXPECT_FALSE(CnnClassMap({"cup"}, {{"cup", "cup"}}, "test").hasLaser());
}

TEST(CnnClassMap, UnknownTargetOrModelClassNamesTheFile) {
    expectModelError(
        [] {
            CnnClassMap({"cup"}, {{"cup", "mug"}}, "models/x.json");
        },
        {"models/x.json", "\"mug\"", "banana", "laser"});
    expectModelError(
        [] {
            CnnClassMap({"sports ball"}, {{"sportsball", "ball"}}, "models/x.json");
        },
        {"models/x.json", "\"sportsball\"", "not a class of the model"});
}

TEST(CnnClassMap, ShippedConfigMapsTheEightCocoClasses) {
    LASERGRASP_REQUIRE_SHARED_DATA(kYoloDir + "/coco.names");
    const CnnModelConfig config = shippedConfig();
    const CnnClassMap map(readClassNames(config.namesPath), config.classMap, config.configPath);
    ASSERT_EQ(map.classCount(), 80);
    const auto& names = map.names();
    auto indexOf = [&](const std::string& n) {
        return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
    };
    EXPECT_EQ(map.kind(indexOf("sports ball")), ObjectKind::Ball);
    EXPECT_EQ(map.kind(indexOf("teddy bear")), ObjectKind::Toy);
    EXPECT_EQ(map.kind(indexOf("cup")), ObjectKind::Cup);
    EXPECT_TRUE(map.ignored(indexOf("person")));
    EXPECT_TRUE(map.ignored(indexOf("bowl")));
    EXPECT_FALSE(map.hasLaser());
    int mapped = 0;
    for (int i = 0; i < map.classCount(); ++i) mapped += map.ignored(i) ? 0 : 1;
    EXPECT_EQ(mapped, 8);
}

TEST(CnnClassMap, NamesFileToleratesCrLfAndTrailingBlankLinesOnly) {
    EXPECT_EQ(readClassNames(writeTemp("crlf.names", "cup\r\nsports ball\r\n\r\n")),
              (std::vector<std::string>{"cup", "sports ball"}));
    const std::string gap = writeTemp("gap.names", "cup\n\nfork\n");
    expectModelError([&] { readClassNames(gap); }, {gap, "line 2 is blank"});
    const std::string empty = writeTemp("empty.names", "\n\n");
    expectModelError([&] { readClassNames(empty); }, {empty, "empty"});
    expectModelError([] { readClassNames("/nonexistent/coco.names"); },
                     {"/nonexistent/coco.names", "cannot open"});
}

// ---------------------------------------------------------------- model config JSON

TEST(CnnModelConfig, ShippedConfigResolvesPathsAgainstTheDataRoot) {
    const CnnModelConfig c = loadCnnModelConfig(sourcePath(kShippedConfig), "/data/root");
    EXPECT_EQ(c.name, "yolo-fastest-1.1-coco");
    EXPECT_EQ(c.format, CnnModelFormat::Darknet);
    EXPECT_EQ(c.modelPath, "/data/root/models/yolo-fastest-1.1-coco/yolo-fastest-1.1.cfg");
    EXPECT_EQ(c.weightsPath, "/data/root/models/yolo-fastest-1.1-coco/yolo-fastest-1.1.weights");
    EXPECT_EQ(c.namesPath, "/data/root/models/yolo-fastest-1.1-coco/coco.names");
    EXPECT_EQ(c.inputSize, 320);
    EXPECT_EQ(c.resize, CnnResizeMode::Stretch);
    EXPECT_FLOAT_EQ(c.scoreThreshold, 0.25f);
    EXPECT_FLOAT_EQ(c.nmsThreshold, 0.45f);
    EXPECT_EQ(c.classMap.size(), 8u);
    EXPECT_EQ(c.classMap.at("sports ball"), "ball");
    EXPECT_EQ(c.classMap.at("teddy bear"), "toy");
    EXPECT_EQ(c.configPath, sourcePath(kShippedConfig));
}

TEST(CnnModelConfig, BadFilesGiveErrorsNamingTheFile) {
    expectModelError([] { loadCnnModelConfig("/nonexistent/model.json", "/d"); },
                     {"/nonexistent/model.json", "cannot open"});
    const std::string notJson = writeTemp("bad.json", "{\"name\": ");
    expectModelError([&] { loadCnnModelConfig(notJson, "/d"); }, {notJson, "not valid JSON"});

    const std::string good = readAll(sourcePath(kShippedConfig));
    auto edited = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        s.replace(s.find(from), from.size(), to);
        return writeTemp("edited.json", s);
    };
    const std::string noWeights = edited("\"weights\"", "\"weightz\"");
    expectModelError([&] { loadCnnModelConfig(noWeights, "/d"); }, {noWeights, "\"weightz\""});
    const std::string badFormat = edited("\"darknet\"", "\"caffe\"");
    expectModelError([&] { loadCnnModelConfig(badFormat, "/d"); }, {badFormat, "\"caffe\""});
    const std::string badSize = edited("320", "\"big\"");
    expectModelError([&] { loadCnnModelConfig(badSize, "/d"); }, {badSize, "input_size"});
    const std::string badScore = edited("0.25", "1.5");
    expectModelError([&] { loadCnnModelConfig(badScore, "/d"); }, {badScore, "score_threshold"});
    const std::string badResize = edited("\"stretch\"", "\"crop\"");
    expectModelError([&] { loadCnnModelConfig(badResize, "/d"); }, {badResize, "\"crop\""});
    const std::string overflow = edited("0.25", "1e400");
    expectModelError([&] { loadCnnModelConfig(overflow, "/d"); }, {overflow, "not valid JSON"});
    // 80 000 levels are refused while parsing; a nested value within the depth limit is named by
    // its type only (dump() recursed until the stack overflowed).
    const std::string deepName =
        edited("\"yolo-fastest-1.1-coco\"", std::string(80000, '[') + std::string(80000, ']'));
    expectModelError([&] { loadCnnModelConfig(deepName, "/d"); },
                     {deepName, "nested more than 64 levels deep"});
    const std::string nestedName =
        edited("\"yolo-fastest-1.1-coco\"", std::string(20, '[') + std::string(20, ']'));
    expectModelError([&] { loadCnnModelConfig(nestedName, "/d"); },
                     {nestedName, "\"name\" must be a non-empty string, got an array"});
}

TEST(CnnModelConfig, TableValuesOverrideOnlyWhenNotZero) {
    const CnnModelConfig base = loadCnnModelConfig(sourcePath(kShippedConfig), "/d");
    ParameterSet params;
    const CnnModelConfig same = applyCnnParameters(base, params);
    EXPECT_EQ(same.inputSize, 320);
    EXPECT_FLOAT_EQ(same.scoreThreshold, 0.25f);
    params.set(param::vision_cnn_input_size, 416);
    params.set(param::vision_cnn_score_threshold, 0.5);
    params.set(param::vision_cnn_nms_threshold, 0.3);
    const CnnModelConfig changed = applyCnnParameters(base, params);
    EXPECT_EQ(changed.inputSize, 416);
    EXPECT_FLOAT_EQ(changed.scoreThreshold, 0.5f);
    EXPECT_FLOAT_EQ(changed.nmsThreshold, 0.3f);
    EXPECT_EQ(parameterSpec("vision.cnn.model_config").defaultValue,
              ParameterValue(std::string(kShippedConfig)));
}

TEST(CnnModelConfig, SharedDataRootPrefersTheEnvironment) {
    const char* old = std::getenv("LASERGRASP_SHARED_DATA");
    const std::string saved = old ? old : "";
    ::unsetenv("LASERGRASP_SHARED_DATA");
    EXPECT_EQ(sharedDataRoot("/src/lasergrasp"), "/src/shared/data");
    ::setenv("LASERGRASP_SHARED_DATA", "/mnt/data/", 1);
    EXPECT_EQ(sharedDataRoot("/src/lasergrasp"), "/mnt/data/");
    if (old) {
        ::setenv("LASERGRASP_SHARED_DATA", saved.c_str(), 1);
    } else {
        ::unsetenv("LASERGRASP_SHARED_DATA");
    }
}

// ---------------------------------------------------------------- ONNX models (project-made)

class TinyOnnx : public ::testing::TestWithParam<const char*> {};

TEST_P(TinyOnnx, LoadsAndDecodesTheBoxesPutIntoIt) {
    const CnnDetector detector(tinyOnnxConfig(GetParam()));
    EXPECT_TRUE(detector.classMap().hasLaser());
    // White: the model's scores are at full strength (see tools/make_test_onnx.py); the image
    // is letterboxed (scale 0.5, 40 px bars), so image boxes are the script's input boxes
    // mapped back by hand: x = 2 x_in, y = 2 (y_in - 40).
    const cv::Mat white(480, 640, CV_8UC3, cv::Scalar::all(255));
    const Detections d = detector.detect(white);
    ASSERT_EQ(d.objects.size(), 2u);  // the duplicate cup, the weak cup and the person are gone
    EXPECT_EQ(d.objects[0].kind, ObjectKind::Cup);
    EXPECT_NEAR(d.objects[0].score, 0.855f, 1e-5f);
    expectBox(d.objects[0].box, {100, 100, 100, 80});
    EXPECT_EQ(d.objects[0].modelLabel, "cup");
    EXPECT_EQ(d.objects[0].source, "tiny-onnx");
    EXPECT_EQ(d.objects[1].kind, ObjectKind::Ball);
    EXPECT_EQ(d.objects[1].modelLabel, "sports ball");
    EXPECT_NEAR(d.objects[1].score, 0.7f, 1e-5f);
    expectBox(d.objects[1].box, {400, 300, 80, 80});
    ASSERT_TRUE(d.laser.has_value());
    EXPECT_TRUE(d.laser->isLaser());
    EXPECT_NEAR(d.laser->score, 0.6f, 1e-5f);  // the better of the two laser boxes
    expectBox(d.laser->box, {150, 130, 10, 10});
    EXPECT_TRUE(d.status.empty());

    // Black: the scores follow the input down to 0.
    const Detections none = detector.detect(cv::Mat(320, 320, CV_8UC3, cv::Scalar::all(0)));
    EXPECT_TRUE(none.objects.empty());
    EXPECT_FALSE(none.laser.has_value());
    EXPECT_NE(none.status.find("no object"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(BothLayouts, TinyOnnx,
                         ::testing::Values("tiny-yolo-rows.onnx", "tiny-yolo-columns.onnx"));

TEST(CnnDetectorOnnx, NamesCountNotMatchingTheModelIsAnError) {
    CnnModelConfig c = tinyOnnxConfig("tiny-yolo-rows.onnx");
    c.namesPath = writeTemp("two.names", "cup\nsports ball\n");
    c.classMap = {{"cup", "cup"}};
    expectModelError([&] { CnnDetector{c}; }, {c.modelPath, c.namesPath, "[1 x 7 x 9]", "C = 2"});
}

TEST(CnnDetectorOnnx, CorruptOrMissingOnnxFileIsAnErrorNamingIt) {
    CnnModelConfig c = tinyOnnxConfig("tiny-yolo-rows.onnx");
    c.modelPath = writeTemp("garbage.onnx", randomBytes(3000, 7));
    expectModelError([&] { CnnDetector{c}; }, {c.modelPath, "cannot read the model"});
    c.modelPath = "/nonexistent/model.onnx";
    std::string error;
    EXPECT_FALSE(CnnDetector::tryLoad(c, error).has_value());
    EXPECT_NE(error.find("/nonexistent/model.onnx"), std::string::npos) << error;
}

TEST(CnnDetectorOnnx, InputSizeMustBeAMultipleOf32AndImagesBgr) {
    CnnModelConfig c = tinyOnnxConfig("tiny-yolo-rows.onnx");
    c.inputSize = 300;
    expectModelError([&] { CnnDetector{c}; }, {"input size 300", "multiple of 32"});
    c.inputSize = 320;
    c.nmsThreshold = std::nanf("");
    expectModelError([&] { CnnDetector{c}; }, {"thresholds must be in [0, 1]"});
    const CnnDetector detector(tinyOnnxConfig("tiny-yolo-rows.onnx"));
    EXPECT_THROW(detector.detect(cv::Mat()), std::invalid_argument);
    EXPECT_THROW(detector.detect(cv::Mat(10, 10, CV_8UC1)), std::invalid_argument);
}

// ---------------------------------------------------------------- the real Yolo-Fastest 1.1

TEST(CnnDetectorYoloFastest, FindsBothCupsOfARealKinectFrameWhereTheyAre) {
    LASERGRASP_REQUIRE_SHARED_DATA(kYoloDir + "/yolo-fastest-1.1.weights");
    LASERGRASP_REQUIRE_SHARED_DATA(kCupsScene);
    const LabelledImage scene = loadMosdScene(sharedDataPath(kCupsScene));
    ASSERT_FALSE(scene.bgr.empty());
    // Objects 2 and 3 of this scene are the two white cups (looked at); their boxes come from
    // the dataset's per-pixel labels.
    ASSERT_EQ(scene.objectBoxes.size(), 4u);
    const cv::Rect2f lowerCup = scene.objectBoxes.at(2);
    const cv::Rect2f upperCup = scene.objectBoxes.at(3);

    CnnModelConfig config = shippedConfig();
    config.scoreThreshold = 0.2f;  // the upper cup scores about 0.22
    const CnnDetector detector(config);
    const Detections d = detector.detect(scene.bgr);
    std::vector<cv::Rect2f> cups;
    for (const Detection& det : d.objects) {
        EXPECT_TRUE(det.kind.has_value());
        EXPECT_EQ(det.source, "yolo-fastest-1.1-coco");
        EXPECT_TRUE(det.modelLabel != "bowl" && det.modelLabel != "person") << det.modelLabel;
        if (det.kind == ObjectKind::Cup) cups.push_back(det.box);
    }
    ASSERT_EQ(cups.size(), 2u) << "one box per cup after NMS";
    for (const cv::Rect2f& cup : cups) {
        EXPECT_GT(std::max(iou(cup, lowerCup), iou(cup, upperCup)), 0.5f)
            << "cup box " << cup << " is not on a cup";
    }
    EXPECT_GT(std::max(iou(cups[0], lowerCup), iou(cups[1], lowerCup)), 0.5f);
    EXPECT_GT(std::max(iou(cups[0], upperCup), iou(cups[1], upperCup)), 0.5f);
    EXPECT_FALSE(d.laser.has_value());  // COCO has no laser class

    // At the shipped threshold only the clearer (lower) cup stays.
    const CnnDetector shipped(shippedConfig());
    const Detections strict = shipped.detect(scene.bgr);
    ASSERT_FALSE(strict.objects.empty());
    EXPECT_EQ(strict.objects[0].kind, ObjectKind::Cup);
    EXPECT_GT(iou(strict.objects[0].box, lowerCup), 0.5f);
}

TEST(CnnDetectorYoloFastest, FindsTheCupAndTheBallOfASimulatedFrameWhereTheTruthIs) {
    LASERGRASP_REQUIRE_SHARED_DATA(kYoloDir + "/yolo-fastest-1.1.weights");
    SimulatedSource source(demoScene(), ParameterSet(), false);
    const auto frame = source.grabWithTruth();
    ASSERT_TRUE(frame);
    CnnModelConfig config = shippedConfig();
    config.scoreThreshold = 0.2f;
    const Detections d = CnnDetector(config).detect(frame->frame.color);
    ASSERT_FALSE(d.objects.empty()) << d.status;
    auto bestIou = [&](ObjectKind kind, const cv::Rect2f& truth) {
        float best = 0.0f;
        for (const Detection& det : d.objects) {
            if (det.kind == kind) best = std::max(best, iou(det.box, truth));
        }
        return best;
    };
    for (const ObjectTruth& o : frame->truth.objects) {
        // The COCO model knows real cups and balls; the procedural ones look enough like them
        // (about 0.4 here). It takes the procedural orange for a ball, so others are not checked.
        if (o.kind == ObjectKind::Cup || o.kind == ObjectKind::Ball) {
            EXPECT_GT(bestIou(o.kind, cv::Rect2f(o.box)), 0.5f) << o.name << " at " << o.box;
        }
    }
    for (const Detection& det : d.objects) {
        float overlap = 0.0f;
        for (const ObjectTruth& o : frame->truth.objects) {
            overlap = std::max(overlap, iou(det.box, cv::Rect2f(o.box)));
        }
        EXPECT_GT(overlap, 0.3f) << det.modelLabel << " box " << det.box << " is on no object";
    }
}

TEST(CnnDetectorYoloFastest, RepeatedRunsGiveTheSameBoxesAndTimeIsReported) {
    LASERGRASP_REQUIRE_SHARED_DATA(kYoloDir + "/yolo-fastest-1.1.weights");
    LASERGRASP_REQUIRE_SHARED_DATA(kCupsScene);
    const cv::Mat image = loadMosdScene(sharedDataPath(kCupsScene)).bgr;
    ASSERT_EQ(image.size(), cv::Size(640, 480));
    const CnnDetector detector(shippedConfig());
    const Detections first = detector.detect(image);
    ASSERT_FALSE(first.objects.empty());
    std::vector<double> ms;
    for (int i = 0; i < 20; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const Detections again = detector.detect(image);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        ASSERT_EQ(again.objects.size(), first.objects.size());
        expectBox(again.objects[0].box, first.objects[0].box, 1e-4f);
    }
    std::nth_element(ms.begin(), ms.begin() + 10, ms.end());
    const double median = ms[10];
    std::cout << "[ timing ] yolo-fastest-1.1 detect() on 640x480 at input 320: median " << median
              << " ms of 20 runs\n";
    RecordProperty("detect_ms_median", std::to_string(median));
}

TEST(CnnDetectorYoloFastest, MissingOrCorruptFilesGiveErrorsNamingTheFile) {
    LASERGRASP_REQUIRE_SHARED_DATA(kYoloDir + "/yolo-fastest-1.1.weights");
    const CnnModelConfig good = shippedConfig();

    CnnModelConfig c = good;
    c.modelPath = "/nonexistent/yolo.cfg";
    expectModelError([&] { CnnDetector{c}; }, {"/nonexistent/yolo.cfg", "not found"});
    c = good;
    c.weightsPath = "/nonexistent/yolo.weights";
    expectModelError([&] { CnnDetector{c}; }, {"/nonexistent/yolo.weights", "not found"});
    c = good;
    c.namesPath = "/nonexistent/coco.names";
    std::string error;
    EXPECT_FALSE(CnnDetector::tryLoad(c, error).has_value());
    EXPECT_NE(error.find("/nonexistent/coco.names"), std::string::npos) << error;

    // 79 names for an 80-class model.
    std::string names = readAll(good.namesPath);
    names.erase(names.rfind("toothbrush"));
    c = good;
    c.namesPath = writeTemp("79.names", names);
    expectModelError([&] { CnnDetector{c}; }, {c.namesPath, "79 class names", "80 classes"});

    // Truncated weights: OpenCV alone would load them and leave the rest undefined.
    const std::string weights = readAll(good.weightsPath);
    c = good;
    c.weightsPath = writeTemp("truncated.weights", weights.substr(0, weights.size() / 2));
    expectModelError([&] { CnnDetector{c}; }, {c.weightsPath, "truncated"});

    // Garbage of the wrong size.
    c = good;
    c.weightsPath = writeTemp("garbage.weights", randomBytes(100000, 3));
    expectModelError([&] { CnnDetector{c}; }, {c.weightsPath});
}

TEST(CnnDetectorYoloFastest, GarbageWeightsOfTheRightSizeDoNotCrash) {
    LASERGRASP_REQUIRE_SHARED_DATA(kYoloDir + "/yolo-fastest-1.1.weights");
    CnnModelConfig c = shippedConfig();
    // A valid header and random bytes as weights: nothing can tell them from real ones, so the
    // detector must survive whatever (NaN, huge numbers) comes out.
    const std::string weights = readAll(c.weightsPath);
    constexpr std::size_t kHeader = 20;  // version 0.2.5: three int32 and an int64
    c.weightsPath = writeTemp(
        "random.weights", weights.substr(0, kHeader) + randomBytes(weights.size() - kHeader, 11));
    const CnnDetector detector(c);
    const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(40, 120, 200));
    const Detections d = detector.detect(image);
    for (const Detection& det : d.objects) {
        EXPECT_TRUE(std::isfinite(det.score));
        EXPECT_TRUE((cv::Rect2f(0, 0, 640, 480) & det.box) == det.box) << det.box;
    }
}
