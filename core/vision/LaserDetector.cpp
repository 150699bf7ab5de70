#include "vision/LaserDetector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "common/Paths.h"

namespace lasergrasp::core {

namespace {

constexpr int kRays = 16;
/// An 8-bit channel at or above this is clipped: the sensor's true value is unknown.
constexpr int kClipped = 250;
/// Slack of the halo test (levels): inside the ring the laser channel may be this much darker,
/// and the other channels that much darker, than one halo reach further out (sensor noise,
/// shading of the surface) before a ray counts against a halo.
constexpr double kLaserSlack = 10.0;
constexpr double kOtherSlack = 20.0;
/// Halo width for a core of half-contrast radius r: sigma = 1.5 r + 0.5 (the scattered light
/// spreads in proportion to the spot); d2 lies 1.5 sigma beyond d1.
constexpr double kHaloPerCoreRadius = 1.5;
constexpr double kHaloOffsetPx = 0.5;
constexpr double kHaloReach = 1.5;
/// The halo's light in each other channel, as a share of that in the laser's channel (a red
/// pointer's scattered light is nearly pure red).
constexpr float kHaloOtherShare = 0.1f;

/// A bright-surround candidate needs this much halo evidence (levels) and at most this share of
/// rays clipped one halo reach out (see gate()); set from the misses of eval-detection --misses.
constexpr double kBrightMinHalo = 5.0;
constexpr double kBrightMaxClippedFar = 0.35;
/// Least top-hat contrast of a seed on a bright surround (the gate then asks for half the
/// headroom).
constexpr int kBrightSeedContrast = 8;

/// A laser adds its light mostly to its own channel (about 0.8 of the unclipped halo's in the
/// simulation with an ideal camera); flicker, exposure and compression noise add to every
/// channel alike (a third each). A pink dot (a camera's colour processing, chroma subsampling)
/// holds only 0.3-0.5 in its channel: below kAddedLaserShare it is a dot only when it clipped
/// its own channel within a pixel of the centre (kAddedClearShare and up needs no clipping). Below
/// kAddedColourMinLevels of unclipped added light (a dot clipped all round) the colour is
/// unknown and not tested.
constexpr double kAddedLaserShare = 0.5;
constexpr double kAddedClearShare = 0.3;
constexpr double kAddedColourMinLevels = 60.0;

/// Added light (B + G + R levels) above this scores no higher: a dot that clipped all three
/// channels of a dark surface adds up to about 600, a faint one 50-150.
constexpr double kScoredAddedLightCap = 300.0;

/// A candidate re-centred on a halo beside a highlight is only taken when the white around it is
/// irregular (rays leave the white at different radii): an isolated round blob is a highlight.
constexpr double kMergedMaxRoundness = 0.85;

/// Value at fraction q (0..1) of sorted values, interpolated like numpy.percentile.
double quantile(std::array<double, kRays> values, double q) {
    std::sort(values.begin(), values.end());
    const double pos = q * (kRays - 1);
    const int lo = int(std::floor(pos));
    const int hi = std::min(kRays - 1, lo + 1);
    return values[lo] + (pos - lo) * (values[hi] - values[lo]);
}

/// First radius (linear interpolation between samples) where a profile falls below `level`;
/// the profile's length when it never does.
double crossing(const double* profile, int length, double level) {
    if (profile[0] < level) return 0.0;
    for (int j = 1; j < length; ++j) {
        if (profile[j] < level) {
            const double drop = std::max(1e-6, profile[j - 1] - profile[j]);
            return j - 1 + (profile[j - 1] - level) / drop;
        }
    }
    return double(length);
}

/// Bilinear sample of the three channels at (x, y); the image edge is replicated, so that a dot
/// at the border can still be measured. Written out because cv::remap allocates maps per call,
/// which cost more than the few hundred samples of a candidate.
cv::Vec3f sampleBgr(const cv::Mat& bgr, float x, float y) {
    x = std::clamp(x, 0.0f, float(bgr.cols - 1));
    y = std::clamp(y, 0.0f, float(bgr.rows - 1));
    const int x0 = int(x), y0 = int(y);
    const int x1 = std::min(x0 + 1, bgr.cols - 1);
    const int y1 = std::min(y0 + 1, bgr.rows - 1);
    const float fx = x - x0, fy = y - y0;
    const cv::Vec3b* r0 = bgr.ptr<cv::Vec3b>(y0);
    const cv::Vec3b* r1 = bgr.ptr<cv::Vec3b>(y1);
    cv::Vec3f out;
    for (int k = 0; k < 3; ++k) {
        const float top = r0[x0][k] + fx * (r0[x1][k] - r0[x0][k]);
        const float bottom = r1[x0][k] + fx * (r1[x1][k] - r1[x0][k]);
        out[k] = top + fy * (bottom - top);
    }
    return out;
}

/// Whether `channel` is clipped at a pixel within one pixel of `p` (the centre of a blob of
/// added light is its light's centroid, which can miss a small clipped core by a pixel).
bool clippedNear(const cv::Mat& bgr, const cv::Point2f& p, int channel) {
    const int cx = int(std::lround(p.x)), cy = int(std::lround(p.y));
    for (int y = std::max(0, cy - 1); y <= std::min(bgr.rows - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(bgr.cols - 1, cx + 1); ++x) {
            if (bgr.at<cv::Vec3b>(y, x)[channel] >= kClipped) return true;
        }
    }
    return false;
}

double logistic(double x) {
    return 1.0 / (1.0 + std::exp(-x));
}

/// The strongest reason a gated candidate failed, in words, or "no <colour> halo" for one that
/// passed the gates but scored low.
std::string reasonOf(const LaserCandidate& c) {
    return c.rejection.empty() ? "no " + laserColorName(c.color) + " halo" : c.rejection;
}

}  // namespace

int laserChannel(LaserColor color) {
    switch (color) {
        case LaserColor::Blue:
            return 0;
        case LaserColor::Green:
            return 1;
        case LaserColor::Red:
            break;
    }
    return 2;
}

float coreLevelOf(const cv::Vec3f& bgr, LaserColor color, int tint) {
    const int laser = laserChannel(color);
    return std::min(
        {bgr[laser], bgr[(laser + 1) % 3] + float(tint), bgr[(laser + 2) % 3] + float(tint)});
}

LaserFeatures laserFeaturesOf(const LaserCandidate& c) {
    return {c.haloMedian,
            c.haloUpper,
            c.roundness,
            c.saturatedNear,
            c.saturatedFar,
            c.addedKnown ? 1.0 : 0.0,
            c.addedKnown ? std::min(c.addedLight, kScoredAddedLightCap) : 0.0};
}

LaserColor laserColorNamed(const std::string& name) {
    return name == "green"  ? LaserColor::Green
           : name == "blue" ? LaserColor::Blue
                            : LaserColor::Red;
}

std::string laserColorName(LaserColor color) {
    switch (color) {
        case LaserColor::Blue:
            return "blue";
        case LaserColor::Green:
            return "green";
        case LaserColor::Red:
            break;
    }
    return "red";
}

LaserDetectorSettings LaserDetectorSettings::fromParameters(const ParameterSet& params) {
    LaserDetectorSettings s;
    const std::string color = params.get(param::vision_laser_color);
    s.color = laserColorNamed(color);
    s.autoColor = color == "auto";
    s.coreTint = params.get(param::vision_laser_core_tint);
    s.tintedCoreTint = params.get(param::vision_laser_tinted_core_tint);
    s.tintedMinCoreLevel = params.get(param::vision_laser_tinted_min_core_level);
    s.minCoreContrast = params.get(param::vision_laser_min_core_contrast);
    s.minCoreLevel = params.get(param::vision_laser_min_core_level);
    s.minCoreRadiusPx = params.get(param::vision_laser_min_core_radius_px);
    s.maxCoreRadiusPx = params.get(param::vision_laser_max_core_radius_px);
    s.brightSurroundLevel = params.get(param::vision_laser_bright_surround_level);
    s.brightMaxCoreRadiusPx = params.get(param::vision_laser_bright_max_core_radius_px);
    s.windowScalePx = params.get(param::vision_laser_window_scale_px);
    s.minRoundness = params.get(param::vision_laser_min_roundness);
    s.minConfidence = params.get(param::vision_laser_min_confidence);
    s.maxCandidates = params.get(param::vision_laser_max_candidates);
    s.boxHalfPx = params.get(param::vision_laser_box_half_px);
    s.prior = TemporalPrior::Settings::fromParameters(params);
    s.change = AddedLightSettings::fromParameters(params);
    s.minAddedLight = params.get(param::vision_laser_change_min_added);
    s.changeDotLight = params.get(param::vision_laser_change_dot_added);
    s.changeMaxAreaPx = params.get(param::vision_laser_change_max_area_px);
    s.weights = loadLaserWeights(resolveResourcePath(params.get(param::vision_laser_weights)));
    return s;
}

LaserDetector::LaserDetector(const ParameterSet& params)
    : LaserDetector(LaserDetectorSettings::fromParameters(params)) {}

LaserDetector::LaserDetector(const LaserDetectorSettings& settings)
    : settings_(settings), change_(settings.change), prior_(settings.prior) {
    colors_ = settings_.autoColor ? std::vector<LaserColor>{LaserColor::Red, LaserColor::Green}
                                  : std::vector<LaserColor>{settings_.color};
    const double r = std::max(0.5, settings_.windowScalePx);
    topHatAperture_ = 2 * int(std::lround(1.6 * r)) + 1;
    rayLength_ = std::max(8, int(std::ceil(5.5 * r)) + 1);
    surroundPx_ = std::max(3, int(std::lround(2.3 * r)));
    centroidPx_ = std::max(2, int(std::lround(r + 0.5)));
    rayOffsetX_.create(kRays, rayLength_, CV_32FC1);
    rayOffsetY_.create(kRays, rayLength_, CV_32FC1);
    for (int t = 0; t < kRays; ++t) {
        const double angle = 2.0 * CV_PI * t / kRays;
        for (int d = 0; d < rayLength_; ++d) {
            rayOffsetX_.at<float>(t, d) = float(d * std::cos(angle));
            rayOffsetY_.at<float>(t, d) = float(d * std::sin(angle));
        }
    }
    // The halo ring haloCentre() looks at: from just outside the largest core to about one halo
    // width beyond it.
    const double inner = 0.8 * r, outer = 2.0 * r;
    const int half = int(std::ceil(outer));
    for (int y = -half; y <= half; ++y) {
        for (int x = -half; x <= half; ++x) {
            const double d = std::hypot(x, y);
            if (d >= inner && d <= outer) annulus_.emplace_back(x, y);
        }
    }
}

std::string LaserDetector::name() const {
    return "laser-classic";
}

void LaserDetector::reset() {
    prior_.reset();
    lastAddedBlob_.reset();
    candidates_.clear();
    change_.reset();
}

cv::Point2f LaserDetector::centreOf(const cv::Mat& topHat, const cv::Point& seed) const {
    // Top-hat-weighted centroid of the upper half of the peak, in a disc (so that a bright line
    // through the core barely pulls it). The seed may sit at the rim of a flat, clipped core, so
    // the disc follows the centroid until it settles.
    const int w = centroidPx_;
    const double peak = topHat.at<uchar>(seed);
    cv::Point2f centre(seed);
    for (int pass = 0; pass < 4; ++pass) {
        const cv::Point at(int(std::lround(centre.x)), int(std::lround(centre.y)));
        double sum = 0.0, sx = 0.0, sy = 0.0;
        for (int dy = -w; dy <= w; ++dy) {
            const int y = at.y + dy;
            if (y < 0 || y >= topHat.rows) continue;
            const uchar* row = topHat.ptr<uchar>(y);
            for (int dx = -w; dx <= w; ++dx) {
                const int x = at.x + dx;
                if (x < 0 || x >= topHat.cols || dx * dx + dy * dy > w * w) continue;
                const double t = row[x];
                if (t < 0.5 * peak) continue;
                sum += t;
                sx += t * dx;
                sy += t * dy;
            }
        }
        if (!(sum > 0.0)) break;
        const cv::Point2f next(float(at.x + sx / sum), float(at.y + sy / sum));
        const bool settled = cv::norm(next - centre) < 0.5;
        centre = next;
        if (settled) break;
    }
    return centre;
}

std::optional<cv::Point2f> LaserDetector::haloCentre(const cv::Mat& bgr, const cv::Mat& white,
                                                     const cv::Point& seed,
                                                     LaserColor color) const {
    // A core that touches a highlight merges with it into one white region; the halo around
    // the core still shows where the dot is. The white pixel whose surrounding annulus is the
    // most laser-coloured is taken as the core (the highlight's own pixels see white around
    // them, pixels at its far edge see the dull surface). Summed by hand over the white pixels
    // only: they are few, and filter2D would convolve the whole window (by DFT at this size).
    const int reach = rayLength_;
    const cv::Rect roi = cv::Rect(seed.x - reach, seed.y - reach, 2 * reach + 1, 2 * reach + 1) &
                         cv::Rect(0, 0, bgr.cols, bgr.rows);
    const int laser = laserChannel(color);
    auto excessAt = [&](int x, int y) {
        const cv::Vec3b& v =
            bgr.at<cv::Vec3b>(std::clamp(y, 0, bgr.rows - 1), std::clamp(x, 0, bgr.cols - 1));
        return std::max(0, int(v[laser]) - int(std::max(v[(laser + 1) % 3], v[(laser + 2) % 3])));
    };
    auto supportAt = [&](int x, int y) {
        long support = 0;
        for (const cv::Point& o : annulus_) support += excessAt(x + o.x, y + o.y);
        return support;
    };
    long best = 0;
    cv::Point at;
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
        const uchar* row = white.ptr<uchar>(y);
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
            if (row[x] < settings_.minCoreLevel) continue;
            const long support = supportAt(x, y);
            if (support > best) {
                best = support;
                at = {x, y};
            }
        }
    }
    if (best <= 0) return std::nullopt;
    // Sub-pixel: centroid of the near-best white pixels next to the best one.
    double sum = 0.0, sx = 0.0, sy = 0.0;
    for (int y = std::max(0, at.y - 2); y <= std::min(bgr.rows - 1, at.y + 2); ++y) {
        for (int x = std::max(0, at.x - 2); x <= std::min(bgr.cols - 1, at.x + 2); ++x) {
            if (white.at<uchar>(y, x) < settings_.minCoreLevel) continue;
            const double weight = double(supportAt(x, y)) - 0.8 * double(best);
            if (weight <= 0.0) continue;
            sum += weight;
            sx += weight * x;
            sy += weight * y;
        }
    }
    return cv::Point2f(float(sx / sum), float(sy / sum));
}

LaserCandidate LaserDetector::measureAt(const cv::Mat& bgr, const cv::Point2f& centre,
                                        LaserColor color, bool merged) const {
    LaserCandidate c;
    c.centre = centre;
    c.color = color;
    c.mergedCore = merged;
    // Most seeds are off-white highlights: the core level settles them before the rays.
    const cv::Vec3f atCentre = sampleBgr(bgr, centre.x, centre.y);
    c.coreLevel = coreLevelOf(atCentre, color, settings_.coreTint);
    c.tintedCore =
        !merged && c.coreLevel < settings_.minCoreLevel &&
        coreLevelOf(atCentre, color, settings_.tintedCoreTint) >= settings_.tintedMinCoreLevel;
    if (c.coreLevel < settings_.minCoreLevel && !c.tintedCore) return c;

    const int n = rayLength_;
    const int laser = laserChannel(color);
    const int other1 = (laser + 1) % 3;
    const int other2 = (laser + 2) % 3;
    // The darkest channel, the laser's, and each other channel, per ray sample.
    std::vector<double> m(std::size_t(kRays) * n), lasr(m.size()), o1(m.size()), o2(m.size());
    const auto other = [&](std::size_t i) { return std::max(o1[i], o2[i]); };
    for (int t = 0; t < kRays; ++t) {
        const float* ox = rayOffsetX_.ptr<float>(t);
        const float* oy = rayOffsetY_.ptr<float>(t);
        for (int d = 0; d < n; ++d) {
            const cv::Vec3f v = sampleBgr(bgr, centre.x + ox[d], centre.y + oy[d]);
            const std::size_t i = std::size_t(t) * n + d;
            m[i] = std::min({v[0], v[1], v[2]});
            lasr[i] = v[laser];
            o1[i] = v[other1];
            o2[i] = v[other2];
        }
    }
    // Median profile of the darkest channel (robust to the few rays that cross an edge): the
    // core's contrast and radius.
    std::vector<double> median(n);
    for (int d = 0; d < n; ++d) {
        std::array<double, kRays> column;
        for (int t = 0; t < kRays; ++t) column[t] = m[std::size_t(t) * n + d];
        median[d] = quantile(column, 0.5);
    }
    const double surround = median[std::min(surroundPx_, n - 1)];
    c.surroundLevel = surround;
    c.coreContrast = median[0] - surround;
    const double half = 0.5 * (median[0] + surround);
    c.coreRadiusPx = crossing(median.data(), n, half);
    int round = 0;
    for (int t = 0; t < kRays; ++t) {
        const double r = crossing(&m[std::size_t(t) * n], n, half);
        if (std::abs(r - c.coreRadiusPx) <= std::max(1.0, 0.5 * c.coreRadiusPx)) ++round;
    }
    c.roundness = double(round) / kRays;

    // Halo evidence between d1, where the median halo colour peaks within one halo width outside
    // the core (right at its edge in the simulation; further out where a real camera's core
    // blooms), and d2, one halo reach further out.
    const double sigma = kHaloPerCoreRadius * c.coreRadiusPx + kHaloOffsetPx;
    const int edge = std::min(n - 3, int(std::ceil(c.coreRadiusPx + 0.5)));
    int d1 = edge;
    double peak = -1e9;
    for (int d = edge; d <= std::min(n - 3, int(std::lround(edge + sigma))); ++d) {
        std::array<double, kRays> column;
        for (int t = 0; t < kRays; ++t) {
            const std::size_t i = std::size_t(t) * n + d;
            column[t] = lasr[i] - other(i);
        }
        const double excess = quantile(column, 0.5);
        if (excess > peak) {
            peak = excess;
            d1 = d;
        }
    }
    const int d2 = std::min(n - 1, std::max(d1 + 2, int(std::lround(d1 + kHaloReach * sigma))));
    std::array<double, kRays> evidence;
    int clippedNear = 0, clippedFar = 0;
    for (int t = 0; t < kRays; ++t) {
        const std::size_t i1 = std::size_t(t) * n + d1, i2 = std::size_t(t) * n + d2;
        // The halo's light is the laser's: the ring gains more in L than in either other channel
        // (white light, a highlight's falloff, gains alike in all). Beside a highlight (merged)
        // the ring crosses the highlight's own light, so only the brightest other channel counts.
        const double gainL = lasr[i1] - lasr[i2];
        const double excess = merged
                                  ? gainL - (other(i1) - other(i2))
                                  : std::min(gainL - (o1[i1] - o1[i2]), gainL - (o2[i1] - o2[i2]));
        evidence[t] = std::min(
            {excess, lasr[i1] - lasr[i2] + kLaserSlack, other(i1) - other(i2) + kOtherSlack});
        if (lasr[i1] >= kClipped) {
            ++clippedNear;
            if (lasr[i2] >= kClipped) ++clippedFar;
        }
    }
    c.haloMedian = quantile(evidence, 0.5);
    c.haloUpper = quantile(evidence, 0.75);
    c.saturatedNear = double(clippedNear) / kRays;
    c.saturatedFar = double(clippedFar) / kRays;

    return c;
}

std::string LaserDetector::gate(const LaserCandidate& c) const {
    if (c.coreLevel < settings_.minCoreLevel && !c.tintedCore) {
        return "core not white (" + numberText(c.coreLevel, "%.1f") + " < " +
               std::to_string(settings_.minCoreLevel) + ")";
    }
    if (c.mergedCore) {
        // Its contrast and size are the highlight's. But white all round it is a highlight of its
        // own, not a core touching one (a glint on the red toy looks like a large dot).
        if (c.roundness >= kMergedMaxRoundness) return "a round highlight, no dot beside it";
        return "";
    }
    // On a bright surface (brushed steel, white) the halo's added light lifts the surround to
    // near white: the core cannot stand out by more than the headroom left, and the half-contrast
    // edge moves out into the halo. Only for a spot with a compact red halo: a highlight on a
    // red or orange surface has the laser channel clipped far out and no halo step.
    const double surround = c.surroundLevel;
    const bool bright = surround >= settings_.brightSurroundLevel &&
                        c.haloMedian >= kBrightMinHalo && c.saturatedFar <= kBrightMaxClippedFar;
    const double minContrast =
        bright ? std::min<double>(settings_.minCoreContrast, 0.5 * (255.0 - surround))
               : settings_.minCoreContrast;
    const double maxRadius = bright ? settings_.brightMaxCoreRadiusPx : settings_.maxCoreRadiusPx;
    if (c.coreContrast < minContrast) {
        return "core too faint (contrast " + numberText(c.coreContrast, "%.0f") + ")";
    }
    if (c.coreRadiusPx > maxRadius) {
        return "too large (" + numberText(c.coreRadiusPx, "%.1f") + " px)";
    }
    if (c.coreRadiusPx < settings_.minCoreRadiusPx) {
        return "too small (" + numberText(c.coreRadiusPx, "%.1f") + " px)";
    }
    if (c.roundness < settings_.minRoundness) {
        return "not round (" + numberText(c.roundness, "%.2f") + ")";
    }
    return "";
}

void LaserDetector::coreLevelImage(LaserColor color, int tint, cv::Mat& out) {
    const int laser = laserChannel(color);
    cv::min(channels_[(laser + 1) % 3], channels_[(laser + 2) % 3], out);
    if (tint > 0) cv::add(out, cv::Scalar(tint), out);  // saturates
    cv::min(out, channels_[laser], out);
}

void LaserDetector::coreLevelOfColours(int tint, cv::Mat& out) {
    coreLevelImage(colors_.front(), tint, out);
    for (std::size_t i = 1; i < colors_.size(); ++i) {
        coreLevelImage(colors_[i], tint, otherTinted_);
        cv::max(out, otherTinted_, out);
    }
}

std::vector<cv::Point> LaserDetector::seeds(const cv::Mat& bgr) {
    // A high core level (white, or white tinted towards the laser) narrower than the top-hat
    // aperture. The buffers are members: reusing them avoids fresh pages (and their faults)
    // every frame.
    cv::split(bgr, channels_);
    cv::min(channels_[0], channels_[1], white_);
    cv::min(white_, channels_[2], white_);
    coreLevelOfColours(settings_.coreTint, tinted_);
    coreLevelOfColours(std::max(settings_.coreTint, settings_.tintedCoreTint), seedLevel_);
    const cv::Mat aperture =
        cv::getStructuringElement(cv::MORPH_RECT, {topHatAperture_, topHatAperture_});
    cv::morphologyEx(white_, topHat_, cv::MORPH_TOPHAT, aperture);
    // Seeds are looser than the core gate (the seed pixel need not be the centre).
    constexpr int kSeedLevelSlack = 25;
    const int seedLevel = std::min(settings_.minCoreLevel, settings_.tintedMinCoreLevel);
    cv::threshold(seedLevel_, bright_, seedLevel - kSeedLevelSlack - 1, 255, cv::THRESH_BINARY);
    cv::threshold(topHat_, strong_, settings_.minCoreContrast - 1, 255, cv::THRESH_BINARY);
    // On a bright surround (the opening, white - top-hat) a dot stands out by less: see gate().
    cv::subtract(white_, topHat_, opening_);
    cv::threshold(opening_, brightSurround_, settings_.brightSurroundLevel - 1, 255,
                  cv::THRESH_BINARY);
    cv::threshold(topHat_, faint_, kBrightSeedContrast - 1, 255, cv::THRESH_BINARY);
    cv::bitwise_and(brightSurround_, faint_, faint_);
    cv::bitwise_or(strong_, faint_, strong_);
    cv::bitwise_and(bright_, strong_, mask_);
    std::vector<cv::Point>& points = points_;
    cv::findNonZero(mask_, points);
    const cv::Mat& topHat = topHat_;
    // Local maxima of the top-hat among those few pixels (cheaper than a dense dilation).
    const int nms = std::max(1, topHatAperture_ / 4);
    auto isPeak = [&](const cv::Point& p) {
        const uchar t = topHat.at<uchar>(p);
        for (int y = std::max(0, p.y - nms); y <= std::min(topHat.rows - 1, p.y + nms); ++y) {
            const uchar* row = topHat.ptr<uchar>(y);
            for (int x = std::max(0, p.x - nms); x <= std::min(topHat.cols - 1, p.x + nms); ++x) {
                if (row[x] > t) return false;
            }
        }
        return true;
    };
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const cv::Point& p) { return !isPeak(p); }),
                 points.end());
    std::sort(points.begin(), points.end(), [&](const cv::Point& a, const cv::Point& b) {
        return topHat.at<uchar>(a) > topHat.at<uchar>(b);
    });
    // A flat peak (a clipped core) is many equal maxima: keep one per peak.
    std::vector<cv::Point> kept;
    const int minSpacing2 = (nms + 1) * (nms + 1);
    for (const cv::Point& p : points) {
        if (int(kept.size()) >= settings_.maxCandidates) break;
        const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const cv::Point& k) {
            const cv::Point d = p - k;
            return d.dot(d) <= minSpacing2;
        });
        if (!duplicate) kept.push_back(p);
    }
    return kept;
}

LaserCandidate LaserDetector::measureBest(const cv::Mat& bgr, const cv::Point2f& centre,
                                          bool merged) const {
    std::optional<LaserCandidate> best;
    for (const LaserColor color : colors_) {
        LaserCandidate c = measureAt(bgr, centre, color, merged);
        score(c);
        const bool better =
            !best || (c.rejection.empty() && !best->rejection.empty()) ||
            (c.rejection.empty() == best->rejection.empty() && c.score > best->score);
        if (better) best = std::move(c);
    }
    return *best;
}

void LaserDetector::applyPrior(LaserCandidate& c) const {
    if (prior_.favours(c.centre)) {
        c.nearPrior = true;
        c.score += prior_.bonus();
    }
}

void LaserDetector::score(LaserCandidate& c) const {
    c.rejection = gate(c);
    if (change_.ready()) {
        c.addedLight = change_.peakNear(c.centre, centroidPx_);
        c.addedAtCentre = blurredAddedAt(c.centre);
        c.addedKnown = change_.knownNear(c.centre, centroidPx_);
        if (c.rejection.empty() && c.addedLight < settings_.minAddedLight && c.addedKnown) {
            c.rejection = "static: adds no light to the scene (" +
                          numberText(c.addedLight, "%.0f") + " levels), a highlight";
        }
    }
    // A fitted linear score (vision.laser.weights, with its provenance) rather than hand-set
    // thresholds, because the cues trade off: on a bright table the halo is faint but the core
    // is perfectly round; on a yellow banana the halo is invisible (clipped) but the clipping
    // itself is the evidence.
    c.score = laserScore(settings_.weights.of(c.kind()), laserFeaturesOf(c));
    applyPrior(c);
    c.confidence = logistic(c.score);
}

double LaserDetector::blurredAddedAt(const cv::Point2f& p) const {
    const cv::Point q(int(std::lround(p.x)), int(std::lround(p.y)));
    if (addedBlur_.empty() || !cv::Rect(0, 0, addedBlur_.cols, addedBlur_.rows).contains(q)) {
        return 0.0;
    }
    return addedBlur_.at<float>(q);
}

std::optional<LaserCandidate> LaserDetector::addedLightCandidate(const cv::Mat& bgr) {
    const std::optional<cv::Point2f> lastBlob = std::exchange(lastAddedBlob_, std::nullopt);
    if (!change_.ready()) return std::nullopt;
    double blurredPeak = 0.0;
    cv::Point at;
    cv::minMaxLoc(addedBlur_, nullptr, &blurredPeak, nullptr, &at);
    const double peak = change_.peakNear(at, 1);
    if (peak < settings_.changeDotLight) return std::nullopt;
    // Centre and extent of the blob: the pixels adding at least half the peak near it.
    const int half = rayLength_;
    const cv::Rect window = cv::Rect(at.x - half, at.y - half, 2 * half + 1, 2 * half + 1) &
                            cv::Rect(0, 0, addedBlur_.cols, addedBlur_.rows);
    const cv::Mat blob = addedBlur_(window);
    cv::Mat strong;
    cv::threshold(blob, strong, 0.5 * blurredPeak, 0.0, cv::THRESH_TOZERO);
    const cv::Moments m = cv::moments(strong);
    if (m.m00 <= 0.0) return std::nullopt;
    const cv::Point2f centre(float(window.x + m.m10 / m.m00), float(window.y + m.m01 / m.m00));
    // The colour whose channel holds the largest share of the added light.
    LaserColor color = colors_.front();
    double share = 1.0, total = 0.0;
    for (std::size_t i = 0; i < colors_.size(); ++i) {
        const int channel = laserChannel(colors_[i]);
        const cv::Vec3f added = change_.addedColourNear(centre, rayLength_, channel);
        const double sum = double(added[0]) + added[1] + added[2];
        const double s = sum > 0.0 ? added[channel] / sum : 1.0;
        if (i == 0 || s > share) {
            color = colors_[i];
            share = s;
            total = sum;
        }
    }
    LaserCandidate c = measureAt(bgr, centre, color, false);
    c.addedLight = peak;
    c.addedAtCentre = blurredAddedAt(c.centre);
    c.addedAreaPx = double(cv::countNonZero(strong));
    c.fromAddedLight = true;
    // Confidence rises with the added light: 0.73 at vision.laser.change.dot_added, 0.95 at
    // twice that. The shape gates of a single frame do not apply: the core may be merged with
    // a highlight or lie on clipped steel.
    c.score = 2.0 * (peak / settings_.changeDotLight - 1.0) + 1.0;
    // A dot stays where the hand holds it; a noise or compression peak of a webcam is
    // elsewhere in the next frame. So the blob must have been the strongest one here in the last
    // frame too (or lie at the last detection): one frame of latency for the dots only this
    // path finds.
    lastAddedBlob_ = c.centre;
    const auto near = [&](const std::optional<cv::Point2f>& p) {
        return p && cv::norm(c.centre - *p) <= settings_.prior.radiusPx;
    };
    if (c.addedAreaPx > settings_.changeMaxAreaPx) {
        c.rejection =
            "added light too large for a dot (" + numberText(c.addedAreaPx, "%.0f") + " px)";
    } else if (!near(lastBlob) && !prior_.near(c.centre)) {
        c.rejection = "added light not here in the last frame: noise or compression";
    } else if (total >= kAddedColourMinLevels &&
               (share < kAddedClearShare ||
                (share < kAddedLaserShare && !clippedNear(bgr, c.centre, laserChannel(color))))) {
        c.rejection = "added light not " + laserColorName(color) + " (" +
                      numberText(100.0 * share, "%.0f") + " % in its channel): flicker or exposure";
    }
    applyPrior(c);
    c.confidence = logistic(c.score);
    return c;
}

LaserResult LaserDetector::detect(const cv::Mat& bgr) {
    requireBgrImage(bgr, "laser detector");
    candidates_.clear();
    change_.measure(bgr);
    // A light blur so that one noisy pixel cannot outshine a dot's core.
    if (change_.ready()) cv::GaussianBlur(change_.added(), addedBlur_, {5, 5}, 1.0);
    std::vector<cv::Point2f> mergedCentres;
    for (const cv::Point& p : seeds(bgr)) {
        LaserCandidate c = measureBest(bgr, centreOf(topHat_, p), false);
        // A white region too large or too irregular for a core may be a core merged with a
        // highlight; a round one is a highlight (or a dot too large) of its own.
        const bool mayBeMerged =
            c.coreLevel >= settings_.minCoreLevel && c.roundness < kMergedMaxRoundness &&
            (c.coreRadiusPx > settings_.maxCoreRadiusPx || c.roundness < settings_.minRoundness);
        const LaserColor color = c.color;
        candidates_.push_back(std::move(c));
        if (!mayBeMerged) continue;
        const auto centre = haloCentre(bgr, tinted_, p, color);
        if (!centre) continue;
        const bool seen =
            std::any_of(mergedCentres.begin(), mergedCentres.end(),
                        [&](const cv::Point2f& q) { return cv::norm(q - *centre) < 2.0; });
        if (seen) continue;
        mergedCentres.push_back(*centre);
        candidates_.push_back(measureBest(bgr, *centre, true));
    }
    const auto accepted = [&](const LaserCandidate& c) {
        return c.rejection.empty() && c.confidence >= settings_.minConfidence;
    };
    if (auto added = addedLightCandidate(bgr)) {
        // The same dot found by the single-frame cues keeps their (sharper) centre.
        const bool known = std::any_of(candidates_.begin(), candidates_.end(), [&](const auto& c) {
            return accepted(c) && cv::norm(c.centre - added->centre) <= centroidPx_;
        });
        if (!known) candidates_.push_back(std::move(*added));
    }
    // Accepted candidates first. Among them, once the scene is learnt, the one adding the most
    // light: the dot's light reflected by steel nearby can pass every other test. Then by score.
    // Where the learnt scene still holds the dot (there since the model started), its added
    // light reads low: while an accepted candidate lies there, they all go by score.
    const bool byAddedLight =
        std::none_of(candidates_.begin(), candidates_.end(), [&](const LaserCandidate& c) {
            return accepted(c) && change_.ready() && !c.fromAddedLight && !c.addedKnown;
        });
    std::sort(candidates_.begin(), candidates_.end(),
              [&](const LaserCandidate& a, const LaserCandidate& b) {
                  if (accepted(a) != accepted(b)) return accepted(a);
                  if (byAddedLight && accepted(a) && a.addedAtCentre != b.addedAtCentre) {
                      return a.addedAtCentre > b.addedAtCentre;
                  }
                  if (a.rejection.empty() != b.rejection.empty()) return a.rejection.empty();
                  return a.score > b.score;
              });

    if (!candidates_.empty()) centreOnAddedLight(candidates_.front());
    LaserResult result = decide();
    change_.learn(result.laser ? std::optional<cv::Point2f>(result.laser->centre()) : std::nullopt);
    return result;
}

void LaserDetector::centreOnAddedLight(LaserCandidate& c) const {
    if (!(c.mergedCore || c.fromAddedLight) || !change_.ready()) return;
    if (!change_.knownNear(c.centre, rayLength_)) return;
    // The halo: scattered laser light, spread over about one window scale (see the class
    // comment), mostly in the laser's own channel.
    cv::Vec3f colour = cv::Vec3f::all(kHaloOtherShare);
    colour[laserChannel(c.color)] = 1.0f;
    c.centre = change_.spotCentre(c.centre, settings_.windowScalePx, centroidPx_, colour);
}

LaserResult LaserDetector::decide() {
    LaserResult result;
    result.candidates = int(candidates_.size());
    const LaserCandidate* best = candidates_.empty() ? nullptr : &candidates_.front();
    if (best && best->rejection.empty() && best->confidence >= settings_.minConfidence) {
        // The dot's box, centred on it (the lock tests box-in-box): of the dot's own size, or
        // just larger than the core measured.
        const double core = std::min(best->coreRadiusPx, settings_.maxCoreRadiusPx);
        const float halfSide =
            float(settings_.boxHalfPx > 0.0 ? settings_.boxHalfPx : std::max(2.0, core + 1.0));
        prior_.found(best->centre);
        return laserFoundAt(best->centre, halfSide, best->confidence, laserChannel(best->color),
                            result.candidates, name());
    }
    prior_.missed();
    if (!best) {
        result.status = "no laser: no bright spot";
    } else {
        result.status = "no laser: " + std::to_string(result.candidates) + " bright spot" +
                        (result.candidates == 1 ? "" : "s") + ", best at " +
                        pixelText(best->centre) + ": " + reasonOf(*best);
        if (best->rejection.empty()) {
            result.status += " (confidence " + numberText(best->confidence, "%.2f") + ")";
        }
    }
    return result;
}

}  // namespace lasergrasp::core
