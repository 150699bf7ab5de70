#include "sensor/CameraIntrinsics.h"

namespace lasergrasp::core {

CameraIntrinsics CameraIntrinsics::nominal(int width, int height) {
    CameraIntrinsics c;
    const double scale = double(width) / double(c.width);
    c.fx *= scale;
    c.fy *= scale;
    c.width = width;
    c.height = height;
    c.cx = (width - 1) / 2.0;
    c.cy = (height - 1) / 2.0;
    return c;
}

Eigen::Vector2d CameraIntrinsics::project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d CameraIntrinsics::unproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
}

bool CameraIntrinsics::contains(double u, double v) const {
    return u >= 0.0 && v >= 0.0 && u < width && v < height;
}

Eigen::Vector3d CameraIntrinsics::rayDirection(double u, double v) const {
    return unproject(u, v, 1.0).normalized();
}

}  // namespace lasergrasp::core
