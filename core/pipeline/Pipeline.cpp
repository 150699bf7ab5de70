#include "pipeline/Pipeline.h"

#include <chrono>
#include <cmath>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cloud/DepthToCloud.h"

namespace lasergrasp::core {

namespace {

/// Runs one stage and records its time in the result.
template <typename F>
auto timed(FrameResult& result, const char* stage, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    auto value = f();
    result.timings.push_back(
        {stage, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count()});
    return value;
}

std::size_t countValid(const CloudXYZRGB& cloud) {
    std::size_t n = 0;
    for (const auto& p : cloud.points) n += std::isfinite(p.z) ? 1 : 0;
    return n;
}

}  // namespace

FrameResult Pipeline::process(const FramePtr& frame) {
    FrameResult result;
    result.frame = frame;
    if (!frame || !frame->isValid()) {
        result.error = "the frame has no colour or depth image of the camera's size";
        return result;
    }
    result.cloud = timed(result, "cloud", [&] {
        return depthToCloud(*frame, params_.getInt("cloud.display_stride"));
    });
    const std::size_t valid = countValid(*result.cloud);
    result.status = valid == 0 ? "no valid depth in this frame"
                               : "cloud: " + std::to_string(valid) + " points";
    return result;
}

}  // namespace lasergrasp::core
