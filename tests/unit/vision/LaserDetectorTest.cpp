#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/LaserPointer.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "support/TestData.h"
#include "vision/LaserDetector.h"

using namespace lasergrasp::core;

namespace {

constexpr double kHitRadiusPx = 4.0;  // a detection this close to the true dot is correct

/// A 640 x 480 surface of one BGR colour with the camera's noise (sigma 2 levels, fixed seed).
cv::Mat surface(const cv::Scalar& bgr, int seed = 1) {
    cv::Mat image(480, 640, CV_8UC3, bgr);
    cv::Mat noise(image.size(), CV_16SC3);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::Mat out;
    image.convertTo(out, CV_16SC3);
    out += noise;
    out.convertTo(image, CV_8UC3);
    return image;
}

/// Wood-like texture: beige with dark stripes and blotches of a few pixels, like the demo table.
cv::Mat texturedSurface() {
    cv::Mat image = surface(cv::Scalar(165, 190, 215), 2);
    cv::RNG rng(3);
    for (int i = 0; i < 400; ++i) {
        const cv::Point a(rng.uniform(0, 640), rng.uniform(0, 480));
        const cv::Point b = a + cv::Point(rng.uniform(10, 60), rng.uniform(-2, 3));
        const int shade = rng.uniform(-40, 15);
        cv::line(image, a, b, cv::Scalar(165 + shade, 190 + shade, 215 + shade), 1 + i % 2);
    }
    return image;
}

/// Adds a white, desaturated Gaussian blob (a glossy highlight: no coloured halo) clipped at
/// `peak` times full scale at its centre.
void addHighlight(cv::Mat& image, const cv::Point2f& centre, double sigma, double peak) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            if (d2 > 25 * sigma * sigma) continue;
            const double add = 255.0 * peak * std::exp(-0.5 * d2 / (sigma * sigma));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(p[k] + add);
        }
    }
}

/// A red laser spot drawn independently of the simulation: a clipped white Gaussian core and a
/// wide red Gaussian halo, as a real pointer looks through a camera.
void addGaussianSpot(cv::Mat& image, const cv::Point2f& centre, double coreSigma,
                     double haloSigma) {
    for (int y = 0; y < image.rows; ++y) {
        for (int x = 0; x < image.cols; ++x) {
            const double d2 = (x - centre.x) * (x - centre.x) + (y - centre.y) * (y - centre.y);
            const double core = 400.0 * std::exp(-0.5 * d2 / (coreSigma * coreSigma));
            const double halo = std::exp(-0.5 * d2 / (haloSigma * haloSigma));
            cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
            p[0] = cv::saturate_cast<uchar>(p[0] + core + 15 * halo);
            p[1] = cv::saturate_cast<uchar>(p[1] + core + 20 * halo);
            p[2] = cv::saturate_cast<uchar>(p[2] + core + 200 * halo);
        }
    }
}

cv::Point2f centreOf(const Detection& d) {
    return d.centre();
}

struct Background {
    std::string name;
    cv::Mat image;
};

std::vector<Background> backgrounds() {
    return {{"grey", surface(cv::Scalar(128, 128, 128))},
            {"dark", surface(cv::Scalar(50, 50, 55))},
            {"beige table", surface(cv::Scalar(170, 195, 220))},
            {"textured", texturedSurface()},
            {"red", surface(cv::Scalar(45, 40, 200))}};
}

/// Recall and precision of the detector over simulated frames.
struct SimScore {
    int visible = 0, detections = 0, correct = 0, falseWhileOff = 0, frames = 0;
    double recall() const { return visible ? double(correct) / visible : 0.0; }
    double precision() const { return detections ? double(correct) / detections : 1.0; }
};

void count(SimScore& s, const SimulatedFrame& frame, const LaserResult& result) {
    const LaserTruth& truth = frame.truth.laser;
    ++s.frames;
    if (truth.visible) ++s.visible;
    if (!result.laser) return;
    ++s.detections;
    if (truth.visible && cv::norm(centreOf(*result.laser) - truth.pixel) <= kHitRadiusPx) {
        ++s.correct;
    }
    if (!truth.on) ++s.falseWhileOff;
}

SimScore runScript(ParameterSet params, int frames) {
    SimulatedSource source(demoScene(), params, false);
    LaserDetector detector(params);
    SimScore s;
    for (int i = 0; i < frames; ++i) {
        const auto frame = source.grabWithTruth();
        count(s, *frame, detector.detect(frame->frame.color));
    }
    return s;
}

}  // namespace

// ---------------------------------------------------------------- synthetic spots

TEST(LaserDetector, FindsSimulatedDotsOfEverySizeAndBrightnessOnEveryBackground) {
    const std::vector<cv::Point2f> centres = {{200.3f, 150.7f}, {421.6f, 310.2f}};
    for (const Background& bg : backgrounds()) {
        // The demo scene's dots have core radii of 1.5-2.2 px (0.5-1.2 m away).
        for (const double radius : {1.5, 1.9, 2.2}) {
            for (const double power : {1.0, 1.5, 2.0}) {
                // Brighter large dots bloom past the default largest core (see
                // FindsABloomingDotWhenTheLargestCoreIsRaised).
                if (radius > 2.0 && power > 1.0) continue;
                for (const cv::Point2f& at : centres) {
                    cv::Mat image = bg.image.clone();
                    LaserPointer::drawDot(image, at, radius, power);
                    LaserDetector detector;
                    const LaserResult r = detector.detect(image);
                    SCOPED_TRACE(bg.name + ", core radius " + std::to_string(radius) + ", power " +
                                 std::to_string(power) + ": " + r.status);
                    ASSERT_TRUE(r.laser.has_value());
                    EXPECT_LT(cv::norm(centreOf(*r.laser) - at), 1.0);
                    EXPECT_TRUE(r.laser->isLaser());
                    EXPECT_FALSE(r.laser->kind.has_value());
                    EXPECT_EQ(r.laser->source, "laser-classic");
                    EXPECT_GE(r.laser->score, 0.5f);
                    EXPECT_LE(r.laser->score, 1.0f);
                    EXPECT_LE(r.laser->box.width, 8.0f);  // a small box around the dot
                    EXPECT_NE(r.status.find("laser at"), std::string::npos);
                }
            }
        }
    }
}

TEST(LaserDetector, FindsGaussianSpotsNotDrawnByTheSimulation) {
    for (const Background& bg : backgrounds()) {
        for (const auto& [core, halo] : {std::pair{0.8, 3.0}, std::pair{1.1, 4.0}}) {
            cv::Mat image = bg.image.clone();
            const cv::Point2f at(333.4f, 222.8f);
            addGaussianSpot(image, at, core, halo);
            LaserDetector detector;
            const LaserResult r = detector.detect(image);
            SCOPED_TRACE(bg.name + ", core sigma " + std::to_string(core) + ": " + r.status);
            ASSERT_TRUE(r.laser.has_value());
            EXPECT_LT(cv::norm(centreOf(*r.laser) - at), 1.0);
        }
    }
}

TEST(LaserDetector, FindsABloomingDotWhenTheLargestCoreIsRaised) {
    // A 2.5 times brighter pointer at close range: the clipped core spreads to ~3.4 px.
    cv::Mat image = surface(cv::Scalar(128, 128, 128));
    const cv::Point2f at(300.4f, 220.6f);
    LaserPointer::drawDot(image, at, 3.0, 2.5);
    const LaserResult standard = LaserDetector().detect(image);
    EXPECT_FALSE(standard.laser.has_value());
    EXPECT_NE(standard.status.find("too large"), std::string::npos) << standard.status;
    LaserDetectorSettings large = LaserDetectorSettings::fromParameters(ParameterSet());
    large.maxCoreRadiusPx = 4.0;
    const LaserResult r = LaserDetector(large).detect(image);
    ASSERT_TRUE(r.laser.has_value()) << r.status;
    EXPECT_LT(cv::norm(centreOf(*r.laser) - at), 1.0);
}

TEST(LaserDetector, IgnoresGlossyHighlightsOnGreyAndOnRed) {
    const std::vector<Background> surfaces = {{"grey", surface(cv::Scalar(128, 128, 128))},
                                              {"red", surface(cv::Scalar(45, 40, 200))},
                                              {"beige table", surface(cv::Scalar(170, 195, 220))}};
    for (const Background& bg : surfaces) {
        for (const double sigma : {2.5, 3.5, 5.0}) {
            for (const double peak : {0.8, 1.5}) {
                cv::Mat image = bg.image.clone();
                addHighlight(image, {300.5f, 200.5f}, sigma, peak);
                LaserDetector detector;
                const LaserResult r = detector.detect(image);
                SCOPED_TRACE(bg.name + ", sigma " + std::to_string(sigma) + ", peak " +
                             std::to_string(peak) + ": " + r.status);
                EXPECT_FALSE(r.laser.has_value());
                EXPECT_NE(r.status.find("no laser"), std::string::npos);
                // The narrower ones pass the top-hat, are looked at, and turned down; the
                // widest are not even bright spots at the dot's scale.
                if (sigma < 4.0) {
                    EXPECT_GE(r.candidates, 1);
                }
            }
        }
    }
}

TEST(LaserDetector, FindsTheDotOnBrightSteel) {
    // On brushed steel the halo lifts the near-white surround: the core stands out by little
    // and its half-contrast edge lies in the halo (the fork and spoon misses of eval-detection).
    for (const int level : {215, 225, 235}) {
        for (const double radius : {1.6, 1.9, 2.2}) {
            cv::Mat image = surface(cv::Scalar(level, level, level - 4));
            const cv::Point2f at(320.4f, 240.7f);
            LaserPointer::drawDot(image, at, radius, 1.0);
            const LaserResult r = LaserDetector().detect(image);
            SCOPED_TRACE("steel " + std::to_string(level) + ", core radius " +
                         std::to_string(radius) + ": " + r.status);
            ASSERT_TRUE(r.laser.has_value());
            EXPECT_LT(cv::norm(centreOf(*r.laser) - at), 1.5);
        }
    }
}

TEST(LaserDetector, IgnoresHighlightsOnBrightSteel) {
    for (const int level : {215, 235}) {
        for (const double sigma : {1.5, 2.5, 3.5}) {
            cv::Mat image = surface(cv::Scalar(level, level, level - 4));
            addHighlight(image, {300.5f, 200.5f}, sigma, 0.5);
            const LaserResult r = LaserDetector().detect(image);
            EXPECT_FALSE(r.laser.has_value())
                << "steel " << level << ", sigma " << sigma << ": " << r.status;
        }
    }
}

TEST(LaserDetector, IgnoresRedObjectsWithoutADot) {
    for (const Background& bg : backgrounds()) {
        if (bg.name == "red") continue;
        cv::Mat image = bg.image.clone();
        // A red ball, a small red knob (the size of a halo) and a red bar, shaded like the toy.
        cv::circle(image, {200, 200}, 25, cv::Scalar(40, 35, 210), cv::FILLED);
        cv::circle(image, {200, 200}, 12, cv::Scalar(60, 60, 255), cv::FILLED);
        cv::circle(image, {400, 150}, 5, cv::Scalar(50, 50, 235), cv::FILLED);
        cv::rectangle(image, {300, 300}, {330, 380}, cv::Scalar(30, 30, 180), cv::FILLED);
        LaserDetector detector;
        const LaserResult r = detector.detect(image);
        EXPECT_FALSE(r.laser.has_value()) << bg.name << ": " << r.status;
    }
}

TEST(LaserDetector, PrefersTheDotOverAHighlightBesideIt) {
    cv::Mat image = surface(cv::Scalar(128, 128, 128));
    addHighlight(image, {250.f, 240.f}, 4.0, 1.5);
    LaserPointer::drawDot(image, {400.2f, 240.6f}, 1.6, 1.0);
    LaserDetector detector;
    const LaserResult r = detector.detect(image);
    ASSERT_TRUE(r.laser.has_value()) << r.status;
    EXPECT_LT(cv::norm(centreOf(*r.laser) - cv::Point2f(400.2f, 240.6f)), 1.0);
    EXPECT_GE(r.candidates, 2);
}

TEST(LaserDetector, RejectsWhiteDotsWithoutHaloAndSaysWhyNothingWasFound) {
    LaserDetector detector;
    const LaserResult black = detector.detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)));
    EXPECT_FALSE(black.laser.has_value());
    EXPECT_EQ(black.status, "no laser: no bright spot");
    EXPECT_EQ(black.candidates, 0);

    // A white dot of the laser's size but without the red halo: a tiny glint.
    cv::Mat glint = surface(cv::Scalar(128, 128, 128));
    cv::circle(glint, {320, 240}, 2, cv::Scalar::all(255), cv::FILLED);
    const LaserResult r = detector.detect(glint);
    EXPECT_FALSE(r.laser.has_value());
    EXPECT_NE(r.status.find("no red halo"), std::string::npos) << r.status;
}

TEST(LaserDetector, AHighlightOnAnOrangeIsNoGreenDot) {
    // On an orange surface red is clipped already: a white highlight's falloff makes the ring
    // greener than the surface beyond, as a green halo would, but it raises blue just as much.
    // A green dot's halo raises green alone.
    LaserDetectorSettings green = LaserDetectorSettings::fromParameters(ParameterSet());
    green.color = LaserColor::Green;
    green.prior.enabled = false;
    cv::Mat highlight = surface(cv::Scalar(40, 140, 250));
    addHighlight(highlight, {320.0f, 240.0f}, 1.6, 1.2);
    const LaserResult r = LaserDetector(green).detect(highlight);
    EXPECT_FALSE(r.laser.has_value()) << r.status;

    cv::Mat dot = surface(cv::Scalar(40, 140, 250));
    for (int y = 200; y < 280; ++y) {
        for (int x = 280; x < 360; ++x) {
            const double d2 = (x - 320.0) * (x - 320.0) + (y - 240.0) * (y - 240.0);
            cv::Vec3b& p = dot.at<cv::Vec3b>(y, x);
            const double core = 400.0 * std::exp(-0.5 * d2 / (1.1 * 1.1));
            const double halo = 110.0 * std::exp(-0.5 * d2 / (4.0 * 4.0));
            p[0] = cv::saturate_cast<uchar>(p[0] + core + 0.1 * halo);
            p[1] = cv::saturate_cast<uchar>(p[1] + core + halo);
            p[2] = cv::saturate_cast<uchar>(p[2] + core + 0.1 * halo);
        }
    }
    const LaserResult found = LaserDetector(green).detect(dot);
    ASSERT_TRUE(found.laser.has_value()) << found.status;
    EXPECT_LT(cv::norm(centreOf(*found.laser) - cv::Point2f(320.0f, 240.0f)), 1.0);
}

TEST(LaserDetector, BadImagesAreClearErrorsOrNothingFound) {
    LaserDetector detector;
    EXPECT_THROW(detector.detect(cv::Mat()), std::invalid_argument);
    try {
        detector.detect(cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
        FAIL() << "a grey image must be refused";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("CV_8UC3"), std::string::npos) << e.what();
    }
    // Degenerate but valid images: no crash, no dot.
    EXPECT_FALSE(detector.detect(cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(255))).laser);
    EXPECT_FALSE(detector.detect(cv::Mat(3, 5, CV_8UC3, cv::Scalar(0, 0, 255))).laser);
    EXPECT_FALSE(detector.detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(255))).laser);
}

TEST(LaserDetector, FindsADotAtTheImageBorder) {
    cv::Mat image = surface(cv::Scalar(128, 128, 128));
    LaserPointer::drawDot(image, {1.4f, 300.3f}, 1.6, 1.0);
    LaserDetector detector;
    const LaserResult r = detector.detect(image);
    ASSERT_TRUE(r.laser.has_value()) << r.status;
    EXPECT_LT(cv::norm(centreOf(*r.laser) - cv::Point2f(1.4f, 300.3f)), 1.5);
}

TEST(LaserDetector, TemporalPriorNeverPreventsReacquisitionAfterAJump) {
    const cv::Mat bg = surface(cv::Scalar(128, 128, 128));
    LaserDetector detector;
    cv::Mat first = bg.clone();
    LaserPointer::drawDot(first, {100.5f, 100.5f}, 1.6, 1.0);
    ASSERT_TRUE(detector.detect(first).laser.has_value());
    // The pointer jumps across the image, next to a highlight near the old place.
    cv::Mat jumped = bg.clone();
    addHighlight(jumped, {104.f, 102.f}, 2.5, 1.2);
    LaserPointer::drawDot(jumped, {500.5f, 380.5f}, 1.6, 1.0);
    const LaserResult r = detector.detect(jumped);
    ASSERT_TRUE(r.laser.has_value()) << r.status;
    EXPECT_LT(cv::norm(centreOf(*r.laser) - cv::Point2f(500.5f, 380.5f)), 1.0);
    // Switched off: the highlight at the old place does not inherit the dot.
    cv::Mat off = bg.clone();
    addHighlight(off, {502.f, 381.f}, 2.5, 1.2);
    EXPECT_FALSE(detector.detect(off).laser.has_value());
    detector.reset();
    EXPECT_TRUE(detector.lastCandidates().empty());
}

TEST(LaserDetector, ReadsItsParametersFromTheTable) {
    ParameterSet p;
    p.set(param::vision_laser_color, std::string("green"));
    p.set(param::vision_laser_max_core_radius_px, 5.0);
    p.set(param::vision_laser_min_confidence, 0.9);
    p.set(param::vision_laser_prior_enabled, false);
    const LaserDetectorSettings s = LaserDetectorSettings::fromParameters(p);
    EXPECT_EQ(s.color, LaserColor::Green);
    EXPECT_DOUBLE_EQ(s.maxCoreRadiusPx, 5.0);
    EXPECT_DOUBLE_EQ(s.minConfidence, 0.9);
    EXPECT_FALSE(s.prior.enabled);
    EXPECT_EQ(laserChannel(LaserColor::Green), 1);
    EXPECT_EQ(laserColorName(LaserColor::Red), "red");
    // A confidence threshold above every candidate turns a found dot into none.
    cv::Mat image = surface(cv::Scalar(128, 128, 128));
    LaserPointer::drawDot(image, {300.f, 200.f}, 1.6, 1.0);
    ParameterSet strict;
    strict.set(param::vision_laser_min_confidence, 1.0);
    EXPECT_TRUE(LaserDetector(ParameterSet()).detect(image).laser.has_value());
    EXPECT_FALSE(LaserDetector(strict).detect(image).laser.has_value());
}

// ---------------------------------------------------------------- the real green laser photo

TEST(LaserDetector, FindsTheRealGreenSpotWithTheColourSetToGreenOnly) {
    LASERGRASP_REQUIRE_SHARED_DATA("laser/green-spot.png");
    const std::string path = lasergrasp::test::sharedDataPath("laser/green-spot.png");
    const cv::Mat photo = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(photo.empty()) << path;
    // Where the spot is: the clipped white core (all channels high) of the close-up photo.
    cv::Mat channels[3], white;
    cv::split(photo, channels);
    cv::min(channels[0], channels[1], white);
    cv::min(white, channels[2], white);
    const cv::Moments core = cv::moments(white >= 240, true);
    ASSERT_GT(core.m00, 100.0);
    const cv::Point2f spot(float(core.m10 / core.m00), float(core.m01 / core.m00));
    const double coreRadius = std::sqrt(core.m00 / CV_PI);

    // The photo is a close-up: its core is ~15 px in radius, not the 1.5-3 px of the app's
    // camera, so the size parameters are set to it.
    LaserDetectorSettings green = LaserDetectorSettings::fromParameters(ParameterSet());
    green.color = LaserColor::Green;
    green.maxCoreRadiusPx = 16.0;
    green.windowScalePx = 16.0;
    LaserDetector detector(green);
    const LaserResult r = detector.detect(photo);
    ASSERT_TRUE(r.laser.has_value()) << r.status;
    EXPECT_LT(cv::norm(centreOf(*r.laser) - spot), 0.5 * coreRadius) << r.status;

    LaserDetectorSettings red = green;
    red.color = LaserColor::Red;
    EXPECT_FALSE(LaserDetector(red).detect(photo).laser.has_value())
        << "a green spot has no red halo";
}

// ---------------------------------------------------------------- the simulated world

TEST(LaserDetectorOnSimulation, RecallAndPrecisionAlongTheScriptedPath) {
    const SimScore s = runScript(ParameterSet(), 200);
    RecordProperty("visible", s.visible);
    RecordProperty("detections", s.detections);
    RecordProperty("correct", s.correct);
    std::printf(
        "scripted path, 200 frames: %d visible, %d detections, %d correct: recall %.4f, "
        "precision %.4f\n",
        s.visible, s.detections, s.correct, s.recall(), s.precision());
    ASSERT_GT(s.visible, 150);
    EXPECT_GE(s.recall(), 0.99);
    EXPECT_GE(s.precision(), 0.99);
}

TEST(LaserDetectorOnSimulation, NoDetectionsWithTheLaserSwitchedOff) {
    ParameterSet p;
    p.set(param::sim_laser_enabled, false);
    const SimScore s = runScript(p, 100);
    std::printf("laser off, 100 frames: %d detections\n", s.detections);
    EXPECT_EQ(s.visible, 0);
    EXPECT_EQ(s.detections, 0);
}

TEST(LaserDetectorOnSimulation, FindsTheDotOnGlossyAndRedObjects) {
    ParameterSet params;
    SimulatedSource source(demoScene(), params, false);
    const auto first = source.grabWithTruth();
    ASSERT_TRUE(first);
    LaserDetector detector(params);
    std::map<std::string, SimScore> byObject;
    constexpr int kFramesPerObject = 12;
    for (const ObjectTruth& object : first->truth.objects) {
        const cv::Point2f aim(object.box.x + object.box.width / 2.0f,
                              object.box.y + object.box.height / 2.0f);
        ASSERT_TRUE(source.aimLaserAt(aim));
        detector.reset();
        for (int i = 0; i < kFramesPerObject; ++i) {
            const auto frame = source.grabWithTruth();
            count(byObject[object.name], *frame, detector.detect(frame->frame.color));
        }
    }
    SimScore all;
    for (const auto& [name, s] : byObject) {
        std::printf("laser aimed at the %s: recall %d/%d, precision %d/%d\n", name.c_str(),
                    s.correct, s.visible, s.correct, s.detections);
        RecordProperty("recall_" + name, std::to_string(s.recall()));
        all.visible += s.visible;
        all.detections += s.detections;
        all.correct += s.correct;
    }
    // The hard cases of the issue: the metal spoon and fork, the glossy mouse, the red toy.
    for (const char* name : {"spoon", "fork", "mouse", "toy"}) {
        ASSERT_TRUE(byObject.count(name)) << name;
        EXPECT_GE(byObject[name].recall(), 0.9) << name;
    }
    EXPECT_GE(all.recall(), 0.9);
    EXPECT_GE(all.precision(), 0.98);
}

// ---------------------------------------------------------------- across frames (AddedLight)

namespace {

/// Correct detections of a dot aimed at `pixel` of the demo scene over `frames` frames, after
/// `learnFrames` frames with the laser off.
int hitsOnTheDemoScene(const cv::Point2f& pixel, int learnFrames, int frames,
                       const ParameterSet& params) {
    ParameterSet off = params;
    off.set(param::sim_laser_enabled, false);
    SimulatedSource source(demoScene(), off, false);
    LaserDetector detector(params);
    for (int i = 0; i < learnFrames; ++i) detector.detect(source.grab()->color);
    source.setParameters(params);
    EXPECT_TRUE(source.aimLaserAt(pixel));
    int hits = 0;
    for (int i = 0; i < frames; ++i) {
        const auto frame = source.grabWithTruth();
        const LaserResult r = detector.detect(frame->frame.color);
        hits += r.laser && cv::norm(centreOf(*r.laser) - frame->truth.laser.pixel) <= kHitRadiusPx;
    }
    return hits;
}

}  // namespace

TEST(LaserDetectorOnSimulation, FindsTheDotBesideTheOrangesHighlightOnceTheSceneIsLearnt) {
    // The demo orange's highlight: a dot on its flank merges with it (eval-detection seed 6).
    const cv::Point2f flank(356.0f, 155.5f);
    ParameterSet singleFrame;
    singleFrame.set(param::vision_laser_change_enabled, false);
    const int alone = hitsOnTheDemoScene(flank, 8, 15, singleFrame);
    const int learnt = hitsOnTheDemoScene(flank, 8, 15, ParameterSet());
    std::printf("dot beside the orange's highlight: %d/15 from single frames, %d/15 learnt\n",
                alone, learnt);
    EXPECT_LE(alone, 10);
    // The first frame is missed by design (a dot only the added light shows must be seen in two
    // frames); on the orange, where red has little room to rise, one more may show too little
    // red in its added light.
    EXPECT_GE(learnt, 13);
}

TEST(LaserDetector, PrefersTheDotAddingLightOverALookalikeSeenFromTheFirstFrame) {
    // A red-and-white sticker that looks like the dot in every frame: the single-frame cues take
    // it, and the temporal prior favours it when the real dot appears. The real dot is the one
    // that adds light to the learnt scene.
    const auto sticker = [](int seed) {
        cv::Mat image = surface(cv::Scalar(128, 128, 128), seed);
        addGaussianSpot(image, {200.3f, 150.6f}, 1.2, 3.5);
        return image;
    };
    LaserDetector detector;
    for (int i = 0; i < 8; ++i) {
        const LaserResult r = detector.detect(sticker(1 + i));
        ASSERT_TRUE(r.laser.has_value()) << "frame " << i << ": " << r.status;
    }
    cv::Mat frame = sticker(20);
    const cv::Point2f at(420.4f, 300.7f);
    LaserPointer::drawDot(frame, at, 1.8, 1.0);
    const LaserResult r = detector.detect(frame);
    ASSERT_TRUE(r.laser.has_value()) << r.status;
    EXPECT_LT(cv::norm(centreOf(*r.laser) - at), 1.0) << r.status;
    const auto& candidates = detector.lastCandidates();
    const auto onSticker = std::find_if(candidates.begin(), candidates.end(), [](const auto& c) {
        return cv::norm(c.centre - cv::Point2f(200.3f, 150.6f)) < 1.0;
    });
    ASSERT_NE(onSticker, candidates.end());
    EXPECT_TRUE(onSticker->nearPrior) << "the prior alone would have kept the sticker";
    EXPECT_LT(onSticker->addedAtCentre, 40.0);
}

TEST(LaserDetector, FollowsAMovingDotOverALearntTexturedTable) {
    LaserDetector detector;
    for (int i = 0; i < 6; ++i) EXPECT_FALSE(detector.detect(texturedSurface()).laser);
    for (int i = 0; i < 20; ++i) {
        cv::Mat frame = texturedSurface();
        const cv::Point2f at(100.3f + 20.0f * i, 200.6f + 3.0f * i);
        LaserPointer::drawDot(frame, at, 1.8, 1.0);
        const LaserResult r = detector.detect(frame);
        ASSERT_TRUE(r.laser.has_value()) << "frame " << i << ": " << r.status;
        EXPECT_LT(cv::norm(centreOf(*r.laser) - at), 1.0) << "frame " << i;
    }
}
