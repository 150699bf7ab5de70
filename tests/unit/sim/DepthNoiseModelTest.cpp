#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/DepthNoiseModel.h"

using namespace lasergrasp::core;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

/// Only the axial noise: no quantisation, no edges, no dropout.
SensorNoiseSettings axialOnly() {
    SensorNoiseSettings s = SensorNoiseSettings::fromParameters(ParameterSet());
    s.quantizationMm = 0.0;
    s.edgeInvalidPx = 0;
    s.obliqueDropout = 0.0;
    return s;
}

/// Standard deviation of (noisy - ideal) over the valid pixels, and their count.
double measuredSigma(const cv::Mat& noisy, float ideal, int* valid = nullptr) {
    cv::Mat diff = noisy - ideal;
    const cv::Mat mask = noisy == noisy;  // not NaN
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff, mean, stddev, mask);
    if (valid) *valid = cv::countNonZero(mask);
    return stddev[0];
}

}  // namespace

TEST(DepthNoiseModel, SigmaFollowsTheStatedQuadraticModel) {
    const DepthNoiseModel model{SensorNoiseSettings::fromParameters(ParameterSet())};
    EXPECT_NEAR(model.sigmaAt(0.5), 1.1975e-3, 1e-9);  // 0.93 + 1.07 * 0.25 mm
    EXPECT_NEAR(model.sigmaAt(1.0), 2.0e-3, 1e-9);
}

TEST(DepthNoiseModel, MeasuredNoiseOnAFlatWallMatchesSigmaAtHalfAndOneMetre) {
    const DepthNoiseModel model{axialOnly()};
    for (float z : {0.5f, 1.0f}) {
        const cv::Mat wall(480, 640, CV_32FC1, cv::Scalar(z));
        cv::RNG rng(42);
        const cv::Mat noisy = model.applyDepth(wall, cv::Mat(), rng);
        int valid = 0;
        const double sigma = measuredSigma(noisy, z, &valid);
        EXPECT_EQ(valid, 640 * 480);
        EXPECT_NEAR(sigma, model.sigmaAt(z), 0.1 * model.sigmaAt(z)) << "at " << z << " m";
        EXPECT_NEAR(cv::mean(noisy)[0], z, 1e-4) << "unbiased at " << z << " m";
    }
}

TEST(DepthNoiseModel, QuantisationGivesWholeSteps) {
    SensorNoiseSettings settings = axialOnly();
    settings.quantizationMm = 5.0;
    const DepthNoiseModel model{settings};
    const cv::Mat wall(120, 160, CV_32FC1, cv::Scalar(1.2345f));
    cv::RNG rng(7);
    const cv::Mat noisy = model.applyDepth(wall, cv::Mat(), rng);
    for (int y = 0; y < noisy.rows; ++y) {
        for (int x = 0; x < noisy.cols; ++x) {
            const double steps = noisy.at<float>(y, x) / 0.005;
            ASSERT_NEAR(steps, std::round(steps), 1e-3) << x << "," << y;
        }
    }
    // sigma(1.23 m) = 2.56 mm: the values spread over a few 5 mm steps around the truth.
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(noisy, &lo, &hi);
    EXPECT_GE(hi - lo, 0.0099);
    EXPECT_LE(hi - lo, 0.0301);
}

TEST(DepthNoiseModel, InvalidatesTheFarSideOfDepthEdges) {
    SensorNoiseSettings settings = axialOnly();
    settings.sigmaZ0Mm = 0.0;
    settings.sigmaZ2Mm = 0.0;
    settings.edgeInvalidPx = 2;
    const DepthNoiseModel model{settings};
    // Near object on the left (0.6 m), table far behind on the right (0.9 m), and a gentle
    // 1 cm step further right that is no edge.
    cv::Mat ideal(10, 40, CV_32FC1, cv::Scalar(0.9f));
    ideal(cv::Rect(0, 0, 20, 10)).setTo(0.6f);
    ideal(cv::Rect(30, 0, 10, 10)).setTo(0.91f);
    cv::RNG rng(1);
    const cv::Mat out = model.applyDepth(ideal, cv::Mat(), rng);
    for (int y = 0; y < 10; ++y) {
        EXPECT_FLOAT_EQ(out.at<float>(y, 19), 0.6f) << "near side stays";
        EXPECT_TRUE(std::isnan(out.at<float>(y, 20))) << "far side, first pixel";
        EXPECT_TRUE(std::isnan(out.at<float>(y, 21))) << "far side, second pixel";
        EXPECT_FLOAT_EQ(out.at<float>(y, 22), 0.9f);
        EXPECT_FLOAT_EQ(out.at<float>(y, 30), 0.91f) << "a 1 cm step is below the threshold";
    }
}

TEST(DepthNoiseModel, DepthOutsideTheWorkingRangeIsInvalid) {
    SensorNoiseSettings settings = axialOnly();
    settings.depthNoise = false;
    const DepthNoiseModel model{settings};
    cv::Mat ideal(1, 4, CV_32FC1);
    ideal.at<float>(0, 0) = 0.3f;  // nearer than 0.45 m
    ideal.at<float>(0, 1) = 1.0f;
    ideal.at<float>(0, 2) = 4.0f;  // farther than 3.5 m
    ideal.at<float>(0, 3) = kNan;
    cv::RNG rng(1);
    const cv::Mat out = model.applyDepth(ideal, cv::Mat(), rng);
    EXPECT_TRUE(std::isnan(out.at<float>(0, 0)));
    EXPECT_FLOAT_EQ(out.at<float>(0, 1), 1.0f) << "noise off: the ideal depth";
    EXPECT_TRUE(std::isnan(out.at<float>(0, 2)));
    EXPECT_TRUE(std::isnan(out.at<float>(0, 3)));
}

TEST(DepthNoiseModel, GrazingSurfacesDropOutHeadOnOnesDoNot) {
    const DepthNoiseModel model{
        SensorNoiseSettings::fromParameters(ParameterSet())};  // dropout 0.3 from 75 degrees
    const cv::Mat wall(200, 200, CV_32FC1, cv::Scalar(0.8f));
    cv::RNG rng(3);
    const cv::Mat headOn =
        model.applyDepth(wall, cv::Mat(wall.size(), CV_32FC1, cv::Scalar(1.0f)), rng);
    EXPECT_EQ(cv::countNonZero(headOn == headOn), 200 * 200);
    const float cos = 0.05f;  // 87 degrees
    const cv::Mat grazing =
        model.applyDepth(wall, cv::Mat(wall.size(), CV_32FC1, cv::Scalar(cos)), rng);
    const double expected = 0.3 * (1.0 - cos / std::cos(75.0 * CV_PI / 180.0));
    const double dropped = 1.0 - cv::countNonZero(grazing == grazing) / 40000.0;
    EXPECT_NEAR(dropped, expected, 0.02);
}

TEST(DepthNoiseModel, SameRngStateGivesIdenticalImagesOtherStatesDiffer) {
    const DepthNoiseModel model{SensorNoiseSettings::fromParameters(ParameterSet())};
    cv::Mat ideal(120, 160, CV_32FC1, cv::Scalar(0.7f));
    ideal(cv::Rect(40, 40, 50, 50)).setTo(0.55f);
    const cv::Mat cos(ideal.size(), CV_32FC1, cv::Scalar(0.2f));
    cv::RNG a(99), b(99), c(100);
    const cv::Mat da = model.applyDepth(ideal, cos, a);
    const cv::Mat db = model.applyDepth(ideal, cos, b);
    const cv::Mat dc = model.applyDepth(ideal, cos, c);
    EXPECT_EQ(std::memcmp(da.data, db.data, da.total() * da.elemSize()), 0);
    EXPECT_NE(std::memcmp(da.data, dc.data, da.total() * da.elemSize()), 0);
    cv::Mat ca(120, 160, CV_8UC3, cv::Scalar(100, 120, 140)), cb = ca.clone();
    model.applyColor(ca, a);
    model.applyColor(cb, b);
    EXPECT_EQ(cv::norm(ca, cb, cv::NORM_INF), 0.0);
}

TEST(DepthNoiseModel, ColourNoiseHasTheConfiguredSigma) {
    SensorNoiseSettings settings = SensorNoiseSettings::fromParameters(ParameterSet());
    settings.colorSigma = 4.0;
    const DepthNoiseModel model{settings};
    const cv::Mat clean(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
    cv::Mat noisy = clean.clone();
    cv::RNG rng(5);
    model.applyColor(noisy, rng);
    cv::Mat diff;
    cv::subtract(noisy, clean, diff, cv::noArray(), CV_32F);
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff.reshape(1), mean, stddev);
    EXPECT_NEAR(stddev[0], 4.0, 0.4);
    EXPECT_NEAR(mean[0], 0.0, 0.1);
    // Two frames get different noise.
    cv::Mat second = clean.clone();
    model.applyColor(second, rng);
    EXPECT_GT(cv::norm(noisy, second, cv::NORM_L1), 0.0);
}

TEST(DepthNoiseModel, WrongImageTypesAreRejectedWithAMessage) {
    const DepthNoiseModel model{SensorNoiseSettings::fromParameters(ParameterSet())};
    cv::RNG rng(1);
    EXPECT_THROW(model.applyDepth(cv::Mat(4, 4, CV_16UC1, cv::Scalar(800)), cv::Mat(), rng),
                 std::invalid_argument);
    EXPECT_THROW(model.applyDepth(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0.8f)),
                                  cv::Mat(3, 3, CV_32FC1, cv::Scalar(1.0f)), rng),
                 std::invalid_argument);
    cv::Mat gray(4, 4, CV_8UC1, cv::Scalar(0));
    EXPECT_THROW(model.applyColor(gray, rng), std::invalid_argument);
}
