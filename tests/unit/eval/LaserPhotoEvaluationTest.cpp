#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/Paths.h"
#include "eval/LaserPhotoEvaluation.h"
#include "support/TestData.h"

using namespace lasergrasp::core;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("lasergrasp-photos-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void writeText(const fs::path& file, const std::string& text) {
    std::ofstream(file) << text;
}

/// A red pointer's dot as a camera sees it: a clipped white core in a red halo.
void drawRedDot(cv::Mat& image, const cv::Point2f& centre, double coreSigma) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            const double core = 400.0 * std::exp(-0.5 * d2 / (coreSigma * coreSigma));
            const double halo = std::exp(-0.5 * d2 / (9.0 * coreSigma * coreSigma));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            p[0] = cv::saturate_cast<uchar>(p[0] + core + 10 * halo);
            p[1] = cv::saturate_cast<uchar>(p[1] + core + 10 * halo);
            p[2] = cv::saturate_cast<uchar>(p[2] + core + 150 * halo);
        }
    }
}

}  // namespace

TEST(LaserPhotos, ReadsPhotosWithTheirDotsAndDistractors) {
    const fs::path dir = tempDir("read");
    writeText(dir / "labels.csv",
              "# a comment\nfile,color,scale,kind,x,y\n"
              "a.jpg,red,0.25,laser,10,20\na.jpg,red,0.25,distractor,30,40\n"
              "b.png,,1,none,,\n");
    writeText(dir / "a.jpg", "");
    writeText(dir / "b.png", "");
    const auto photos = readLaserPhotos(dir / "labels.csv", dir);
    ASSERT_EQ(photos.size(), 2u);
    EXPECT_EQ(photos[0].file, dir / "a.jpg");
    EXPECT_EQ(photos[0].color, "red");
    EXPECT_DOUBLE_EQ(photos[0].scale, 0.25);
    ASSERT_EQ(photos[0].dots.size(), 1u);
    EXPECT_EQ(photos[0].dots[0], cv::Point2f(10, 20));
    ASSERT_EQ(photos[0].distractors.size(), 1u);
    EXPECT_TRUE(photos[1].dots.empty());
    EXPECT_EQ(photos[1].color, "");
}

TEST(LaserPhotos, NamesTheLineOfABadLabel) {
    const fs::path dir = tempDir("bad");
    const std::string header = "file,color,scale,kind,x,y\n";
    const std::pair<std::string, std::string> cases[] = {
        {"file,x,y\n", "header"},
        {header + "a.jpg,red,0.25,laser,ten,20\n", ":2: x is 'ten', not a finite pixel coordinate"},
        {header + "a.jpg,red,0.25,laser,5,1e300\n",
         ":2: y is '1e300', not a finite pixel coordinate"},
        {header + "a.jpg,blue,0.25,laser,1,2\n", "colour 'blue'"},
        {header + "a.jpg,red,2,laser,1,2\n", "scale"},
        {header + "a.jpg,red,0.5,dot,1,2\n", "kind 'dot'"},
        {header + "a.jpg,red,0.5,laser,1,2\na.jpg,red,0.25,laser,3,4\n", ":3: colour or scale"},
        {header + "a.jpg,red,0.5,laser,1\n", "6 cells"},
        {header + "gone.jpg,red,0.5,laser,1,2\n",
         ":2: " + (dir / "gone.jpg").string() + " not found"},
        {header, "no photo is labelled"},
        {"", "no header"}};
    writeText(dir / "a.jpg", "");
    for (const auto& [text, expected] : cases) {
        writeText(dir / "labels.csv", text);
        try {
            readLaserPhotos(dir / "labels.csv", dir);
            ADD_FAILURE() << "accepted: " << text;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW(readLaserPhotos(dir / "missing.csv", dir), std::runtime_error);
}

TEST(LaserPhotos, TheHsvBaselineTakesTheLargestBlobOfThePointersColour) {
    cv::Mat image(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
    cv::circle(image, {200, 100}, 4, cv::Scalar(40, 40, 250), cv::FILLED);   // red
    cv::circle(image, {60, 60}, 6, cv::Scalar(255, 255, 255), cv::FILLED);   // white glint
    cv::circle(image, {250, 200}, 60, cv::Scalar(30, 30, 240), cv::FILLED);  // a red object
    const auto red = hsvBaselineDot(image, "red");
    ASSERT_TRUE(red.has_value());
    EXPECT_LT(cv::norm(*red - cv::Point2f(200, 100)), 0.5);
    EXPECT_FALSE(hsvBaselineDot(image, "green").has_value());
}

TEST(LaserPhotos, ScoresDotsOnTheShrunkPhotoAndFalseDetectionsOnItsTiles) {
    const fs::path dir = tempDir("score");
    cv::Mat photo(960, 1280, CV_8UC3, cv::Scalar(80, 90, 100));
    cv::RNG rng(2);
    cv::Mat noise(photo.size(), CV_8UC3);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
    photo += noise;
    drawRedDot(photo, {901.0f, 402.0f}, 3.0);
    // A red disc without a core: the HSV threshold takes it, the detector must not.
    cv::circle(photo, {300, 400}, 12, cv::Scalar(20, 20, 230), cv::FILLED);
    ASSERT_TRUE(cv::imwrite((dir / "dot.png").string(), photo));
    writeText(dir / "labels.csv",
              "file,color,scale,kind,x,y\ndot.png,red,0.5,laser,901,402\n"
              "dot.png,red,0.5,distractor,300,400\n");
    const auto photos = readLaserPhotos(dir / "labels.csv", dir);
    const LaserPhotoReport report = evaluateLaserPhotos(photos, ParameterSet(), {});
    // 640 x 480 after shrinking: 2 x 1 tiles of 320 px, the right one holds the dot.
    EXPECT_EQ(report.pointerColour.visible, 1);
    EXPECT_EQ(report.pointerColour.dotless, 1);
    EXPECT_EQ(report.pointerColour.hits4, 1) << report.toJson();
    EXPECT_EQ(report.pointerColour.falseOnDotless, 0) << report.toJson();
    EXPECT_EQ(report.autoColour.hits4, 1) << report.toJson();
    EXPECT_EQ(report.hsvBaseline.falseOnDotless, 1) << "the disc is red enough for a threshold";
    const auto json = nlohmann::json::parse(report.toJson());
    EXPECT_EQ(json["laser_photos"]["pointer_colour"]["laser_recall"], 1.0);
    // The disc is listed where the baseline's detection on it can be seen: in the left tile.
    bool listed = false;
    for (const auto& frame : json["laser_photos"]["frames_with_a_dot_or_a_detection"]) {
        if (frame["frame"] != "dot.png tile 0,0") continue;
        listed = true;
        ASSERT_EQ(frame["distractors"].size(), 1u);
        EXPECT_NEAR(frame["distractors"][0][0].get<double>(), 150.0, 1e-3);
        EXPECT_NEAR(frame["hsv_baseline"][0].get<double>(), 150.0, 2.0);
        EXPECT_TRUE(frame["pointer_colour"].is_null());
    }
    EXPECT_TRUE(listed) << json.dump();
}

TEST(LaserPhotos, TheLabelledRealPhotosAreThereAndInside) {
    LASERGRASP_REQUIRE_SHARED_DATA("laser/yuxueyang-red-photos/1.jpg");
    const auto photos =
        readLaserPhotos(lasergrasp::test::sourcePath("resources/labels/laser-photos.csv"),
                        lasergrasp::test::sharedDataPath(""));
    int dots = 0;
    for (const LaserPhoto& p : photos) {
        const cv::Mat image = cv::imread(p.file.string());
        ASSERT_FALSE(image.empty()) << p.file;
        for (const cv::Point2f& d : p.dots) {
            EXPECT_TRUE(cv::Rect2f(0, 0, float(image.cols), float(image.rows)).contains(d));
            ++dots;
        }
    }
    EXPECT_EQ(dots, 10);
}

TEST(LaserPhotos, TheDetectorFindsRealDotsTheHsvBaselineMisses) {
    LASERGRASP_REQUIRE_SHARED_DATA("laser/yuxueyang-red-photos/1.jpg");
    const auto photos =
        readLaserPhotos(lasergrasp::test::sourcePath("resources/labels/laser-photos.csv"),
                        lasergrasp::test::sharedDataPath(""));
    const LaserPhotoReport r = evaluateLaserPhotos(photos, ParameterSet(), {});
    // Development data, measured at this commit (docs/results.md has the figures with mOSD):
    // 4 of the 9 photos with a dot, one false detection on 21 dot-less frames; the baseline 2.
    EXPECT_EQ(r.pointerColour.visible, 9);
    EXPECT_GE(r.pointerColour.hits4, 4) << r.toJson();
    EXPECT_LE(r.pointerColour.falseOnDotless, 1) << r.toJson();
    EXPECT_GT(r.pointerColour.hits4, r.hsvBaseline.hits4) << r.toJson();
}
