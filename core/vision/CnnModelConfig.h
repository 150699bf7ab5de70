#pragma once

#include <map>
#include <stdexcept>
#include <string>

#include "common/Paths.h"  // sharedDataRoot, which used to be declared here
#include "params/ParameterTable.h"

namespace lasergrasp::core {

/// A detector model that cannot be used; what() names the file and the problem.
class CnnModelError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The file format of a detector model.
enum class CnnModelFormat {
    Darknet,  ///< .cfg + .weights (cv::dnn::readNetFromDarknet)
    Onnx,     ///< one .onnx file (cv::dnn::readNetFromONNX)
};

/// How an image is fitted into the square network input. A model must be run the way it was
/// trained, or its boxes come out stretched.
enum class CnnResizeMode {
    Stretch,    ///< plain resize to input x input, aspect ratio lost (Darknet's default,
                ///< Yolo-Fastest)
    Letterbox,  ///< aspect ratio kept, grey (114) padding centred (the YOLOv5/YOLOv8 convention)
};

/// The class-map target that marks a model class as the laser dot (the others are kind names).
inline constexpr const char* kCnnLaserTarget = "laser";

/// Everything needed to load and run one YOLO-family model.
struct CnnModelConfig {
    std::string name;  ///< shown as Detection::source ("yolo-fastest-1.1-coco")
    std::string
        configPath;  ///< the JSON file this came from (for messages); empty when built in code
    CnnModelFormat format = CnnModelFormat::Darknet;
    std::string modelPath;    ///< the Darknet .cfg or the .onnx file
    std::string weightsPath;  ///< the Darknet .weights file (unused for ONNX)
    std::string namesPath;    ///< one class name per line, in the model's class order
    int inputSize = 320;      ///< side of the square network input, pixels (a multiple of 32)
    CnnResizeMode resize = CnnResizeMode::Stretch;
    float scoreThreshold = 0.25f;  ///< boxes below this score are dropped
    float nmsThreshold = 0.45f;    ///< boxes of one class overlapping more (IoU) are merged
    /// Model class name -> one of the 8 kind names or "laser"; unmapped classes are ignored.
    std::map<std::string, std::string> classMap;
};

/// Reads a model description (JSON: name, format, model, weights, names, input_size, resize,
/// score_threshold, nms_threshold, class_map). Relative file paths are resolved against
/// `dataRoot`, so that third-party weights stay outside the repository. Throws CnnModelError
/// naming the JSON file (missing file, bad JSON, missing or mistyped key, unknown key).
CnnModelConfig loadCnnModelConfig(const std::string& jsonPath, const std::string& dataRoot);

/// A model given by file: a JSON description (as loadCnnModelConfig), or a bare Darknet .cfg
/// (weights: the same name with .weights) or .onnx file, whose names file is the one *.names
/// file beside it and whose class map and thresholds come from `defaults`. Throws CnnModelError.
CnnModelConfig cnnModelConfigForFile(const std::string& path, const std::string& dataRoot,
                                     const CnnModelConfig& defaults);

/// The config with the input size and thresholds of vision.cnn.* that are not 0 (0 keeps the
/// model's own value, since a model trained at 416 px wants 416 unless the user says otherwise).
CnnModelConfig applyCnnParameters(CnnModelConfig config, const ParameterSet& params);

}  // namespace lasergrasp::core
