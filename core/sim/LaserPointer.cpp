#include "sim/LaserPointer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lasergrasp::core {

namespace {

constexpr double kMinCoreRadiusPx = 1.0;  ///< a real dot never shrinks below ~2 px across

/// The ideal depth at the pixel nearest to (u, v), NaN when there is none.
float depthNear(const cv::Mat& depth, double u, double v) {
    if (depth.empty() || depth.type() != CV_32FC1) return std::numeric_limits<float>::quiet_NaN();
    const int x = std::clamp(int(std::lround(u)), 0, depth.cols - 1);
    const int y = std::clamp(int(std::lround(v)), 0, depth.rows - 1);
    return depth.at<float>(y, x);
}

}  // namespace

LaserSettings LaserSettings::fromParameters(const ParameterSet& params) {
    LaserSettings s;
    s.enabled = params.get(param::sim_laser_enabled);
    s.tremorDeg = params.get(param::sim_laser_tremor_deg);
    s.spotRadiusMm = params.get(param::sim_laser_spot_radius_mm);
    s.divergenceMrad = params.get(param::sim_laser_divergence_mrad);
    s.power = params.get(param::sim_laser_power);
    s.wavelength = params.get(param::sim_laser_color) == "green" ? LaserWavelength::Green532
                                                                 : LaserWavelength::Red650;
    s.coreGain = params.get(param::sim_laser_core_gain);
    s.haloGain = params.get(param::sim_laser_halo_gain);
    s.crossTalk = params.get(param::sim_laser_cross_talk);
    return s;
}

DotLight DotLight::of(const LaserSettings& settings) {
    // Shares of a colour filter array's other channels, B G R: at 650 nm green passes a little
    // more than blue; at 532 nm both pass little. Chosen so that a red dot of power 1 keeps a
    // white core, and a green one at power 1 lifts blue and red to 180-240 without clipping
    // them, as the real green footage of issue 20 showed.
    const bool green = settings.wavelength == LaserWavelength::Green532;
    cv::Vec3d response = green ? cv::Vec3d(0.06, 1.0, 0.05) : cv::Vec3d(0.094, 0.13, 1.0);
    for (int c = 0; c < 3; ++c) {
        if (c != (green ? 1 : 2)) response[c] = std::min(1.0, response[c] * settings.crossTalk);
    }
    return {settings.power, settings.coreGain, settings.haloGain, response};
}

LaserPointer::LaserPointer(const Scene& scene)
    : originWorld_(scene.laserOriginWorld),
      worldFromCamera_(scene.worldFromCamera),
      cameraFromWorld_(scene.worldFromCamera.inverse()),
      caster_(scene) {}

std::optional<Eigen::Vector3d> LaserPointer::targetAtPixel(const CameraIntrinsics& intrinsics,
                                                           const cv::Mat& idealDepth,
                                                           const cv::Point2f& pixel) const {
    if (!intrinsics.contains(pixel.x, pixel.y)) return std::nullopt;
    const float z = depthNear(idealDepth, pixel.x, pixel.y);
    if (std::isfinite(z) && z > 0.0f) {
        return worldFromCamera_ * intrinsics.unproject(pixel.x, pixel.y, z);
    }
    const Eigen::Vector3d origin = worldFromCamera_.translation();
    const Eigen::Vector3d ray =
        worldFromCamera_.linear() * intrinsics.rayDirection(pixel.x, pixel.y);
    if (std::abs(ray.z()) < 1e-9) return std::nullopt;
    const double t = -origin.z() / ray.z();
    if (!(t > 0.0)) return std::nullopt;
    return origin + t * ray;
}

LaserShot LaserPointer::shine(const LaserAim& aim, const Eigen::Vector2d& tremorRad,
                              const LaserSettings& settings, const CameraIntrinsics& intrinsics,
                              const cv::Mat& idealDepth) const {
    LaserShot shot;
    if (!settings.enabled || !aim.on) return shot;
    Eigen::Vector3d direction = aim.targetWorld - originWorld_;
    const double length = direction.norm();
    if (!(length > 1e-9) || !std::isfinite(length)) return shot;
    direction /= length;
    Eigen::Vector3d side = direction.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = direction.cross(Eigen::Vector3d::UnitX());
    side.normalize();
    const Eigen::Vector3d up = side.cross(direction);
    direction =
        (direction + std::tan(tremorRad.x()) * side + std::tan(tremorRad.y()) * up).normalized();

    const auto hit = caster_.cast(originWorld_, direction);
    if (!hit) return shot;
    LaserTruth& truth = shot.truth;
    truth.on = true;
    truth.hitObjectId = hit->objectId;
    truth.hitsTable = hit->table;
    truth.hitPointCamera = cameraFromWorld_ * hit->pointWorld;
    const Eigen::Vector3d& p = truth.hitPointCamera;
    if (p.z() <= 1e-6) return shot;  // behind the camera: no pixel
    const Eigen::Vector2d pixel = intrinsics.project(p);
    truth.pixel = cv::Point2f(float(pixel.x()), float(pixel.y()));
    const double radiusM = 1e-3 * (settings.spotRadiusMm + settings.divergenceMrad * hit->distance);
    shot.spotRadiusPx = std::max(kMinCoreRadiusPx, intrinsics.fx * radiusM / p.z());
    if (!intrinsics.contains(pixel.x(), pixel.y())) return shot;
    // Occluded when the camera sees a nearer surface there; the tolerance absorbs the pixel's
    // footprint on slanted surfaces. NaN (nothing seen, at a silhouette) hides nothing.
    const double tolerance = 0.005 + 0.01 * p.z();
    const float seen = depthNear(idealDepth, pixel.x(), pixel.y());
    truth.visible = !(seen < p.z() - tolerance);
    return shot;
}

double LaserPointer::drawDot(cv::Mat& colorBgr, const cv::Point2f& centre, double coreRadiusPx,
                             double power) {
    DotLight light = DotLight::of(LaserSettings::fromParameters(ParameterSet()));
    light.power = power;
    return drawDot(colorBgr, centre, coreRadiusPx, light);
}

double LaserPointer::drawDot(cv::Mat& colorBgr, const cv::Point2f& centre, double coreRadiusPx,
                             const DotLight& light) {
    if (colorBgr.empty() || colorBgr.type() != CV_8UC3) return 0.0;
    if (!(coreRadiusPx > 0.0) || !std::isfinite(coreRadiusPx) || !(light.power > 0.0)) return 0.0;
    if (!std::isfinite(centre.x) || !std::isfinite(centre.y)) return 0.0;
    const double r = coreRadiusPx;
    const double haloSigma = 1.5 * r + 0.8;
    const double reach = r + 3.5 * haloSigma;
    const double cx = centre.x;
    const double cy = centre.y;
    // Clamped in floating point first: a centre far outside the image must not overflow an int.
    auto span = [reach](double c, int size, int& lo, int& hi) {
        lo = int(std::clamp(std::floor(c - reach), 0.0, double(size)));
        hi = int(std::clamp(std::ceil(c + reach), -1.0, size - 1.0));
    };
    int x0, x1, y0, y1;
    span(cx, colorBgr.cols, x0, x1);
    span(cy, colorBgr.rows, y0, y1);
    const double gain = 255.0 * light.power;
    int mostAdded = 0;
    for (int y = y0; y <= y1; ++y) {
        auto* row = colorBgr.ptr<cv::Vec3b>(y);
        for (int x = x0; x <= x1; ++x) {
            const double d = std::hypot(x - cx, y - cy);
            const double core = std::clamp(r + 0.5 - d, 0.0, 1.0);
            const double halo = std::exp(-0.5 * (d / haloSigma) * (d / haloSigma));
            const double added = gain * (light.coreGain * core + light.haloGain * halo);
            cv::Vec3b& px = row[x];
            const int before = px[0] + px[1] + px[2];
            for (int c = 0; c < 3; ++c)
                px[c] = cv::saturate_cast<uchar>(px[c] + light.response[c] * added);
            mostAdded = std::max(mostAdded, px[0] + px[1] + px[2] - before);
        }
    }
    return double(mostAdded);
}

}  // namespace lasergrasp::core
