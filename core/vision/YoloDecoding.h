#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vision/CnnModelConfig.h"

namespace lasergrasp::core {

/// The layout of one YOLO output tensor (C = number of classes).
enum class YoloLayout {
    /// OpenCV's output of a Darknet [yolo] layer: 2-D [rows, 5 + C], each row cx, cy, w, h
    /// normalised to the network input (0..1), objectness, then C class scores that OpenCV has
    /// already multiplied by the objectness (and zeroed below 0.2, the layer's own threshold).
    DarknetRows,
    /// YOLOv5-style ONNX export: [1, N, 5 + C], each row cx, cy, w, h in network-input pixels,
    /// objectness, then C class probabilities; score = objectness x class probability.
    RowsWithObjectness,
    /// YOLOv8-style ONNX export: [1, 4 + C, N], one column per candidate: cx, cy, w, h in
    /// network-input pixels, then C class scores; there is no objectness.
    ColumnsNoObjectness,
};

/// The layout of an ONNX model's output for a model of `classCount` classes, told apart by the
/// shape; throws CnnModelError with the shape when it fits neither ONNX layout.
YoloLayout onnxOutputLayout(const cv::Mat& output, int classCount);

/// The number of classes an output tensor of this layout carries (from its shape).
int yoloClassCount(const cv::Mat& output, YoloLayout layout);

/// How an image was fitted into the square network input, to map boxes back to the image.
struct YoloInputGeometry {
    cv::Size imageSize;
    int inputSize = 0;
    CnnResizeMode mode = CnnResizeMode::Stretch;
    float scaleX = 1.0f;  ///< network-input pixels per image pixel, horizontally
    float scaleY = 1.0f;
    float padX = 0.0f;  ///< network-input pixels of padding on the left (letterbox)
    float padY = 0.0f;  ///< and on the top

    /// The geometry of fitting an image of `image` size into inputSize x inputSize.
    static YoloInputGeometry make(cv::Size image, int inputSize, CnnResizeMode mode);

    /// A centre-format box (cx, cy, w, h in network-input pixels) as an image rectangle,
    /// clipped to the image.
    cv::Rect2f toImageRect(float cx, float cy, float w, float h) const;
};

/// The network input blob (1 x 3 x S x S, RGB, 0..1) of a BGR image, resized as the geometry
/// says.
cv::Mat makeYoloInputBlob(const cv::Mat& bgr, const YoloInputGeometry& geometry);

/// One candidate box of a YOLO output.
struct YoloCandidate {
    cv::Rect2f box;  ///< image pixels
    float score = 0.0f;
    int classId = -1;
};

/// The candidates of one output tensor whose best class scores at least `scoreThreshold`, in
/// image pixels, before non-maximum suppression. Rows with non-finite numbers (a corrupt model)
/// and boxes that lie outside the image are skipped.
std::vector<YoloCandidate> decodeYoloOutput(const cv::Mat& output, YoloLayout layout,
                                            const YoloInputGeometry& geometry,
                                            float scoreThreshold);

/// Non-maximum suppression within each class (cv::dnn::NMSBoxes; boxes of different classes
/// never suppress each other). Returns the kept candidates, highest score first.
std::vector<YoloCandidate> suppressNonMaxima(const std::vector<YoloCandidate>& candidates,
                                             float scoreThreshold, float nmsThreshold);

}  // namespace lasergrasp::core
