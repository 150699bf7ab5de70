#pragma once

#include <memory>
#include <string>

#include "vision/CnnDetector.h"
#include "vision/LaserDetectorStage.h"

namespace lasergrasp::core {

/// The laser stage backed by a CNN whose model has a class mapped to "laser" (the trained
/// laser-and-objects model of a later issue): the drop-in replacement of LaserDetector.
class CnnLaserStage : public LaserDetectorStage {
public:
    /// Runs this detector (shared, since the pipeline may use the same model for its object
    /// boxes). Throws std::invalid_argument when it is null or its model has no laser class.
    explicit CnnLaserStage(std::shared_ptr<const CnnDetector> detector);

    /// The model's name (what its detections carry as source).
    std::string name() const override;
    /// The model's best laser box. Throws std::invalid_argument for an empty or non-BGR image.
    LaserResult detect(const cv::Mat& bgr) override;

private:
    std::shared_ptr<const CnnDetector> detector_;
};

/// The laser part of a CNN's detections as a stage result, for a pipeline that has already run
/// the model for its object boxes (running it twice would double the cost).
LaserResult laserResultFrom(const Detections& detections);

}  // namespace lasergrasp::core
