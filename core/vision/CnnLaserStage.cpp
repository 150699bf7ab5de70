#include "vision/CnnLaserStage.h"

#include <stdexcept>

namespace lasergrasp::core {

CnnLaserStage::CnnLaserStage(std::shared_ptr<const CnnDetector> detector)
    : detector_(std::move(detector)) {
    if (!detector_) throw std::invalid_argument("CNN laser stage: no detector given");
    if (!detector_->classMap().hasLaser()) {
        throw std::invalid_argument("CNN laser stage: model '" + detector_->config().name +
                                    "' has no class mapped to \"laser\"");
    }
}

std::string CnnLaserStage::name() const {
    return detector_->config().name;
}

LaserResult CnnLaserStage::detect(const cv::Mat& bgr) {
    return laserResultFrom(detector_->detect(bgr));
}

LaserResult laserResultFrom(const Detections& detections) {
    LaserResult result;
    result.laser = detections.laser;
    if (!result.laser) {
        result.status = "no laser: the model found no laser box";
        return result;
    }
    result.candidates = 1;
    result.status = laserFoundStatus(result.laser->centre(), result.laser->score);
    return result;
}

}  // namespace lasergrasp::core
