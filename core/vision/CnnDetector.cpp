#include "vision/CnnDetector.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>

#include <opencv2/dnn.hpp>

#include "vision/YoloDecoding.h"

namespace lasergrasp::core {

namespace {

namespace fs = std::filesystem;

void requireFile(const std::string& path, const char* what) {
    if (path.empty()) throw CnnModelError(std::string("no ") + what + " file given");
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        throw CnnModelError(path + ": cannot open the " + what + " file (not found)");
    }
}

/// Size of a Darknet .weights header: major, minor, revision (int32 each), then the number of
/// images seen, int64 from version 0.2 on and int32 before.
std::uintmax_t darknetHeaderBytes(const std::string& weightsPath) {
    std::ifstream in(weightsPath, std::ios::binary);
    std::int32_t version[3] = {0, 0, 0};
    if (!in.read(reinterpret_cast<char*>(version), sizeof version)) {
        throw CnnModelError(weightsPath + ": too short for a Darknet weights file");
    }
    const bool wideSeen = version[0] * 10 + version[1] >= 2;
    return sizeof version + (wideSeen ? sizeof(std::int64_t) : sizeof(std::int32_t));
}

/// OpenCV reads a Darknet weights file that is too short (or meant for another cfg) without a
/// word and leaves the missing weights undefined, so the file size is checked against the
/// parameter count of the loaded layers (convolution, batch norm and fully connected layers
/// are the ones that take weights from the file).
void checkDarknetWeightCount(cv::dnn::Net& net, const CnnModelConfig& config) {
    std::uintmax_t floats = 0;
    for (const auto& name : net.getLayerNames()) {
        const cv::Ptr<cv::dnn::Layer> layer = net.getLayer(net.getLayerId(name));
        if (layer->type != "Convolution" && layer->type != "BatchNorm" &&
            layer->type != "InnerProduct") {
            continue;
        }
        for (const cv::Mat& blob : layer->blobs) floats += blob.total();
    }
    const std::uintmax_t expected = darknetHeaderBytes(config.weightsPath) + floats * sizeof(float);
    const std::uintmax_t actual = fs::file_size(config.weightsPath);
    if (actual != expected) {
        throw CnnModelError(config.weightsPath + ": holds " + std::to_string(actual) +
                            " bytes but " + config.modelPath + " needs " +
                            std::to_string(expected) +
                            " (truncated, corrupt, or the weights of another cfg)");
    }
}

cv::dnn::Net readNetwork(const CnnModelConfig& config) {
    try {
        if (config.format == CnnModelFormat::Onnx) {
            return cv::dnn::readNetFromONNX(config.modelPath);
        }
        cv::dnn::Net net = cv::dnn::readNetFromDarknet(config.modelPath, config.weightsPath);
        checkDarknetWeightCount(net, config);
        return net;
    } catch (const cv::Exception& e) {
        // OpenCV cannot say which of cfg and weights is broken; name both for Darknet.
        const std::string files = config.format == CnnModelFormat::Darknet
                                      ? config.modelPath + " / " + config.weightsPath
                                      : config.modelPath;
        throw CnnModelError(files + ": OpenCV cannot read the model: " + e.err);
    }
}

std::string describe(const CnnModelConfig& config) {
    return config.configPath.empty() ? config.name : config.configPath;
}

}  // namespace

struct CnnDetector::Network {
    cv::dnn::Net net;
    std::vector<std::string> outputNames;
    std::vector<YoloLayout> layouts;  ///< parallel to outputNames
    std::mutex mutex;                 ///< cv::dnn::Net::forward changes the net's state
};

CnnDetector::CnnDetector(const CnnModelConfig& config)
    : config_(config),
      classMap_([&] {
          requireFile(config.namesPath, "class names");
          return CnnClassMap(readClassNames(config.namesPath), config.classMap, describe(config));
      }()),
      network_(std::make_unique<Network>()) {
    if (config_.inputSize < 32 || config_.inputSize > 2048 || config_.inputSize % 32 != 0) {
        throw CnnModelError(describe(config_) + ": input size " +
                            std::to_string(config_.inputSize) +
                            " is not a multiple of 32 in [32, 2048] (YOLO strides)");
    }
    auto fraction = [](float v) { return v >= 0.0f && v <= 1.0f; };  // false for NaN
    if (!fraction(config_.scoreThreshold) || !fraction(config_.nmsThreshold)) {
        throw CnnModelError(describe(config_) +
                            ": score and NMS thresholds must be in [0, 1], got " +
                            std::to_string(config_.scoreThreshold) + " and " +
                            std::to_string(config_.nmsThreshold));
    }
    requireFile(config_.modelPath,
                config_.format == CnnModelFormat::Darknet ? "Darknet cfg" : "ONNX model");
    if (config_.format == CnnModelFormat::Darknet) {
        requireFile(config_.weightsPath, "Darknet weights");
    }

    network_->net = readNetwork(config_);
    network_->outputNames = network_->net.getUnconnectedOutLayersNames();

    // One trial pass tells the output layout and the model's class count, and fails here (with
    // the file's name) rather than on the first camera frame.
    const cv::Mat blank(config_.inputSize, config_.inputSize, CV_8UC3, cv::Scalar::all(0));
    const auto geometry = YoloInputGeometry::make(blank.size(), config_.inputSize, config_.resize);
    std::vector<cv::Mat> outputs;
    try {
        network_->net.setInput(makeYoloInputBlob(blank, geometry));
        network_->net.forward(outputs, network_->outputNames);
    } catch (const cv::Exception& e) {
        throw CnnModelError(config_.modelPath + ": a trial forward pass at " +
                            std::to_string(config_.inputSize) + " px failed: " + e.err);
    }
    const int classes = classMap_.classCount();
    for (const cv::Mat& out : outputs) {
        YoloLayout layout = YoloLayout::DarknetRows;
        if (config_.format == CnnModelFormat::Onnx) {
            try {
                layout = onnxOutputLayout(out, classes);
            } catch (const CnnModelError& e) {
                throw CnnModelError(config_.modelPath + " with " + config_.namesPath + ": " +
                                    e.what());
            }
        }
        const int modelClasses = yoloClassCount(out, layout);
        if (modelClasses != classes) {
            throw CnnModelError(config_.namesPath + ": has " + std::to_string(classes) +
                                " class names but " + config_.modelPath + " has " +
                                std::to_string(modelClasses) + " classes");
        }
        network_->layouts.push_back(layout);
    }
}

CnnDetector::~CnnDetector() = default;
CnnDetector::CnnDetector(CnnDetector&&) noexcept = default;
CnnDetector& CnnDetector::operator=(CnnDetector&&) noexcept = default;

std::optional<CnnDetector> CnnDetector::tryLoad(const CnnModelConfig& config, std::string& error) {
    try {
        return CnnDetector(config);
    } catch (const std::exception& e) {  // CnnModelError, or a filesystem error on the way
        error = e.what();
    }
    return std::nullopt;
}

Detections CnnDetector::detect(const cv::Mat& bgr) const {
    if (bgr.empty() || bgr.type() != CV_8UC3) {
        throw std::invalid_argument(config_.name + ": expected a non-empty 8-bit BGR image");
    }
    const auto geometry = YoloInputGeometry::make(bgr.size(), config_.inputSize, config_.resize);
    const cv::Mat blob = makeYoloInputBlob(bgr, geometry);
    std::vector<YoloCandidate> candidates;
    {
        // The outputs share memory with the net, so they are decoded before it is let go.
        const std::lock_guard<std::mutex> lock(network_->mutex);
        std::vector<cv::Mat> outputs;
        network_->net.setInput(blob);
        network_->net.forward(outputs, network_->outputNames);
        for (std::size_t i = 0; i < outputs.size(); ++i) {
            for (const YoloCandidate& c : decodeYoloOutput(outputs[i], network_->layouts[i],
                                                           geometry, config_.scoreThreshold)) {
                if (!classMap_.ignored(c.classId)) candidates.push_back(c);
            }
        }
    }

    Detections result;
    for (const YoloCandidate& c :
         suppressNonMaxima(candidates, config_.scoreThreshold, config_.nmsThreshold)) {
        Detection d{c.box,
                    c.score,
                    classMap_.kind(c.classId),
                    config_.name,
                    classMap_.names()[static_cast<std::size_t>(c.classId)],
                    classMap_.laser(c.classId)};
        if (!d.isLaser()) {
            result.objects.push_back(std::move(d));
        } else if (!result.laser) {  // sorted by score: the first laser box is the best
            result.laser = std::move(d);
        }
    }
    if (result.objects.empty()) {
        result.status = config_.name + ": no object of the mapped classes above score " +
                        cv::format("%.2f", config_.scoreThreshold);
    }
    return result;
}

}  // namespace lasergrasp::core
