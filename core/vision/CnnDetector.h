#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vision/CnnClassMap.h"
#include "vision/CnnModelConfig.h"
#include "vision/Detection.h"

namespace lasergrasp::core {

/// A YOLO-family object (and laser) detector on OpenCV DNN: Darknet (cfg + weights) or ONNX
/// models, a names file and a class map to the 8 kinds and the laser dot.
///
/// detect() may be called from several threads, but the calls take turns on the one network
/// inside (the pipeline calls it from its worker thread only).
class CnnDetector {
public:
    /// Loads and checks the model: files present, weights matching the cfg, names count
    /// matching the model's classes (by one trial forward pass), class map valid, input size a
    /// multiple of 32. Throws CnnModelError naming the file and the problem.
    explicit CnnDetector(const CnnModelConfig& config);
    ~CnnDetector();
    CnnDetector(CnnDetector&&) noexcept;
    CnnDetector& operator=(CnnDetector&&) noexcept;

    /// Like the constructor, but a model that cannot be used gives nullopt and the reason in
    /// `error`, so that the pipeline can go on with its other detectors and show the message.
    static std::optional<CnnDetector> tryLoad(const CnnModelConfig& config, std::string& error);

    /// Object boxes (kind set, highest score first) and, if the model has a laser class, the
    /// best laser box, all with source = the model's name. Throws std::invalid_argument for an
    /// image that is empty or not 8-bit BGR.
    Detections detect(const cv::Mat& bgr) const;

    /// The config the detector was loaded with.
    const CnnModelConfig& config() const { return config_; }
    /// The model's classes and where they go.
    const CnnClassMap& classMap() const { return classMap_; }

private:
    struct Network;  ///< the cv::dnn::Net, kept out of this header (opencv_dnn is private)

    CnnModelConfig config_;
    CnnClassMap classMap_;
    std::unique_ptr<Network> network_;
};

}  // namespace lasergrasp::core
