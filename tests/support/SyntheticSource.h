#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "sensor/FrameSource.h"

namespace lasergrasp::test {

/// A small deterministic FrameSource for GUI tests: `frames` frames of 160x120 (a colour ramp
/// and a plane 1 m away), optionally paced, that records where the laser was aimed and which
/// parameters it was given.
class SyntheticSource : public core::FrameSource {
public:
    explicit SyntheticSource(std::uint64_t frames,
                             std::chrono::milliseconds period = std::chrono::milliseconds(0))
        : frames_(frames), period_(period) {
        intrinsics_.width = 160;
        intrinsics_.height = 120;
        intrinsics_.fx = intrinsics_.fy = 142.6;
        intrinsics_.cx = 79.5;
        intrinsics_.cy = 59.5;
    }

    std::string name() const override { return "synthetic"; }

    std::optional<core::Frame> grab() override {
        if (next_ >= frames_) return std::nullopt;
        if (period_.count() > 0) std::this_thread::sleep_for(period_);
        core::Frame frame;
        frame.intrinsics = intrinsics_;
        frame.color.create(intrinsics_.height, intrinsics_.width, CV_8UC3);
        for (int v = 0; v < frame.color.rows; ++v) {
            for (int u = 0; u < frame.color.cols; ++u) {
                frame.color.at<cv::Vec3b>(v, u) = cv::Vec3b(uchar(u), uchar(2 * v), 128);
            }
        }
        cv::circle(frame.color, {40, 60}, 15, {0, 0, 255}, cv::FILLED);
        frame.depth = cv::Mat(intrinsics_.height, intrinsics_.width, CV_32FC1, cv::Scalar(1.0f));
        frame.sequence = next_++;
        frame.timestampS = double(frame.sequence) / 30.0;
        return frame;
    }

    bool aimLaserAt(const cv::Point2f& pixel) override {
        std::lock_guard<std::mutex> lock(mutex_);
        aim_ = pixel;
        return true;
    }

    void setParameters(const core::ParameterSet& params) override {
        std::lock_guard<std::mutex> lock(mutex_);
        params_ = params;
    }

    /// The parameters setParameters() last gave; nullopt before the first call.
    std::optional<core::ParameterSet> lastParameters() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return params_;
    }

    /// Where aimLaserAt() last pointed; nullopt before the first call.
    std::optional<cv::Point2f> lastAim() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return aim_;
    }

    const core::CameraIntrinsics& intrinsics() const { return intrinsics_; }

private:
    std::uint64_t frames_;
    std::chrono::milliseconds period_;
    std::uint64_t next_ = 0;
    core::CameraIntrinsics intrinsics_;
    mutable std::mutex mutex_;
    std::optional<cv::Point2f> aim_;
    std::optional<core::ParameterSet> params_;
};

}  // namespace lasergrasp::test
