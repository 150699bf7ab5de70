#include "vision/LaserSpotFeatures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

namespace {

constexpr int kPatchRadius = 8;  // px: the rings out to the background ring
constexpr int kPatchSide = 2 * kPatchRadius + 1;
constexpr int kRings = 6;                 // profile rings 0..5 px
constexpr double kBackgroundInner = 6.5;  // px: background ring, beyond every dot's halo
constexpr double kBackgroundOuter = 8.5;  // px: ... and within the patch's inscribed disc
constexpr double kClipRadius = 2.5;       // px: where a clipped core is looked for
constexpr double kShapeRadius = 4.5;      // px: window of the shape moments
constexpr double kAreaRadius = 6.5;       // px: window of the half-contrast area
constexpr float kClipped = 250.0f;        // levels: a channel this high has clipped
constexpr double kAddedCap = 300.0;       // levels: added light beyond this says no more
constexpr int kAddedRadius = 2;           // px: where a spot's added light is read
constexpr int kTopHatAperture = 11;       // px: spots narrower than this are seeds
constexpr int kPeakAperture = 5;          // px: a seed is the maximum of its 5 x 5 window
constexpr double kSeedSpacing = 3.0;      // px: nearer seeds are one spot (a clipped core)

/// The distance of each patch pixel from the patch centre.
const cv::Mat& patchDistances() {
    static const cv::Mat d = [] {
        cv::Mat m(kPatchSide, kPatchSide, CV_32F);
        for (int y = 0; y < kPatchSide; ++y) {
            for (int x = 0; x < kPatchSide; ++x) {
                m.at<float>(y, x) = float(std::hypot(x - kPatchRadius, y - kPatchRadius));
            }
        }
        return m;
    }();
    return d;
}

/// The channel order of the features for a pointer colour: the laser's channel, then the
/// other two (B before G before R).
std::array<int, 3> channelOrder(LaserColor color) {
    const int l = laserChannel(color);
    std::array<int, 3> order{l, 0, 0};
    int next = 1;
    for (int c = 0; c < 3; ++c) {
        if (c != l) order[next++] = c;
    }
    return order;
}

/// The median and the interquartile range of `v` (sorts it; the background ring is small).
std::pair<float, float> medianAndSpread(std::vector<float>& v) {
    if (v.empty()) return {0.0f, 0.0f};
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return {v[n / 2], v[3 * n / 4] - v[n / 4]};
}

/// The smaller over the larger eigenvalue of the second moments of `weight` around the patch
/// centre within kShapeRadius: 1 for a round spot, near 0 for a line (an edge, a streak).
float roundnessOf(const cv::Mat& weight) {
    const cv::Mat& dist = patchDistances();
    double w = 0.0, xx = 0.0, yy = 0.0, xy = 0.0;
    for (int y = 0; y < kPatchSide; ++y) {
        for (int x = 0; x < kPatchSide; ++x) {
            const double v = weight.at<float>(y, x);
            if (v <= 0.0 || dist.at<float>(y, x) > kShapeRadius) continue;
            const double dx = x - kPatchRadius, dy = y - kPatchRadius;
            w += v;
            xx += v * dx * dx;
            yy += v * dy * dy;
            xy += v * dx * dy;
        }
    }
    if (w <= 0.0) return 0.0f;
    const double trace = (xx + yy) / w, det = (xx * yy - xy * xy) / (w * w);
    const double root = std::sqrt(std::max(0.0, trace * trace / 4.0 - det));
    const double large = trace / 2.0 + root, small = trace / 2.0 - root;
    return large > 1e-9 ? float(std::max(0.0, small) / large) : 0.0f;
}

}  // namespace

const std::array<const char*, kLaserSpotFeatureCount>& laserSpotFeatureNames() {
    static const std::array<const char*, kLaserSpotFeatureCount> names{
        "background_l",  "background_a", "background_b",  "spread_l",    "spread_a",
        "spread_b",      "ring0_l",      "ring0_a",       "ring0_b",     "ring1_l",
        "ring1_a",       "ring1_b",      "ring2_l",       "ring2_a",     "ring2_b",
        "ring3_l",       "ring3_a",      "ring3_b",       "ring4_l",     "ring4_a",
        "ring4_b",       "ring5_l",      "ring5_a",       "ring5_b",     "centre_l",
        "centre_a",      "centre_b",     "clipped_l",     "clipped_all", "half_area",
        "roundness",     "top_hat",      "top_hat_ratio", "added_known", "added_peak",
        "added_l_share", "halo_excess"};
    return names;
}

LaserSpotFinder::LaserSpotFinder(SeedLimits limits)
    : limits_(limits),
      // Square and line apertures: separable, so the openings cost the same at any size.
      aperture_(cv::getStructuringElement(cv::MORPH_RECT, {kTopHatAperture, kTopHatAperture})),
      rowAperture_(cv::getStructuringElement(cv::MORPH_RECT, {kTopHatAperture, 1})),
      columnAperture_(cv::getStructuringElement(cv::MORPH_RECT, {1, kTopHatAperture})) {}

std::vector<LaserSpot> LaserSpotFinder::spots(const cv::Mat& bgr) {
    requireBgrImage(bgr, "laser spots");
    // B + G + R in 16 bits (the sum of three 8-bit levels would saturate in 8).
    bgr.convertTo(wide_, CV_16UC3);
    cv::transform(wide_, sum_, cv::Matx13f(1.0f, 1.0f, 1.0f));
    cv::morphologyEx(sum_, topHat_, cv::MORPH_TOPHAT, aperture_);
    // A spot is brighter than its surroundings along both a row and a column; an edge or a
    // cable is not along its own direction, so the smaller of the two top-hats keeps spots.
    cv::morphologyEx(sum_, rowTopHat_, cv::MORPH_TOPHAT, rowAperture_);
    cv::morphologyEx(sum_, compact_, cv::MORPH_TOPHAT, columnAperture_);
    cv::min(rowTopHat_, compact_, compact_);
    std::vector<LaserSpot> out;
    for (const cv::Point& p : strongestPeaks()) out.push_back(spotAt(cv::Point2f(p)));
    return out;
}

std::vector<cv::Point> LaserSpotFinder::strongestPeaks() {
    cv::dilate(compact_, dilated_, cv::Mat::ones(kPeakAperture, kPeakAperture, CV_8U));
    cv::compare(compact_, dilated_, peaks_, cv::CMP_GE);
    cv::compare(compact_, limits_.contrast, strong_, cv::CMP_GE);
    cv::bitwise_and(peaks_, strong_, peaks_);
    cv::findNonZero(peaks_, points_);
    // Only the strongest peaks can be kept (a few per spot: a clipped core is a plateau).
    const auto higher = [&](const cv::Point& a, const cv::Point& b) {
        return compact_.at<std::uint16_t>(a) > compact_.at<std::uint16_t>(b);
    };
    const std::size_t examined = std::min(points_.size(), std::size_t(4 * limits_.limit));
    std::partial_sort(points_.begin(), points_.begin() + std::ptrdiff_t(examined), points_.end(),
                      higher);
    points_.resize(examined);
    std::vector<cv::Point> seeds;
    for (const cv::Point& p : points_) {
        if (int(seeds.size()) >= limits_.limit) break;
        const bool near = std::any_of(seeds.begin(), seeds.end(), [&](const cv::Point& s) {
            return cv::norm(cv::Point2f(s - p)) < kSeedSpacing;
        });
        if (!near) seeds.push_back(p);
    }
    return seeds;
}

LaserSpot LaserSpotFinder::spotAt(const cv::Point2f& centre) const {
    LaserSpot spot;
    const cv::Point seed(cvRound(centre.x), cvRound(centre.y));
    const cv::Rect inside(0, 0, topHat_.cols, topHat_.rows);
    double w = 0.0, x = 0.0, y = 0.0;
    for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
            const cv::Point q = seed + cv::Point(dx, dy);
            if (!inside.contains(q)) continue;
            const double v = topHat_.at<std::uint16_t>(q);
            w += v;
            x += v * q.x;
            y += v * q.y;
        }
    }
    spot.centre = w > 0.0 ? cv::Point2f(float(x / w), float(y / w)) : centre;
    spot.topHat = inside.contains(seed) ? float(topHat_.at<std::uint16_t>(seed)) : 0.0f;
    return spot;
}

/// What a spot's patch shows, per B, G, R channel and for the channels together: everything
/// the features take, before they are ordered by the pointer's colour.
struct LaserSpotFinder::PatchStats {
    std::array<float, 3> background{}, spread{}, centre{};
    std::array<std::array<float, kRings>, 3> ring{};  ///< ring means minus the background
    std::array<float, 3> clipped{};                   ///< share within kClipRadius
    float clippedAll = 0.0f, halfArea = 0.0f, roundness = 0.0f;
};

LaserSpotFinder::PatchStats LaserSpotFinder::patchStats(const cv::Mat& bgr,
                                                        const cv::Point2f& centre) const {
    cv::getRectSubPix(bgr, {kPatchSide, kPatchSide}, centre, patch_, CV_32F);
    const cv::Mat& dist = patchDistances();
    PatchStats st;
    std::array<std::array<double, kRings>, 3> ringSum{};
    std::array<int, kRings> ringCount{};
    std::array<std::vector<float>, 3>& outer = outerRing_;
    for (auto& v : outer) v.clear();
    int clipAll = 0, clipCount = 0;
    std::array<int, 3> clip{};
    for (int y = 0; y < kPatchSide; ++y) {
        for (int x = 0; x < kPatchSide; ++x) {
            const cv::Vec3f v = patch_.at<cv::Vec3f>(y, x);
            const float d = dist.at<float>(y, x);
            if (d > kBackgroundInner && d <= kBackgroundOuter) {
                for (int c = 0; c < 3; ++c) outer[c].push_back(v[c]);
            }
            if (const int k = int(std::lround(d)); k < kRings) {
                ++ringCount[k];
                for (int c = 0; c < 3; ++c) ringSum[c][k] += v[c];
            }
            if (d <= kClipRadius) {
                ++clipCount;
                for (int c = 0; c < 3; ++c) clip[c] += v[c] >= kClipped ? 1 : 0;
                clipAll += std::min({v[0], v[1], v[2]}) >= kClipped ? 1 : 0;
            }
        }
    }
    for (int c = 0; c < 3; ++c) {
        std::tie(st.background[c], st.spread[c]) = medianAndSpread(outer[c]);
        for (int k = 0; k < kRings; ++k) {
            st.ring[c][k] = float(ringSum[c][k] / ringCount[k]) - st.background[c];
        }
        st.centre[c] = patch_.at<cv::Vec3f>(kPatchRadius, kPatchRadius)[c];
        st.clipped[c] = float(clip[c]) / float(clipCount);
    }
    st.clippedAll = float(clipAll) / float(clipCount);
    // Shape: the spot's light above the background, summed over the channels.
    const float backgroundSum = st.background[0] + st.background[1] + st.background[2];
    cv::transform(patch_, contrast_, cv::Matx13f(1.0f, 1.0f, 1.0f));
    contrast_ -= backgroundSum;
    const float centreContrast = contrast_.at<float>(kPatchRadius, kPatchRadius);
    int area = 0;
    for (int y = 0; y < kPatchSide && centreContrast > 0.0f; ++y) {
        for (int x = 0; x < kPatchSide; ++x) {
            area += dist.at<float>(y, x) <= kAreaRadius &&
                            contrast_.at<float>(y, x) >= 0.5f * centreContrast
                        ? 1
                        : 0;
        }
    }
    st.halfArea = float(area);
    st.roundness = roundnessOf(contrast_);
    return st;
}

std::vector<LaserSpotFeatures> LaserSpotFinder::measure(const cv::Mat& bgr, const LaserSpot& spot,
                                                        const std::vector<LaserColor>& colors,
                                                        const AddedLight* added) const {
    const PatchStats st = patchStats(bgr, spot.centre);
    const float backgroundSum = st.background[0] + st.background[1] + st.background[2];
    const bool learnt = added && added->ready();
    const bool known = learnt && added->knownNear(spot.centre, kAddedRadius);
    const float peak =
        known ? float(std::min(added->peakNear(spot.centre, kAddedRadius), kAddedCap)) : 0.0f;
    std::vector<LaserSpotFeatures> out;
    for (const LaserColor color : colors) {
        const std::array<int, 3> order = channelOrder(color);
        LaserSpotFeatures f{};
        for (int i = 0; i < 3; ++i) {
            const int c = order[i];
            f[i] = st.background[c];
            f[3 + i] = st.spread[c];
            for (int k = 0; k < kRings; ++k) f[6 + 3 * k + i] = st.ring[c][k];
            f[24 + i] = st.centre[c];
        }
        f[27] = st.clipped[order[0]];
        f[28] = st.clippedAll;
        f[29] = st.halfArea;
        f[30] = st.roundness;
        f[31] = spot.topHat;
        f[32] = spot.topHat / (backgroundSum + 30.0f);
        f[33] = known ? 1.0f : 0.0f;
        f[34] = peak;
        if (known) {
            const cv::Vec3f colour = added->addedColourNear(spot.centre, 3, order[0]);
            const float total = colour[0] + colour[1] + colour[2];
            f[35] = total > 0.0f ? colour[order[0]] / total : 0.0f;
        }
        // The halo: how much more the laser's channel rises 2-3 px out than the others do.
        float excess = 0.0f;
        for (int k = 2; k <= 3; ++k) {
            excess += st.ring[order[0]][k] - std::max(st.ring[order[1]][k], st.ring[order[2]][k]);
        }
        f[36] = excess / 2.0f;
        out.push_back(f);
    }
    return out;
}

}  // namespace lasergrasp::core
