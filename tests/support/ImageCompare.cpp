#include "support/ImageCompare.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lasergrasp::test {

namespace {

void checkPair(const cv::Mat& a, const cv::Mat& b) {
    if (a.empty() || b.empty()) throw std::invalid_argument("image compare: an image is empty");
    if (a.depth() != CV_8U || b.depth() != CV_8U) {
        throw std::invalid_argument("image compare: only 8-bit images are supported");
    }
    if (a.size() != b.size()) {
        std::ostringstream out;
        out << "image compare: sizes differ (" << a.cols << "x" << a.rows << " vs " << b.cols << "x"
            << b.rows << ")";
        throw std::invalid_argument(out.str());
    }
}

cv::Mat toGreyFloat(const cv::Mat& image) {
    cv::Mat grey;
    switch (image.channels()) {
        case 1:
            grey = image;
            break;
        case 3:
            cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
            break;
        case 4:
            cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
            break;
        default:
            throw std::invalid_argument("image compare: expected 1, 3 or 4 channels");
    }
    cv::Mat out;
    grey.convertTo(out, CV_64F);
    return out;
}

cv::Mat gaussian(const cv::Mat& image) {
    cv::Mat out;
    cv::GaussianBlur(image, out, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REPLICATE);
    return out;
}

/// Three channels without alpha, so that actual and baseline compare whatever PNG flavour
/// either was saved as.
cv::Mat toBgr(const cv::Mat& image) {
    if (image.channels() == 3) return image;
    cv::Mat out;
    cv::cvtColor(image, out, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
    return out;
}

std::string join(const std::string& dir, const std::string& name) {
    return (std::filesystem::path(dir) / name).string();
}

/// Per-pixel SSIM of the grey images. The Wang et al. formula is written out because OpenCV has
/// no SSIM function (and VTK 9.1's image comparison has none either).
cv::Mat ssimMap(const cv::Mat& a, const cv::Mat& b) {
    checkPair(a, b);
    constexpr double c1 = (0.01 * 255) * (0.01 * 255);
    constexpr double c2 = (0.03 * 255) * (0.03 * 255);
    const cv::Mat x = toGreyFloat(a);
    const cv::Mat y = toGreyFloat(b);
    const cv::Mat muX = gaussian(x);
    const cv::Mat muY = gaussian(y);
    const cv::Mat muXX = muX.mul(muX);
    const cv::Mat muYY = muY.mul(muY);
    const cv::Mat muXY = muX.mul(muY);
    const cv::Mat sigmaXX = gaussian(x.mul(x)) - muXX;
    const cv::Mat sigmaYY = gaussian(y.mul(y)) - muYY;
    const cv::Mat sigmaXY = gaussian(x.mul(y)) - muXY;
    const cv::Mat numerator = (2 * muXY + c1).mul(2 * sigmaXY + c2);
    const cv::Mat denominator = (muXX + muYY + c1).mul(sigmaXX + sigmaYY + c2);
    cv::Mat map;
    cv::divide(numerator, denominator, map);
    return map;
}

}  // namespace

double ssim(const cv::Mat& a, const cv::Mat& b) {
    return cv::mean(ssimMap(a, b))[0];
}

TileSsim worstTileSsim(const cv::Mat& a, const cv::Mat& b, int tile) {
    if (tile <= 0) throw std::invalid_argument("image compare: the tile size must be positive");
    const cv::Mat map = ssimMap(a, b);
    TileSsim worst;
    for (int y = 0; y < map.rows; y += tile) {
        for (int x = 0; x < map.cols; x += tile) {
            const cv::Rect rect(x, y, std::min(tile, map.cols - x), std::min(tile, map.rows - y));
            const double value = cv::mean(map(rect))[0];
            if (value < worst.ssim || worst.tile.empty()) worst = {value, rect};
        }
    }
    return worst;
}

double meanAbsoluteDifference(const cv::Mat& a, const cv::Mat& b) {
    checkPair(a, b);
    if (a.channels() != b.channels()) {
        throw std::invalid_argument("image compare: channel counts differ");
    }
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    const cv::Scalar perChannel = cv::mean(diff);
    double sum = 0;
    for (int c = 0; c < a.channels(); ++c) sum += perChannel[c];
    return sum / a.channels();
}

cv::Mat diffImage(const cv::Mat& a, const cv::Mat& b) {
    checkPair(a, b);
    cv::Mat diff;
    cv::absdiff(toBgr(a), toBgr(b), diff);
    diff.convertTo(diff, CV_8U, 4.0);  // saturates
    return diff;
}

::testing::AssertionResult compareWithBaseline(const cv::Mat& actualImage,
                                               const std::string& baselinePath,
                                               const std::string& outDir, double minSsim,
                                               double minTileSsim) {
    if (actualImage.empty()) return ::testing::AssertionFailure() << "the actual image is empty";
    const cv::Mat actual = toBgr(actualImage);
    const char* update = std::getenv("LASERGRASP_UPDATE_BASELINES");
    if (update != nullptr && std::string(update) == "1") {
        std::filesystem::create_directories(std::filesystem::path(baselinePath).parent_path());
        if (!cv::imwrite(baselinePath, actual)) {
            return ::testing::AssertionFailure() << "could not write the baseline " << baselinePath;
        }
        return ::testing::AssertionSuccess() << "baseline written: " << baselinePath;
    }

    const std::string stem = std::filesystem::path(baselinePath).stem().string();
    const std::string actualPath = join(outDir, stem + ".actual.png");
    const std::string diffPath = join(outDir, stem + ".diff.png");
    auto saveActual = [&] {
        std::filesystem::create_directories(outDir);
        cv::imwrite(actualPath, actual);
    };

    if (!std::filesystem::exists(baselinePath)) {
        saveActual();
        return ::testing::AssertionFailure()
               << "baseline missing: " << baselinePath << " (actual image: " << actualPath
               << "). Check the actual image, then create the baseline by running the test with "
                  "the environment variable LASERGRASP_UPDATE_BASELINES=1";
    }
    const cv::Mat baseline = cv::imread(baselinePath, cv::IMREAD_COLOR);
    if (baseline.empty()) {
        saveActual();
        return ::testing::AssertionFailure()
               << "baseline unreadable: " << baselinePath << " is not an image";
    }
    if (baseline.size() != actual.size()) {
        saveActual();
        return ::testing::AssertionFailure()
               << "size differs from the baseline " << baselinePath << ": " << actual.cols << "x"
               << actual.rows << " vs " << baseline.cols << "x" << baseline.rows
               << " (actual image: " << actualPath << ")";
    }

    const double score = ssim(actual, baseline);
    const TileSsim worst = worstTileSsim(actual, baseline, kBaselineTile);
    const double mad = meanAbsoluteDifference(actual, baseline);
    std::ostringstream figures;
    figures << "SSIM " << score << " (minimum " << minSsim << "), worst " << kBaselineTile
            << " px tile " << worst.ssim << " at x " << worst.tile.x << " y " << worst.tile.y
            << " (minimum " << minTileSsim << "), mean abs. difference " << mad << " levels";
    if (score >= minSsim && worst.ssim >= minTileSsim) {
        // Images of an earlier failure would otherwise pass for this run's.
        std::filesystem::remove(actualPath);
        std::filesystem::remove(diffPath);
        return ::testing::AssertionSuccess() << figures.str();
    }
    saveActual();
    cv::imwrite(diffPath, diffImage(actual, baseline));
    return ::testing::AssertionFailure() << "differs from " << baselinePath << ": " << figures.str()
                                         << "; actual: " << actualPath << ", diff: " << diffPath;
}

}  // namespace lasergrasp::test
