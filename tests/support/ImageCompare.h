#pragma once

#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace lasergrasp::test {

/// Mean structural similarity of two images of the same size (Wang et al. 2004: Gaussian
/// window 11x11, sigma 1.5, K1 = 0.01, K2 = 0.03, L = 255), computed on grey. 1 means
/// identical. Colour (BGR, BGRA) and grey 8-bit images are accepted; throws
/// std::invalid_argument for empty images, other types, or different sizes.
double ssim(const cv::Mat& a, const cv::Mat& b);

/// The SSIM of the worst square tile of two images and where it is.
struct TileSsim {
    double ssim = 1.0;
    cv::Rect tile;
};

/// The lowest mean SSIM over tiles of `tile` x `tile` pixels (edge tiles may be smaller): catches
/// a change confined to a small region (a missing label, a blank panel) that the mean over a
/// whole window barely notices. Same inputs and errors as ssim().
TileSsim worstTileSsim(const cv::Mat& a, const cv::Mat& b, int tile);

/// Mean absolute difference over every pixel and channel, in 8-bit levels (0..255). Same
/// inputs and errors as ssim(); both images must have the same number of channels.
double meanAbsoluteDifference(const cv::Mat& a, const cv::Mat& b);

/// A visual difference image: |a - b| per channel, amplified 4x so that small changes show.
cv::Mat diffImage(const cv::Mat& a, const cv::Mat& b);

/// Tile size of compareWithBaseline()'s local check.
inline constexpr int kBaselineTile = 80;

/// Compares `actual` against the PNG at `baselinePath` and passes when the SSIM is at least
/// `minSsim` and the worst kBaselineTile tile's SSIM at least `minTileSsim` (0 turns the local
/// check off). Fails when the baseline is missing or of another size. On failure writes
/// `<outDir>/<baseline name>.actual.png` and `.diff.png` and names them in the message; on
/// success removes them. The message gives the figures either way.
/// With the environment variable LASERGRASP_UPDATE_BASELINES=1 it writes `actual` as the new
/// baseline instead and passes.
::testing::AssertionResult compareWithBaseline(const cv::Mat& actual,
                                               const std::string& baselinePath,
                                               const std::string& outDir, double minSsim,
                                               double minTileSsim = 0.0);

}  // namespace lasergrasp::test
