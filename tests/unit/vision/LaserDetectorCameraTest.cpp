// The laser detector on cameras that do not clip all channels of the dot, and with the colour
// set to "auto".
#include <algorithm>
#include <cmath>

#include <optional>

#include <gtest/gtest.h>

#include "vision/LaserDetector.h"

using namespace lasergrasp::core;

namespace {

/// Adds a dot whose core clips the laser's channel and lifts the other channels to
/// `otherCore` levels (on a 110 grey), with `halo` levels of the laser's colour around it.
void addDot(cv::Mat& image, int laserChannel, double otherCore, const cv::Point2f& centre,
            double halo = 120.0) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            const double core = std::exp(-0.5 * d2 / (1.4 * 1.4));
            const double ring = std::exp(-0.5 * d2 / (4.0 * 4.0));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) {
                const double lift = k == laserChannel
                                        ? 400.0 * core + halo * ring
                                        : (otherCore - 110.0) * core + halo / 12.0 * ring;
                p[k] = cv::saturate_cast<uchar>(p[k] + lift);
            }
        }
    }
}

/// A grey surface (the same sensor noise in every call) with a dot whose core clips only the
/// laser's channel: the other channels of the core reach `otherCore` levels (a camera with
/// chroma subsampling, a shrunk image), and a halo of the laser's colour around it.
cv::Mat tintedDot(int laserChannel, double otherCore, const cv::Point2f& centre) {
    cv::Mat image(240, 320, CV_8UC3, cv::Scalar::all(110));
    cv::RNG rng(4);
    cv::Mat noise(image.size(), CV_8UC3);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 4);
    image += noise;
    addDot(image, laserChannel, otherCore, centre);
    return image;
}

LaserDetectorSettings settingsFor(const std::string& colour, int tint) {
    ParameterSet params;
    params.set(param::vision_laser_color, colour);
    params.set(param::vision_laser_core_tint, tint);
    return LaserDetectorSettings::fromParameters(params);
}

/// The same settings with no core scored as a tinted one.
LaserDetectorSettings withoutTintedCores(LaserDetectorSettings s) {
    s.tintedCoreTint = s.coreTint;
    s.tintedMinCoreLevel = 255;
    return s;
}

double errorOf(const LaserResult& r, const cv::Point2f& truth) {
    return r.laser ? cv::norm(r.laser->centre() - truth) : 1e9;
}

}  // namespace

TEST(LaserDetectorCamera, ACoreClippedInTheLaserChannelOnlyNeedsTheCoreTint) {
    const cv::Point2f at(160.3f, 120.6f);
    const cv::Mat image = tintedDot(2, 215.0, at);
    const cv::Vec3b core = image.at<cv::Vec3b>(120, 160);
    ASSERT_GE(core[2], 250);
    ASSERT_LT(core[1], 235) << "the core's other channels must not clip";

    LaserDetector whiteOnly(withoutTintedCores(settingsFor("red", 0)));
    const LaserResult missed = whiteOnly.detect(image);
    EXPECT_FALSE(missed.laser.has_value()) << missed.status;

    LaserDetector tinted(settingsFor("red", 40));
    const LaserResult found = tinted.detect(image);
    EXPECT_LT(errorOf(found, at), 1.0) << found.status;
    EXPECT_EQ(found.channel, 2);
}

TEST(LaserDetectorCamera, ACoreFarFromWhiteIsScoredAsATintedCore) {
    // A green dot whose core is green-white only: red and blue reach 150 (a coloured surface, a
    // camera that clips green only), far below what core_tint allows.
    const cv::Point2f at(160.3f, 120.6f);
    const cv::Mat image = tintedDot(1, 150.0, at);
    LaserDetector tinted(settingsFor("green", 40));
    const LaserResult found = tinted.detect(image);
    EXPECT_LT(errorOf(found, at), 1.0) << found.status;
    ASSERT_FALSE(tinted.lastCandidates().empty());
    EXPECT_EQ(tinted.lastCandidates().front().kind(), LaserCoreKind::Tinted);

    LaserDetector whiteOnly(withoutTintedCores(settingsFor("green", 40)));
    const LaserResult missed = whiteOnly.detect(image);
    EXPECT_FALSE(missed.laser.has_value()) << missed.status;
}

TEST(LaserDetectorCamera, AutoColourFindsRedAndGreenDotsAndSaysWhichLightsThem) {
    const cv::Point2f at(100.4f, 140.2f);
    const cv::Mat red = tintedDot(2, 215.0, at);
    const cv::Mat green = tintedDot(1, 215.0, at);

    LaserDetector automatic(settingsFor("auto", 40));
    const LaserResult r = automatic.detect(red);
    EXPECT_LT(errorOf(r, at), 1.0) << r.status;
    EXPECT_EQ(r.channel, 2);
    automatic.reset();
    const LaserResult g = automatic.detect(green);
    EXPECT_LT(errorOf(g, at), 1.0) << g.status;
    EXPECT_EQ(g.channel, 1);

    LaserDetector redOnly(settingsFor("red", 40));
    const LaserResult none = redOnly.detect(green);
    EXPECT_FALSE(none.laser.has_value()) << "a green dot has no red halo: " << none.status;
}

namespace {

/// A grey table with fresh sensor noise per `seed`.
cv::Mat greyTable(int seed) {
    cv::Mat image(240, 320, CV_8UC3, cv::Scalar::all(110));
    cv::Mat noise(image.size(), CV_8UC3);
    cv::RNG(seed).fill(noise, cv::RNG::UNIFORM, 0, 5);
    return image + noise;
}

/// Adds a round Gaussian blob of light (sigma 2.5 px), `bgr` levels at its centre.
void addBlob(cv::Mat& image, const cv::Point2f& centre, const cv::Vec3d& bgr) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            const double w = std::exp(-0.5 * d2 / (2.5 * 2.5));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(p[k] + w * bgr[k]);
        }
    }
}

/// The detection on the second of two frames with `blob` added at `at` and `secondAt`, after
/// the grey table was learnt; `clippedAt`: a pixel whose red is clipped in both frames.
LaserResult afterLearning(const cv::Vec3d& blob, const cv::Point2f& at,
                          std::optional<cv::Point2f> secondAt = std::nullopt,
                          std::optional<cv::Point> clippedAt = std::nullopt) {
    LaserDetector detector(settingsFor("red", 40));
    for (int i = 0; i < 8; ++i) detector.detect(greyTable(10 + i));
    cv::Mat first = greyTable(98), second = greyTable(99);
    addBlob(first, at, blob);
    addBlob(second, secondAt.value_or(at), blob);
    if (clippedAt) first.at<cv::Vec3b>(*clippedAt)[2] = second.at<cv::Vec3b>(*clippedAt)[2] = 255;
    detector.detect(first);
    return detector.detect(second);
}

}  // namespace

TEST(LaserDetectorCamera, APinkHighlightOnARedSurfaceIsNoRedDot) {
    // White light on a red surface: red clips, green and blue rise alike, and the falloff
    // around it gains in every channel, with no red halo of its own.
    cv::Mat image(240, 320, CV_8UC3, cv::Scalar(45, 50, 185));
    cv::Mat noise(image.size(), CV_8UC3);
    cv::RNG(7).fill(noise, cv::RNG::UNIFORM, 0, 4);
    image += noise;
    const cv::Point2f at(150.4f, 110.3f);
    addBlob(image, at, {40.0, 40.0, 40.0});
    for (int y = 100; y < 121; ++y) {
        for (int x = 140; x < 161; ++x) {
            const double d2 = (x - at.x) * (x - at.x) + (y - at.y) * (y - at.y);
            const double core = 110.0 * std::exp(-0.5 * d2 / (1.4 * 1.4));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(p[k] + core);
        }
    }
    const cv::Vec3b centre = image.at<cv::Vec3b>(110, 150);
    ASSERT_GE(centre[2], 250);
    ASSERT_LT(centre[1] + 40, 245) << "pink, not white even with core_tint";

    LaserDetector detector(settingsFor("red", 40));
    const LaserResult r = detector.detect(image);
    EXPECT_FALSE(r.laser.has_value()) << r.status;
    ASSERT_FALSE(detector.lastCandidates().empty()) << "the highlight is examined";
    EXPECT_EQ(detector.lastCandidates().front().kind(), LaserCoreKind::Tinted);
}

TEST(LaserDetectorCamera, AddedLightInEveryChannelIsFlickerNotADot) {
    const cv::Point2f at(200.2f, 120.7f);
    // A small patch of a flickering lamp: the same light in every channel, no core.
    const LaserResult grey = afterLearning({45.0, 45.0, 45.0}, at);
    EXPECT_FALSE(grey.laser.has_value()) << grey.status;
    EXPECT_NE(grey.status.find("not red"), std::string::npos) << grey.status;
    // The same light, red: a dot without a core the single frame could see.
    const LaserResult red = afterLearning({8.0, 8.0, 120.0}, at);
    EXPECT_LT(errorOf(red, at), 2.0) << red.status;
    // Pink (a camera's colour processing): a dot only where it clipped its own channel.
    const LaserResult pink = afterLearning({45.0, 30.0, 60.0}, at);
    EXPECT_FALSE(pink.laser.has_value()) << pink.status;
    const LaserResult clippedPink = afterLearning({80.0, 80.0, 145.0}, at);
    EXPECT_LT(errorOf(clippedPink, at), 2.0) << clippedPink.status;
    // A small clipped core a pixel beside the centroid of its light counts as clipped there.
    const LaserResult besideCore = afterLearning({45.0, 30.0, 60.0}, at, std::nullopt,
                                                 cv::Point(int(at.x) + 1, int(at.y) + 1));
    EXPECT_LT(errorOf(besideCore, at), 2.0) << besideCore.status;
}

TEST(LaserDetectorCamera, AddedLightThatJumpsFromFrameToFrameIsNoise) {
    const cv::Point2f at(200.2f, 120.7f), elsewhere(80.4f, 60.2f);
    const LaserResult jumped = afterLearning({8.0, 8.0, 120.0}, elsewhere, at);
    EXPECT_FALSE(jumped.laser.has_value()) << jumped.status;
    EXPECT_NE(jumped.status.find("not here in the last frame"), std::string::npos) << jumped.status;
}

TEST(LaserDetectorCamera, ADotThereSinceTheSceneWasLearntOutranksAWeakerNewSpot) {
    // The dot is on the table from the first frame, so the learnt scene holds its light and it
    // adds none to it; a weaker dot-like spot that appears later adds all of its own.
    const cv::Point2f dot(100.3f, 120.6f), spot(220.2f, 80.4f);
    LaserDetector detector(settingsFor("red", 40));
    for (int i = 0; i < 6; ++i) {
        const LaserResult r = detector.detect(tintedDot(2, 250.0, dot));
        ASSERT_LT(errorOf(r, dot), 1.5) << "frame " << i << ": " << r.status;
    }
    for (int i = 0; i < 3; ++i) {
        cv::Mat frame = tintedDot(2, 250.0, dot);
        addDot(frame, 2, 250.0, spot, 50.0);
        const LaserResult r = detector.detect(frame);
        EXPECT_LT(errorOf(r, dot), 1.5) << "frame " << i << ": " << r.status;
        const auto& candidates = detector.lastCandidates();
        const auto atSpot = std::find_if(candidates.begin(), candidates.end(), [&](const auto& c) {
            return cv::norm(c.centre - spot) < 2.0;
        });
        ASSERT_NE(atSpot, candidates.end());
        EXPECT_TRUE(atSpot->rejection.empty() &&
                    atSpot->confidence >= detector.settings().minConfidence)
            << "the spot passes too (confidence " << atSpot->confidence << "): only the rank "
            << "decides";
    }
}
