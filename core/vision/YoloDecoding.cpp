#include "vision/YoloDecoding.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

namespace lasergrasp::core {

namespace {

/// The ultralytics exports pad with this grey; a model sees it as "nothing here".
const cv::Scalar kLetterboxGrey(114, 114, 114);

std::string shapeOf(const cv::Mat& m) {
    std::string s = "[";
    for (int i = 0; i < m.dims; ++i) s += (i ? " x " : "") + std::to_string(m.size[i]);
    return s + "]";
}

/// The output as a 2-D matrix of its last two axes; every leading axis must be 1 (one image).
cv::Mat lastTwoAxes(const cv::Mat& output) {
    if (output.dims < 2 || output.type() != CV_32F || !output.isContinuous()) {
        throw std::invalid_argument("YOLO output must be a continuous float tensor, got " +
                                    shapeOf(output));
    }
    for (int i = 0; i + 2 < output.dims; ++i) {
        if (output.size[i] != 1) {
            throw std::invalid_argument("YOLO output " + shapeOf(output) +
                                        " holds more than one image");
        }
    }
    const int rows = output.size[output.dims - 2];
    const int cols = output.size[output.dims - 1];
    return cv::Mat(rows, cols, CV_32F, const_cast<uchar*>(output.ptr()));
}

bool finite4(const float* p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

}  // namespace

YoloLayout onnxOutputLayout(const cv::Mat& output, int classCount) {
    const cv::Mat plane = lastTwoAxes(output);
    // The shape alone decides. It is ambiguous only when the candidate count N is as small as
    // 4 + C or 5 + C, which no real export has (N is in the thousands).
    if (plane.cols == 5 + classCount) return YoloLayout::RowsWithObjectness;
    if (plane.rows == 4 + classCount) return YoloLayout::ColumnsNoObjectness;
    throw CnnModelError("the model's output " + shapeOf(output) + " fits neither [1, N, 5 + C] " +
                        "(YOLOv5) nor [1, 4 + C, N] (YOLOv8) for C = " +
                        std::to_string(classCount) + " classes in the names file");
}

int yoloClassCount(const cv::Mat& output, YoloLayout layout) {
    const cv::Mat plane = lastTwoAxes(output);
    return layout == YoloLayout::ColumnsNoObjectness ? plane.rows - 4 : plane.cols - 5;
}

YoloInputGeometry YoloInputGeometry::make(cv::Size image, int inputSize, CnnResizeMode mode) {
    YoloInputGeometry g;
    g.imageSize = image;
    g.inputSize = inputSize;
    g.mode = mode;
    if (mode == CnnResizeMode::Stretch) {
        g.scaleX = static_cast<float>(inputSize) / image.width;
        g.scaleY = static_cast<float>(inputSize) / image.height;
        return g;
    }
    const double s = std::min(double(inputSize) / image.width, double(inputSize) / image.height);
    const int w = static_cast<int>(std::lround(image.width * s));
    const int h = static_cast<int>(std::lround(image.height * s));
    // The scales of the rounded size, so that a box maps back onto exactly the pixels it covers.
    g.scaleX = static_cast<float>(w) / image.width;
    g.scaleY = static_cast<float>(h) / image.height;
    g.padX = static_cast<float>((inputSize - w) / 2);
    g.padY = static_cast<float>((inputSize - h) / 2);
    return g;
}

cv::Rect2f YoloInputGeometry::toImageRect(float cx, float cy, float w, float h) const {
    const float width = static_cast<float>(imageSize.width);
    const float height = static_cast<float>(imageSize.height);
    const float x0 = std::clamp((cx - w / 2 - padX) / scaleX, 0.0f, width);
    const float x1 = std::clamp((cx + w / 2 - padX) / scaleX, 0.0f, width);
    const float y0 = std::clamp((cy - h / 2 - padY) / scaleY, 0.0f, height);
    const float y1 = std::clamp((cy + h / 2 - padY) / scaleY, 0.0f, height);
    return {x0, y0, x1 - x0, y1 - y0};
}

cv::Mat makeYoloInputBlob(const cv::Mat& bgr, const YoloInputGeometry& geometry) {
    constexpr double kToUnit = 1.0 / 255.0;
    const cv::Size input(geometry.inputSize, geometry.inputSize);
    if (geometry.mode == CnnResizeMode::Stretch) {
        return cv::dnn::blobFromImage(bgr, kToUnit, input, cv::Scalar(), true, false);
    }
    // OpenCV 4.6's blobFromImage has no letterbox mode (Image2BlobParams came in 4.8).
    const int w = static_cast<int>(std::lround(geometry.scaleX * bgr.cols));
    const int h = static_cast<int>(std::lround(geometry.scaleY * bgr.rows));
    cv::Mat resized;
    cv::resize(bgr, resized, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
    const int left = static_cast<int>(geometry.padX);
    const int top = static_cast<int>(geometry.padY);
    cv::Mat padded;
    cv::copyMakeBorder(resized, padded, top, geometry.inputSize - h - top, left,
                       geometry.inputSize - w - left, cv::BORDER_CONSTANT, kLetterboxGrey);
    return cv::dnn::blobFromImage(padded, kToUnit, cv::Size(), cv::Scalar(), true, false);
}

std::vector<YoloCandidate> decodeYoloOutput(const cv::Mat& output, YoloLayout layout,
                                            const YoloInputGeometry& geometry,
                                            float scoreThreshold) {
    const cv::Mat plane = lastTwoAxes(output);
    cv::Mat rows = plane;
    if (layout == YoloLayout::ColumnsNoObjectness) cv::transpose(plane, rows);
    const int firstClass = layout == YoloLayout::ColumnsNoObjectness ? 4 : 5;
    const float coordScale = layout == YoloLayout::DarknetRows ? float(geometry.inputSize) : 1.0f;
    const bool multiplyObjectness = layout == YoloLayout::RowsWithObjectness;
    if (rows.cols <= firstClass) {
        throw std::invalid_argument("YOLO output " + shapeOf(output) + " has no class scores");
    }

    std::vector<YoloCandidate> out;
    for (int r = 0; r < rows.rows; ++r) {
        const float* p = rows.ptr<float>(r);
        // score <= objectness, so a weak objectness rejects the row before the class scan.
        if (multiplyObjectness && !(p[4] >= scoreThreshold)) continue;
        if (!finite4(p)) continue;
        int best = -1;
        float bestScore = 0.0f;
        for (int c = firstClass; c < rows.cols; ++c) {
            if (p[c] > bestScore) {  // false for NaN
                bestScore = p[c];
                best = c - firstClass;
            }
        }
        const float score = multiplyObjectness ? p[4] * bestScore : bestScore;
        if (best < 0 || !(score >= scoreThreshold) || !std::isfinite(score)) continue;
        const cv::Rect2f box = geometry.toImageRect(p[0] * coordScale, p[1] * coordScale,
                                                    p[2] * coordScale, p[3] * coordScale);
        if (box.width <= 0.0f || box.height <= 0.0f) continue;
        out.push_back({box, score, best});
    }
    return out;
}

std::vector<YoloCandidate> suppressNonMaxima(const std::vector<YoloCandidate>& candidates,
                                             float scoreThreshold, float nmsThreshold) {
    std::map<int, std::vector<std::size_t>> byClass;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        byClass[candidates[i].classId].push_back(i);
    }
    std::vector<YoloCandidate> kept;
    for (const auto& [classId, members] : byClass) {
        std::vector<cv::Rect2d> boxes;
        std::vector<float> scores;
        for (const std::size_t i : members) {
            boxes.emplace_back(candidates[i].box);
            scores.push_back(candidates[i].score);
        }
        std::vector<int> keep;
        cv::dnn::NMSBoxes(boxes, scores, scoreThreshold, nmsThreshold, keep);
        for (const int k : keep) kept.push_back(candidates[members[static_cast<std::size_t>(k)]]);
    }
    std::stable_sort(kept.begin(), kept.end(), [](const YoloCandidate& a, const YoloCandidate& b) {
        return a.score > b.score;
    });
    return kept;
}

}  // namespace lasergrasp::core
