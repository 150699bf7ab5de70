#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "common/ObjectKind.h"
#include "sensor/Frame.h"

namespace lasergrasp::core {

/// What the simulation knows about one object in one frame.
struct ObjectTruth {
    int id = 0;  ///< scene object id, >= 1 (0 means "no object" everywhere)
    ObjectKind kind = ObjectKind::Ball;
    std::string name;
    Eigen::Isometry3d cameraFromObject = Eigen::Isometry3d::Identity();
    cv::Rect box;           ///< tight 2D box of the visible pixels (empty when not visible)
    int visiblePixels = 0;  ///< pixels of the label image that show this object
};

/// What the simulation knows about the laser dot in one frame.
struct LaserTruth {
    bool on = false;       ///< the pointer is switched on and hits something
    bool visible = false;  ///< the dot is inside the image and not occluded from the camera
    cv::Point2f pixel;     ///< dot centre in the image
    int hitObjectId = 0;   ///< object the ray hits first, 0 when none
    bool hitsTable = false;
    /// The most light the dot adds to one pixel (B + G + R after clipping, before noise): near 0
    /// when it falls inside a clipped highlight, where no camera can see it.
    double addedLevels = 0.0;
    Eigen::Vector3d hitPointCamera = Eigen::Vector3d::Zero();
};

/// Ground truth carried by every simulated frame.
struct GroundTruth {
    std::vector<ObjectTruth> objects;
    LaserTruth laser;
    cv::Mat labels;  ///< CV_16UC1 object id per pixel, 0 = table or background
};

/// A simulated frame with what the simulation knows of it. Only the simulation and the harnesses
/// see the truth: the runtime and its stages get the Frame alone (docs/architecture.md).
struct SimulatedFrame {
    Frame frame;
    GroundTruth truth;
};

/// Pixels of object `id` at least two pixels inside its visible outline (where a laser aimed at
/// the object surely hits it), in row order; empty when the object shows no such pixel.
std::vector<cv::Point> interiorPixels(const GroundTruth& truth, int id);

}  // namespace lasergrasp::core
