#pragma once

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/Detection.h"

namespace lasergrasp::core {

/// What a laser-dot detector found in one frame, and why it found nothing when it did not.
struct LaserResult {
    /// The dot: laser = true, kind empty, a small box centred on the dot, score = confidence
    /// 0..1, source = the detector's name.
    std::optional<Detection> laser;
    /// One line for the user: "laser at (312.4, 201.7), confidence 0.97", "no laser: no bright
    /// spot", "no laser: 3 bright spots, none laser-like (best 0.21: no red halo)".
    std::string status;
    int candidates = 0;  ///< bright spots examined (0 for a detector that does not count them)
    int channel = -1;    ///< the BGR channel the dot's light lifts most; -1: not measured
};

/// The laser-dot stage of the pipeline: one BGR frame in, the dot (or the reason there is none)
/// out. The classical LaserDetector implements it today; a trained CNN drops in behind the same
/// signature (CnnLaserStage adapts a CnnDetector whose model has a "laser" class), so the
/// pipeline, the lock and the evaluation never know which one runs.
///
/// detect() may keep state between frames (a temporal prior), so a stage belongs to one frame
/// stream; reset() forgets that state when the stream jumps (new scene, new source).
class LaserDetectorStage {
public:
    virtual ~LaserDetectorStage() = default;

    /// Name written into Detection::source ("laser-classic", the CNN model's name, ...).
    virtual std::string name() const = 0;
    /// Finds the dot in an 8-bit BGR image of any size. Throws std::invalid_argument for an
    /// image that is empty or not CV_8UC3.
    virtual LaserResult detect(const cv::Mat& bgr) = 0;
    /// Forgets everything learnt from earlier frames.
    virtual void reset() {}
};

/// Throws std::invalid_argument naming `who` unless `bgr` is a non-empty 8-bit BGR image.
void requireBgrImage(const cv::Mat& bgr, const std::string& who);
/// The result of a stage that found the dot at `centre` with this confidence: a laser
/// Detection whose square box of half side `halfSide` is centred on it, the channel its light
/// lifts, and laserFoundStatus(); `candidates` as LaserResult::candidates.
LaserResult laserFoundAt(const cv::Point2f& centre, float halfSide, double confidence, int channel,
                         int candidates, const std::string& source);
/// "(x, y)" to a tenth of a pixel, as the status lines write a point.
std::string pixelText(const cv::Point2f& p);
/// `value` printed with a printf `format` ("%.2f"), for the status lines.
std::string numberText(double value, const char* format);
/// "laser at (x, y), confidence c": the status line of a stage that found the dot.
std::string laserFoundStatus(const cv::Point2f& centre, double confidence);

}  // namespace lasergrasp::core
