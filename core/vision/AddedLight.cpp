#include "vision/AddedLight.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

namespace {

/// The square of side 2 radius + 1 around `p`, inside an image of `size`.
cv::Rect windowAround(const cv::Point2f& p, int radius, const cv::Size& size) {
    return cv::Rect(int(std::lround(p.x)) - radius, int(std::lround(p.y)) - radius, 2 * radius + 1,
                    2 * radius + 1) &
           cv::Rect(cv::Point(), size);
}

}  // namespace

AddedLightSettings AddedLightSettings::fromParameters(const ParameterSet& params) {
    AddedLightSettings s;
    s.enabled = params.getBool("vision.laser.change.enabled");
    s.riseRate = params.getDouble("vision.laser.change.rise_rate");
    s.fallRate = params.getDouble("vision.laser.change.fall_rate");
    s.guardPx = params.getInt("vision.laser.change.guard_px");
    s.readyFrames = params.getInt("vision.laser.change.ready_frames");
    s.changedLevel = params.getInt("vision.laser.change.changed_level");
    s.maxChangedShare = params.getDouble("vision.laser.change.max_changed_share");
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
    bgr.convertTo(frame_, CV_32FC3);
    if (background_.empty() || background_.size() != frame_.size()) {
        background_ = frame_.clone();
        steadyFrames_ = 0;
        difference_ = cv::Mat::zeros(frame_.size(), CV_32FC3);
        rise_ = cv::Mat::zeros(frame_.size(), CV_32FC3);
        added_ = cv::Mat::zeros(frame_.size(), CV_32FC1);
        unknown_ = cv::Mat::zeros(frame_.size(), CV_8UC1);
        changedShare_ = 0.0;
        started_ = true;
        return;
    }
    cv::subtract(frame_, background_, difference_);
    cv::max(difference_, 0.0, rise_);
    cv::transform(rise_, added_, cv::Matx13f(1.0f, 1.0f, 1.0f));
    cv::compare(added_, double(settings_.changedLevel), changed_, cv::CMP_GE);
    changedShare_ = double(cv::countNonZero(changed_)) / double(changed_.total());
    if (changedShare_ > settings_.maxChangedShare) {
        // The scene itself changed: start again from this frame rather than fade into it.
        frame_.copyTo(background_);
        difference_.setTo(0.0);
        rise_.setTo(0.0);
        unknown_.setTo(0);
        steadyFrames_ = 0;
        started_ = true;
        return;
    }
    ready_ = steadyFrames_ >= settings_.readyFrames;
}

void AddedLight::learn(const std::optional<cv::Point2f>& dot) {
    if (!settings_.enabled || background_.empty()) return;
    forgetUnknownAway(dot);
    cv::min(difference_, 0.0, fall_);
    if (dot) cv::circle(rise_, *dot, settings_.guardPx, cv::Scalar::all(0.0), cv::FILLED);
    cv::scaleAdd(rise_, settings_.riseRate, background_, background_);
    cv::scaleAdd(fall_, settings_.fallRate, background_, background_);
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

}  // namespace lasergrasp::core
