#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/ObjectKind.h"

namespace lasergrasp::core {

/// One box found in the image: an object of one of the 8 kinds, or the laser dot.
struct Detection {
    cv::Rect2f box;                  ///< image pixels (x, y, width, height)
    float score = 0.0f;              ///< confidence 0..1
    std::optional<ObjectKind> kind;  ///< the object's kind when known (empty for depth proposals)
    std::string source;      ///< which detector made it ("yolo-fastest", "laser-classic", ...)
    std::string modelLabel;  ///< the model's own class name ("sports ball"), if any
    bool laser = false;      ///< the laser dot rather than an object
    /// The object's own points hold the laser dot (depth proposals: a point near the dot's 3D
    /// point); the lock prefers it to a smaller box the dot merely lies inside.
    bool holdsLaser = false;

    bool isLaser() const { return laser; }
    /// Centre of the box (pixels).
    cv::Point2f centre() const { return (box.tl() + box.br()) * 0.5f; }
    /// "laser", the kind's name, or "object" when the kind is unknown.
    std::string label() const { return laser ? "laser" : kind ? kindName(*kind) : "object"; }
};

/// Everything the detection stage found in one frame, and why it is empty when it is.
struct Detections {
    std::vector<Detection> objects;  ///< object boxes, highest score first
    std::optional<Detection> laser;  ///< the laser dot, when found
    std::string status;              ///< "no laser", "model failed to load: ...", ...
};

}  // namespace lasergrasp::core
