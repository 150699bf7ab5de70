#pragma once

#include <Eigen/Core>

namespace lasergrasp::core {

/// Pinhole intrinsics of a registered RGB-D camera (OpenCV convention: x right, y down, z forward).
struct CameraIntrinsics {
    int width = 640;
    int height = 480;
    double fx = 570.3;  ///< ASUS Xtion / Kinect-like focal length in pixels
    double fy = 570.3;
    double cx = 319.5;
    double cy = 239.5;

    /// A camera of unknown calibration: the default focal length scaled to the width, the
    /// principal point at the image centre (colour-only sources; their 2D stages do not use it).
    static CameraIntrinsics nominal(int width, int height);

    /// Pixel coordinates of a camera-frame point (z > 0).
    Eigen::Vector2d project(const Eigen::Vector3d& pointCamera) const;
    /// Camera-frame point at pixel (u, v) and depth z along the optical axis.
    Eigen::Vector3d unproject(double u, double v, double z) const;
    /// Whether pixel (u, v) lies inside the image.
    bool contains(double u, double v) const;
    /// Unit ray direction through pixel (u, v) in the camera frame.
    Eigen::Vector3d rayDirection(double u, double v) const;
};

}  // namespace lasergrasp::core
