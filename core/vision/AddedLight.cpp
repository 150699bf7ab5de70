#include "vision/AddedLight.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

namespace {

/// The square of side 2 radius + 1 around `p`, inside an image of `size`.
cv::Rect windowAround(const cv::Point2f& p, int radius, const cv::Size& size) {
    return cv::Rect(int(std::lround(p.x)) - radius, int(std::lround(p.y)) - radius, 2 * radius + 1,
                    2 * radius + 1) &
           cv::Rect(cv::Point(), size);
}

/// The median of `values` (reordered; not empty).
float medianOf(std::vector<float>& values) {
    auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

/// Gives `whole` to the cells of `gains` (0: not measured) too dark or too clipped to measure
/// their own and to those whose own differs from it by no more than noise: the background is a
/// low envelope of the frames, so a cell's ratio sits above 1 by about the noise over its mean
/// `levels` (a few per cent in a dark cell) even when nothing changed.
void takeWholeGainWithinNoise(cv::Mat& gains, const cv::Mat& levels, float whole) {
    constexpr float kCellTolerance = 0.02f;
    constexpr float kNoiseLevels = 2.0f;
    for (int i = 0; i < int(gains.total()); ++i) {
        float& g = gains.at<float>(i);
        const float level = levels.at<float>(i);
        if (g == 0.0f || std::abs(g - whole) <= kCellTolerance + kNoiseLevels / level) g = whole;
    }
}

/// B + G + R of the light a difference adds (its darker channels add nothing).
float addedOf(const cv::Vec3f& difference) {
    return std::max(0.0f, difference[0]) + std::max(0.0f, difference[1]) +
           std::max(0.0f, difference[2]);
}

}  // namespace

AddedLightSettings AddedLightSettings::fromParameters(const ParameterSet& params) {
    AddedLightSettings s;
    s.enabled = params.get(param::vision_laser_change_enabled);
    s.riseRate = params.get(param::vision_laser_change_rise_rate);
    s.fallRate = params.get(param::vision_laser_change_fall_rate);
    s.guardPx = params.get(param::vision_laser_change_guard_px);
    s.readyFrames = params.get(param::vision_laser_change_ready_frames);
    s.changedLevel = params.get(param::vision_laser_change_changed_level);
    s.maxChangedShare = params.get(param::vision_laser_change_max_changed_share);
    s.clippedLevel = params.get(param::vision_laser_change_clipped_level);
    s.followGain = params.get(param::vision_laser_change_follow_gain);
    s.gainCellPx = params.get(param::vision_laser_change_gain_cell_px);
    return s;
}

AddedLight::AddedLight(const AddedLightSettings& settings) : settings_(settings) {}

void AddedLight::reset() {
    background_.release();
    unknown_.release();
    started_ = false;
    steadyFrames_ = 0;
    changedShare_ = 0.0;
    ready_ = false;
}

void AddedLight::measure(const cv::Mat& bgr) {
    if (bgr.empty() || bgr.type() != CV_8UC3) {
        throw std::invalid_argument(
            "added light: the image must be 8-bit BGR (CV_8UC3), got " +
            (bgr.empty() ? std::string("an empty image") : "type " + std::to_string(bgr.type())));
    }
    ready_ = false;
    if (!settings_.enabled) return;
    bgr.copyTo(frame_);
    if (background_.empty() || background_.size() != frame_.size()) {
        restart();
        added_ = cv::Mat::zeros(frame_.size(), CV_32FC1);
        return;
    }
    if (settings_.followGain) scaleBackgroundByGain();
    changedShare_ = measureAdded();
    if (changedShare_ > settings_.maxChangedShare) {
        // The scene itself changed: start again from this frame rather than fade into it.
        restart();
        return;
    }
    ready_ = steadyFrames_ >= settings_.readyFrames;
}

cv::Vec3f AddedLight::addedColourNear(const cv::Point2f& p, int radius, int roomIn) const {
    constexpr float kRoom = 60.0f;  // levels below clipping the channel must start from
    cv::Vec3f sum(0.0f, 0.0f, 0.0f);
    if (frame_.empty() || background_.size() != frame_.size()) return sum;
    const cv::Point c(int(std::lround(p.x)), int(std::lround(p.y)));
    const cv::Rect window = cv::Rect(c.x - radius, c.y - radius, 2 * radius + 1, 2 * radius + 1) &
                            cv::Rect(0, 0, frame_.cols, frame_.rows);
    const int clipped = settings_.clippedLevel;
    for (int y = window.y; y < window.y + window.height; ++y) {
        const uchar* in = frame_.ptr<uchar>(y);
        const float* bg = background_.ptr<float>(y);
        for (int x = window.x; x < window.x + window.width; ++x) {
            const uchar* v = in + 3 * x;
            if (v[0] >= clipped || v[1] >= clipped || v[2] >= clipped) continue;
            if (bg[3 * x + roomIn] > float(clipped) - kRoom) continue;
            for (int k = 0; k < 3; ++k) sum[k] += std::max(0.0f, float(v[k]) - bg[3 * x + k]);
        }
    }
    return sum;
}

double AddedLight::measureAdded() {
    // One pass over the pixels instead of whole-image OpenCV calls (subtract, max, channel sum,
    // block means): the model runs on every frame inside the detector's time budget.
    // Whether the scene moved is judged on 4 x 4 block means, not pixels: a sensor's noise (a
    // few levels per channel, ten and more on a noisy webcam) averages out in them and alone
    // never restarts the model, while a hand, a moved object or an exposure step covers whole
    // blocks. The dot covers a few blocks at most. Partial blocks at the edges are left out.
    constexpr int kBlock = 4;
    const int blocksX = frame_.cols / kBlock, blocksY = frame_.rows / kBlock;
    const float level = float(settings_.changedLevel) * kBlock * kBlock;
    added_.create(frame_.size(), CV_32FC1);
    std::atomic<long> changed{0};
    cv::parallel_for_(cv::Range(0, blocksY + 1), [&](const cv::Range& bands) {
        std::vector<cv::Vec3f> blockSum(static_cast<std::size_t>(blocksX));
        long count = 0;
        for (int band = bands.start; band < bands.end; ++band) {
            std::fill(blockSum.begin(), blockSum.end(), cv::Vec3f());
            for (int y = band * kBlock; y < std::min(frame_.rows, (band + 1) * kBlock); ++y) {
                const uchar* in = frame_.ptr<uchar>(y);
                const float* bg = background_.ptr<float>(y);
                float* out = added_.ptr<float>(y);
                for (int x = 0; x < frame_.cols; ++x, in += 3, bg += 3) {
                    const cv::Vec3f d(float(in[0]) - bg[0], float(in[1]) - bg[1],
                                      float(in[2]) - bg[2]);
                    out[x] = addedOf(d);
                    if (x / kBlock < blocksX) blockSum[std::size_t(x / kBlock)] += d;
                }
            }
            if (band >= blocksY) continue;
            for (const cv::Vec3f& d : blockSum) count += addedOf(d) >= level ? 1 : 0;
        }
        changed += count;
    });
    return double(changed.load()) / double(std::max(1, blocksX * blocksY));
}

cv::Mat AddedLight::cellGains() {
    // Every 8th pixel of every 8th row: 75 samples in a 40 px cell, enough for a median that a
    // dot and its halo (a few samples) do not move, and far cheaper than every pixel. Dark
    // pixels are mostly noise, clipped ones say nothing.
    constexpr int kStride = 8;
    constexpr float kDarkest = 16.0f;
    constexpr std::size_t kFewestSamples = 24;
    const int cellPx = settings_.gainCellPx > 0 ? settings_.gainCellPx
                                                : std::max(frame_.cols, frame_.rows);
    const int cellsX = (frame_.cols + cellPx - 1) / cellPx;
    const int cellsY = (frame_.rows + cellPx - 1) / cellPx;
    // One gain for all channels: exposure and sensor gain scale them alike, and a channel
    // clipped on a bright surface then takes the others' gain.
    const float clipped = float(settings_.clippedLevel);
    cv::Mat gains(cellsY, cellsX, CV_32FC1, cv::Scalar(0.0f));   // 0: too few samples
    cv::Mat levels(cellsY, cellsX, CV_32FC1, cv::Scalar(0.0f));  // mean background level
    std::vector<float> measured;
    for (int cy = 0; cy < cellsY; ++cy) {
        for (int cx = 0; cx < cellsX; ++cx) {
            ratios_.clear();
            float levelSum = 0.0f;
            const int yEnd = std::min(frame_.rows, (cy + 1) * cellPx);
            const int xEnd = std::min(frame_.cols, (cx + 1) * cellPx);
            for (int y = cy * cellPx + kStride / 2; y < yEnd; y += kStride) {
                const uchar* in = frame_.ptr<uchar>(y);
                const float* bg = background_.ptr<float>(y);
                for (int x = cx * cellPx + kStride / 2; x < xEnd; x += kStride) {
                    for (int k = 0; k < 3; ++k) {
                        const float b = bg[3 * x + k], f = float(in[3 * x + k]);
                        if (b < kDarkest || b >= clipped || f >= clipped) continue;
                        ratios_.push_back(f / b);
                        levelSum += b;
                    }
                }
            }
            if (ratios_.size() < kFewestSamples) continue;
            gains.at<float>(cy, cx) = medianOf(ratios_);
            levels.at<float>(cy, cx) = levelSum / float(ratios_.size());
            measured.push_back(gains.at<float>(cy, cx));
        }
    }
    const float whole = measured.empty() ? 1.0f : medianOf(measured);
    takeWholeGainWithinNoise(gains, levels, whole);
    return gains;
}

void AddedLight::scaleBackgroundByGain() {
    const cv::Mat gains = cellGains();
    double lowest = 1.0, highest = 1.0;
    cv::minMaxLoc(gains, &lowest, &highest);
    constexpr double kGainTolerance = 0.01;  // below this, noise: leave the background be
    if (lowest == highest && std::abs(lowest - 1.0) <= kGainTolerance) return;
    // Bilinear between the cells' centres, constant beyond the outer ones: resize maps them so
    // when the cells tile the frame (a partial last cell shifts them by under half a cell).
    cv::resize(gains, gainField_, frame_.size(), 0.0, 0.0, cv::INTER_LINEAR);
    // A clipped channel's light is unknown, only at least the clipping level: scaled down with
    // the rest, it would leave every clipped highlight "adding" light to the frame that still
    // clips there. It stays as it is; if the frame now shows it darker, the quick fall learns it.
    const float clipped = float(settings_.clippedLevel);
    cv::parallel_for_(cv::Range(0, frame_.rows), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            const float* g = gainField_.ptr<float>(y);
            float* bg = background_.ptr<float>(y);
            for (int x = 0; x < frame_.cols; ++x, bg += 3) {
                for (int c = 0; c < 3; ++c) {
                    if (bg[c] < clipped) bg[c] *= g[x];
                }
            }
        }
    });
}

void AddedLight::restart() {
    frame_.convertTo(background_, CV_32FC3);
    unknown_ = cv::Mat::zeros(frame_.size(), CV_8UC1);
    steadyFrames_ = 0;
    started_ = true;
    relearnt_ = true;
}

void AddedLight::learn(const std::optional<cv::Point2f>& dot) {
    if (!settings_.enabled || background_.empty()) return;
    forgetUnknownAway(dot);
    if (relearnt_) {
        // The background is this very frame: nothing to learn from it.
        relearnt_ = false;
        ++steadyFrames_;
        return;
    }
    const float rise = float(settings_.riseRate), fall = float(settings_.fallRate);
    const double guard = settings_.guardPx;
    cv::parallel_for_(cv::Range(0, frame_.rows), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
            // The guard disc's span on this row: no brightening is learnt there.
            int guardFrom = 0, guardTo = -1;
            if (dot && std::abs(y - dot->y) <= guard) {
                const double half = std::sqrt(guard * guard - (y - dot->y) * (y - dot->y));
                guardFrom = int(std::ceil(dot->x - half));
                guardTo = int(std::floor(dot->x + half));
            }
            const uchar* in = frame_.ptr<uchar>(y);
            float* bg = background_.ptr<float>(y);
            for (int x = 0; x < frame_.cols; ++x, in += 3, bg += 3) {
                const float up = x >= guardFrom && x <= guardTo ? 0.0f : rise;
                for (int c = 0; c < 3; ++c) {
                    const float d = float(in[c]) - bg[c];
                    bg[c] += d > 0.0f ? up * d : fall * d;
                }
            }
        }
    });
    ++steadyFrames_;
}

void AddedLight::forgetUnknownAway(const std::optional<cv::Point2f>& dot) {
    if (started_) {
        // The first background holds the dot's light where it was detected.
        if (dot) cv::circle(unknown_, *dot, settings_.guardPx, cv::Scalar(255), cv::FILLED);
        started_ = false;
        return;
    }
    if (!dot) {
        unknown_.setTo(0);
        return;
    }
    guard_.create(unknown_.size(), CV_8UC1);
    guard_.setTo(0);
    cv::circle(guard_, *dot, settings_.guardPx, cv::Scalar(255), cv::FILLED);
    cv::bitwise_and(unknown_, guard_, unknown_);
}

bool AddedLight::knownNear(const cv::Point2f& p, int radius) const {
    if (unknown_.empty()) return true;
    const cv::Rect window = windowAround(p, radius, unknown_.size());
    return window.empty() || cv::countNonZero(unknown_(window)) == 0;
}

double AddedLight::peakNear(const cv::Point2f& p, int radius) const {
    if (added_.empty()) return 0.0;
    const cv::Rect window = windowAround(p, radius, added_.size());
    if (window.empty()) return 0.0;
    double peak = 0.0;
    cv::minMaxLoc(added_(window), nullptr, &peak);
    return peak;
}

namespace {

/// A pixel of the window around a dot: where it is, the light its unclipped channels add, and
/// the share of the spot's colour those channels hold.
struct AddedSample {
    float x, y, added, weight;
};

/// How well a round Gaussian spot of `sigma` at `c` explains the samples, with its brightness
/// fitted by least squares: (sum y g)^2 / sum g^2 with g the spot's light in each sample's
/// channels, the share of the samples' energy it takes.
double spotFit(const std::vector<AddedSample>& samples, const cv::Point2f& c, double sigma) {
    const double k = -0.5 / (sigma * sigma);
    double yg = 0.0, gg = 0.0;
    for (const auto& s : samples) {
        const double dx = s.x - c.x, dy = s.y - c.y;
        const double g = s.weight * std::exp(k * (dx * dx + dy * dy));
        yg += s.added * g;
        gg += g * g;
    }
    return gg > 0.0 && yg > 0.0 ? yg * yg / gg : 0.0;
}

}  // namespace

cv::Point2f AddedLight::spotCentre(const cv::Point2f& start, double sigma, int searchPx,
                                   const cv::Vec3f& colour) const {
    if (background_.empty() || frame_.empty() || !(sigma > 0.0)) return start;
    const int radius = searchPx + int(std::ceil(3.0 * sigma));
    const cv::Rect window = windowAround(start, radius, frame_.size());
    // A channel that may have clipped says only that the light reached the top: left out.
    std::vector<AddedSample> samples;
    for (int y = window.y; y < window.br().y; ++y) {
        const cv::Vec3f* bg = background_.ptr<cv::Vec3f>(y);
        const cv::Vec3b* bgr = frame_.ptr<cv::Vec3b>(y);
        for (int x = window.x; x < window.br().x; ++x) {
            AddedSample sample{float(x), float(y), 0.0f, 0.0f};
            for (int c = 0; c < 3; ++c) {
                if (bgr[x][c] >= settings_.clippedLevel) continue;
                sample.added += std::max(0.0f, float(bgr[x][c]) - bg[x][c]);
                sample.weight += colour[c];
            }
            if (sample.weight > 0.0f) samples.push_back(sample);
        }
    }
    // Coarse to fine over the search square: 1 px, then 1/4 px around the best (within it).
    cv::Point2f best = start;
    double bestFit = spotFit(samples, start, sigma);
    for (const double step : {1.0, 0.25}) {
        const cv::Point2f centre = best;
        const int steps = step == 1.0 ? searchPx : 4;
        for (int j = -steps; j <= steps; ++j) {
            for (int i = -steps; i <= steps; ++i) {
                const cv::Point2f c(float(centre.x + i * step), float(centre.y + j * step));
                if (std::max(std::abs(c.x - start.x), std::abs(c.y - start.y)) > searchPx) {
                    continue;
                }
                const double fit = spotFit(samples, c, sigma);
                if (fit > bestFit) {
                    bestFit = fit;
                    best = c;
                }
            }
        }
    }
    return best;
}

}  // namespace lasergrasp::core
