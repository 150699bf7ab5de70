#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/ImageCompare.h"

namespace lasergrasp::test {
namespace {

namespace fs = std::filesystem;

/// A colour image with structure at several scales (blurred noise plus shapes).
cv::Mat texturedImage(cv::Size size = {160, 120}) {
    cv::Mat image(size, CV_8UC3);
    cv::RNG rng(7);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(image, image, cv::Size(7, 7), 2.0);
    cv::rectangle(image, {20, 20, 50, 40}, {40, 200, 90}, cv::FILLED);
    cv::circle(image, {110, 70}, 25, {230, 60, 30}, cv::FILLED);
    cv::line(image, {0, 110}, {159, 90}, {255, 255, 255}, 2);
    return image;
}

cv::Mat withNoise(const cv::Mat& image, double sigma) {
    cv::Mat noise(image.size(), CV_16SC3);
    cv::RNG rng(11);
    rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
    cv::Mat out;
    cv::Mat wide;
    image.convertTo(wide, CV_16SC3);
    cv::add(wide, noise, wide);
    wide.convertTo(out, CV_8UC3);  // saturates
    return out;
}

/// A fresh, empty folder for files a test writes.
fs::path scratchDir(const std::string& name) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("lasergrasp_imagecompare_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

class ImageCompareTest : public ::testing::Test {
protected:
    // A developer updating GUI baselines may have this set; these tests check the normal mode.
    void SetUp() override { unsetenv("LASERGRASP_UPDATE_BASELINES"); }
};

TEST_F(ImageCompareTest, IdenticalImagesHaveSsimOneAndNoDifference) {
    const cv::Mat image = texturedImage();
    EXPECT_NEAR(ssim(image, image.clone()), 1.0, 1e-12);
    EXPECT_EQ(meanAbsoluteDifference(image, image.clone()), 0.0);
}

TEST_F(ImageCompareTest, FlatImagesFollowTheLuminanceTerm) {
    // With no variance SSIM reduces to (2 mx my + C1) / (mx^2 + my^2 + C1).
    const cv::Mat a(64, 64, CV_8UC1, cv::Scalar(100));
    const cv::Mat b(64, 64, CV_8UC1, cv::Scalar(150));
    const double c1 = 6.5025;
    EXPECT_NEAR(ssim(a, b), (2 * 100 * 150 + c1) / (100 * 100 + 150 * 150 + c1), 1e-9);
    EXPECT_NEAR(meanAbsoluteDifference(a, b), 50.0, 1e-12);
}

TEST_F(ImageCompareTest, NoiseLowersSsimMonotonically) {
    const cv::Mat image = texturedImage();
    const double light = ssim(image, withNoise(image, 3.0));
    const double heavy = ssim(image, withNoise(image, 25.0));
    EXPECT_LT(light, 1.0);
    EXPECT_GT(light, 0.9);
    EXPECT_LT(heavy, light);
    EXPECT_LT(heavy, 0.7);
    EXPECT_GT(meanAbsoluteDifference(image, withNoise(image, 25.0)),
              meanAbsoluteDifference(image, withNoise(image, 3.0)));
}

TEST_F(ImageCompareTest, MismatchedOrEmptyImagesAreRejected) {
    const cv::Mat image = texturedImage();
    EXPECT_THROW(ssim(image, cv::Mat()), std::invalid_argument);
    EXPECT_THROW(ssim(image, image(cv::Rect(0, 0, 100, 100)).clone()), std::invalid_argument);
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    EXPECT_NEAR(ssim(image, grey), 1.0, 1e-12);  // both compared on grey
    EXPECT_THROW(meanAbsoluteDifference(image, grey), std::invalid_argument);
}

TEST_F(ImageCompareTest, SameImagePassesAgainstItsBaseline) {
    const fs::path dir = scratchDir("same");
    const cv::Mat image = texturedImage();
    ASSERT_TRUE(cv::imwrite((dir / "view.png").string(), image));
    fs::create_directories(dir / "out");
    std::ofstream(dir / "out" / "view.actual.png") << "left by an earlier failure";
    EXPECT_TRUE(
        compareWithBaseline(image, (dir / "view.png").string(), (dir / "out").string(), 0.97));
    EXPECT_FALSE(fs::exists(dir / "out" / "view.actual.png"));
}

TEST_F(ImageCompareTest, ShiftedImageFailsAndLeavesActualAndDiff) {
    const fs::path dir = scratchDir("shifted");
    const cv::Mat image = texturedImage();
    ASSERT_TRUE(cv::imwrite((dir / "view.png").string(), image));
    cv::Mat shifted;
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 6, 0, 1, 0);
    cv::warpAffine(image, shifted, shift, image.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);

    const auto result =
        compareWithBaseline(shifted, (dir / "view.png").string(), (dir / "out").string(), 0.97);
    EXPECT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("SSIM"), std::string::npos) << result.message();
    EXPECT_TRUE(fs::exists(dir / "out" / "view.actual.png"));
    const cv::Mat diff = cv::imread((dir / "out" / "view.diff.png").string());
    ASSERT_FALSE(diff.empty());
    EXPECT_GT(cv::mean(diff)[0], 1.0);
}

TEST_F(ImageCompareTest, ALocalChangeFailsOnlyTheTileCheck) {
    const fs::path dir = scratchDir("local");
    const cv::Mat image = texturedImage({320, 240});
    ASSERT_TRUE(cv::imwrite((dir / "view.png").string(), image));
    cv::Mat patched = image.clone();
    cv::rectangle(patched, {250, 190, 24, 24}, {255, 255, 255}, cv::FILLED);  // a lost label

    EXPECT_GT(ssim(image, patched), 0.97);  // the whole-image mean barely notices
    const TileSsim worst = worstTileSsim(image, patched, kBaselineTile);
    EXPECT_LT(worst.ssim, 0.9);
    EXPECT_EQ(worst.tile, cv::Rect(240, 160, 80, 80));
    EXPECT_EQ(worstTileSsim(image, image, kBaselineTile).ssim, 1.0);
    EXPECT_EQ(worstTileSsim(image, patched, 300).tile, cv::Rect(0, 0, 300, 240));  // edge tiles
    EXPECT_THROW(worstTileSsim(image, image, 0), std::invalid_argument);

    const std::string baseline = (dir / "view.png").string();
    EXPECT_TRUE(compareWithBaseline(patched, baseline, (dir / "out").string(), 0.97));
    EXPECT_FALSE(compareWithBaseline(patched, baseline, (dir / "out").string(), 0.97, 0.9));
}

TEST_F(ImageCompareTest, MissingBaselineFailsAndSaysHowToCreateIt) {
    const fs::path dir = scratchDir("missing");
    const auto result = compareWithBaseline(texturedImage(), (dir / "none.png").string(),
                                            (dir / "out").string(), 0.97);
    EXPECT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("LASERGRASP_UPDATE_BASELINES=1"),
              std::string::npos)
        << result.message();
    EXPECT_FALSE(fs::exists(dir / "none.png"));
    EXPECT_TRUE(fs::exists(dir / "out" / "none.actual.png"));
}

TEST_F(ImageCompareTest, UpdateModeWritesTheBaseline) {
    const fs::path dir = scratchDir("update");
    setenv("LASERGRASP_UPDATE_BASELINES", "1", 1);
    const cv::Mat image = texturedImage();
    EXPECT_TRUE(
        compareWithBaseline(image, (dir / "new.png").string(), (dir / "out").string(), 0.97));
    unsetenv("LASERGRASP_UPDATE_BASELINES");
    const cv::Mat written = cv::imread((dir / "new.png").string());
    ASSERT_FALSE(written.empty());
    EXPECT_EQ(meanAbsoluteDifference(image, written), 0.0);
}

}  // namespace
}  // namespace lasergrasp::test
