// The learned laser detector: its spots and features, its model file, and the shipped model on
// synthetic and real dots.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "support/TestData.h"
#include "vision/LearnedLaserDetector.h"

using namespace lasergrasp::core;
namespace fs = std::filesystem;

namespace {

/// A grey, slightly noisy surface.
cv::Mat greySurface(int level = 110) {
    cv::Mat image(240, 320, CV_8UC3, cv::Scalar::all(level));
    cv::RNG rng(4);
    cv::Mat noise(image.size(), CV_8UC3);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 4);
    return image + noise;
}

/// Adds a dot whose core lifts the laser's channel by `core` and the others by a third of it,
/// with a faint halo of the laser's colour: no channel need clip.
void addDot(cv::Mat& image, int laserChannel, double core, const cv::Point2f& centre) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            const double c = std::exp(-0.5 * d2 / (1.2 * 1.2));
            const double ring = std::exp(-0.5 * d2 / (3.5 * 3.5));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) {
                const double lift = k == laserChannel ? core * c + 40.0 * ring : core / 3.0 * c;
                p[k] = cv::saturate_cast<uchar>(p[k] + lift);
            }
        }
    }
}

int featureIndex(const std::string& name) {
    const auto& names = laserSpotFeatureNames();
    for (int i = 0; i < kLaserSpotFeatureCount; ++i) {
        if (names[std::size_t(i)] == name) return i;
    }
    ADD_FAILURE() << "no feature " << name;
    return 0;
}

fs::path tempDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("lasergrasp-learned-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// The seed limits of the parameter table's defaults.
LaserSpotFinder::SeedLimits defaultSeeds() {
    return LearnedLaserSettings::withoutModel(ParameterSet()).seeds;
}

ParameterSet learnedParams(const std::string& colour = "red") {
    ParameterSet params;
    params.set(param::vision_laser_detector, std::string("learned"));
    params.set(param::vision_laser_color, colour);
    return params;
}

double errorOf(const LaserResult& r, const cv::Point2f& truth) {
    return r.laser ? cv::norm(r.laser->centre() - truth) : 1e9;
}

}  // namespace

TEST(LaserSpotFinder, FindsADotThatClipsNoChannelAndCentresItToASubPixel) {
    cv::Mat image = greySurface();
    const cv::Point2f at(150.4f, 101.7f);
    addDot(image, 2, 90.0, at);
    ASSERT_LT(image.at<cv::Vec3b>(102, 150)[2], 250) << "the dot must not clip";
    LaserSpotFinder finder(defaultSeeds());
    const auto spots = finder.spots(image);
    ASSERT_FALSE(spots.empty());
    EXPECT_LT(cv::norm(spots.front().centre - at), 0.5);
    EXPECT_GT(spots.front().topHat, 100.0f);
}

TEST(LaserSpotFinder, APlainSurfaceHasNoSpotAndABadImageIsRefused) {
    LaserSpotFinder finder(defaultSeeds());
    EXPECT_TRUE(finder.spots(greySurface()).empty());
    EXPECT_THROW(finder.spots(cv::Mat()), std::invalid_argument);
    EXPECT_THROW(finder.spots(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST(LaserSpotFinder, RowsAndColumnsOfLightAreNotSpots) {
    cv::Mat image = greySurface();
    cv::line(image, {20, 60}, {300, 60}, cv::Scalar::all(250), 1);    // a glossy edge
    cv::line(image, {200, 10}, {200, 230}, cv::Scalar::all(250), 2);  // a cable
    LaserSpotFinder finder(defaultSeeds());
    EXPECT_TRUE(finder.spots(image).empty());
}

TEST(LaserSpotFinder, AFaintDotIsSeededBesideMoreEdgesThanThereAreSeeds) {
    // A cluttered room: brighter edges, cables and shelves than a faint dot on a white wall.
    cv::Mat image = greySurface(180);
    LaserSpotFinder::SeedLimits limits = defaultSeeds();
    limits.limit = 5;
    for (int i = 0; i < 12; ++i) {
        cv::line(image, {10, 10 + 8 * i}, {310, 10 + 8 * i}, cv::Scalar::all(255), 1);
        cv::line(image, {10 + 8 * i, 120}, {10 + 8 * i, 230}, cv::Scalar::all(255), 1);
    }
    const cv::Point2f at(250.0f, 180.0f);
    cv::circle(image, at, 1, cv::Scalar(210, 195, 225), cv::FILLED);  // as on 2.jpg's wall
    LaserSpotFinder finder(limits);
    const auto spots = finder.spots(image);
    ASSERT_EQ(spots.size(), 1u) << "the dot is the only compact spot";
    EXPECT_LT(cv::norm(spots.front().centre - at), 1.0);
}

TEST(LaserSpotFinder, FeaturesNameTheChannelsRelativeToThePointersColour) {
    cv::Mat image = greySurface();
    const cv::Point2f at(160.0f, 120.0f);
    addDot(image, 2, 120.0, at);
    LaserSpotFinder finder(defaultSeeds());
    const LaserSpot spot = finder.spots(image).front();
    const auto both = finder.measure(image, spot, {LaserColor::Red, LaserColor::Green}, nullptr);
    ASSERT_EQ(both.size(), 2u);
    const LaserSpotFeatures& red = both[0];
    const LaserSpotFeatures& green = both[1];
    const int l = featureIndex("ring0_l"), a = featureIndex("ring0_a"), b = featureIndex("ring0_b");
    // Red: L = R, then B and G; green: L = G, then B and R.
    EXPECT_NEAR(red[std::size_t(l)], green[std::size_t(b)], 1e-3);
    EXPECT_NEAR(red[std::size_t(a)], green[std::size_t(a)], 1e-3);
    EXPECT_GT(red[std::size_t(l)], 2.0f * red[std::size_t(a)]) << "the red channel rises most";
    EXPECT_GT(red[std::size_t(featureIndex("halo_excess"))], 10.0f);
    EXPECT_LT(green[std::size_t(featureIndex("halo_excess"))], 0.0f);
    EXPECT_GT(red[std::size_t(featureIndex("roundness"))], 0.8f);
    EXPECT_FLOAT_EQ(red[std::size_t(featureIndex("added_known"))], 0.0f) << "no scene learnt";
}

TEST(LaserSpotModel, AMissingCorruptOrForeignModelIsRefusedWithItsReason) {
    const fs::path dir = tempDir("bad-models");
    EXPECT_THROW(
        {
            try {
                loadLaserSpotModel((dir / "none.json").string());
            } catch (const std::runtime_error& e) {
                EXPECT_NE(std::string(e.what()).find("none.json"), std::string::npos);
                throw;
            }
        },
        std::runtime_error);
    std::ofstream(dir / "corrupt.json") << "{\"schema\": 1, \"features\": [";
    EXPECT_THROW(loadLaserSpotModel((dir / "corrupt.json").string()), std::runtime_error);
    std::ofstream(dir / "foreign.json")
        << R"({"schema": 1, "features": ["a", "b"], "trees": "t.yml.gz", "provenance": "x"})";
    try {
        loadLaserSpotModel((dir / "foreign.json").string());
        ADD_FAILURE() << "a model of other features was taken";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("other features"), std::string::npos) << e.what();
    }
    nlohmann::json names = nlohmann::json::array();
    for (const char* n : laserSpotFeatureNames()) names.push_back(n);
    std::ofstream(dir / "notrees.json") << nlohmann::json{
        {"schema", 1},
        {"features", names},
        {"trees", "missing.yml.gz"},
        {"provenance", "x"}}.dump();
    EXPECT_THROW(loadLaserSpotModel((dir / "notrees.json").string()), std::runtime_error);
    std::ofstream(dir / "garbage.yml.gz") << "not a gzip file";
    std::ofstream(dir / "garbage.json") << nlohmann::json{
        {"schema", 1},
        {"features", names},
        {"trees", "garbage.yml.gz"},
        {"provenance", "x"}}.dump();
    EXPECT_THROW(loadLaserSpotModel((dir / "garbage.json").string()), std::runtime_error);
}

TEST(LaserSpotModel, ASavedModelLoadsAndScoresAsBefore) {
    // Two separable clouds of feature rows: label 1 where the first feature is high.
    cv::Mat features(200, kLaserSpotFeatureCount, CV_32F);
    cv::RNG rng(3);
    rng.fill(features, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::Mat labels(200, 1, CV_32S);
    for (int i = 0; i < 200; ++i) {
        labels.at<int>(i) = i % 2;
        features.at<float>(i, 0) += i % 2 ? 2.0f : 0.0f;
    }
    auto trees = cv::ml::Boost::create();
    trees->setWeakCount(10);
    trees->setMaxDepth(2);
    trees->train(cv::ml::TrainData::create(features, cv::ml::ROW_SAMPLE, labels));
    const LaserSpotModel model(trees, "a test");
    const fs::path dir = tempDir("round-trip");
    const std::string path = (dir / "sub" / "model.json").string();
    saveLaserSpotModel(model, path, R"({"dots": 100})", "nowhere");
    const auto loaded = loadLaserSpotModel(path);
    EXPECT_EQ(loaded->provenance(), "a test");
    const auto before = model.confidences(features), after = loaded->confidences(features);
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t i = 0; i < before.size(); ++i) EXPECT_NEAR(before[i], after[i], 1e-6);
    EXPECT_GT(after[1], 0.9);
    EXPECT_LT(after[0], 0.1);
}

TEST(LearnedLaserDetector, TheParameterChoosesTheDetector) {
    EXPECT_EQ(makeLaserDetector(ParameterSet())->name(), "laser-classic");
    EXPECT_EQ(makeLaserDetector(learnedParams())->name(), "laser-learned");
    ParameterSet missing = learnedParams();
    missing.set(param::vision_laser_learned_model, std::string("/nonexistent/model.json"));
    EXPECT_THROW(makeLaserDetector(missing), std::runtime_error);
}

TEST(LearnedLaserDetector, WithoutAModelItMeasuresSpotsButTakesNone) {
    cv::Mat image = greySurface();
    addDot(image, 2, 150.0, {100.0f, 80.0f});
    LearnedLaserDetector detector(LearnedLaserSettings::withoutModel(learnedParams()));
    const LaserResult r = detector.detect(image);
    EXPECT_FALSE(r.laser.has_value());
    EXPECT_EQ(r.status, "no laser: the learned detector has no model");
    EXPECT_FALSE(detector.lastSpots().empty());
}

TEST(LearnedLaserDetector, TheShippedModelFindsRedAndGreenDotsThatClipNoChannel) {
    for (const int channel : {2, 1}) {
        cv::Mat image = greySurface();
        const cv::Point2f at(201.3f, 77.6f);
        addDot(image, channel, 130.0, at);
        LearnedLaserDetector detector(learnedParams(channel == 2 ? "red" : "green"));
        const LaserResult r = detector.detect(image);
        EXPECT_LT(errorOf(r, at), 1.0) << r.status;
        EXPECT_EQ(r.channel, channel);
        LearnedLaserDetector autoColour(learnedParams("auto"));
        EXPECT_LT(errorOf(autoColour.detect(image), at), 1.0);
    }
}

TEST(LearnedLaserDetector, TheShippedModelTakesNoWhiteHighlightForADot) {
    cv::Mat image = greySurface();
    // A glossy highlight: white, soft, wider than a dot, lifting every channel alike.
    cv::GaussianBlur(image, image, {3, 3}, 0.0);
    cv::Mat spot(image.size(), CV_8UC3, cv::Scalar::all(0));
    cv::circle(spot, {160, 120}, 5, cv::Scalar::all(140), cv::FILLED);
    cv::GaussianBlur(spot, spot, {0, 0}, 2.5);
    image += spot;
    LearnedLaserDetector detector(learnedParams());
    const LaserResult r = detector.detect(image);
    EXPECT_FALSE(r.laser.has_value()) << r.status;
}

TEST(LearnedLaserDetector, FindsRealRedDotsOnAWhiteCabinetAndADarkMonitor) {
    LASERGRASP_REQUIRE_SHARED_DATA("laser/yuxueyang-red-photos/6.jpg");
    // Development data (resources/labels/laser-photos.csv): looked at, never fitted on. The
    // learned detector finds 4 of the 9 photos' dots (docs/results.md); these two among them.
    const struct {
        const char* file;
        cv::Point2f dot;
    } photos[] = {{"laser/yuxueyang-red-photos/6.jpg", {836.6f, 745.6f}},
                  {"laser/yuxueyang-red-photos/1.jpg", {2107.4f, 760.0f}}};
    for (const auto& p : photos) {
        const cv::Mat photo = cv::imread(lasergrasp::test::sharedDataPath(p.file));
        ASSERT_FALSE(photo.empty()) << p.file;
        cv::Mat shrunk;
        cv::resize(photo, shrunk, {}, 0.25, 0.25, cv::INTER_AREA);
        LearnedLaserDetector detector(learnedParams());
        const LaserResult r = detector.detect(shrunk);
        EXPECT_LT(errorOf(r, p.dot * 0.25f), 4.0) << p.file << ": " << r.status;
    }
}
