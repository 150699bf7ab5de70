#pragma once

#include <map>
#include <memory>
#include <utility>

#include <opencv2/core.hpp>

#include "pipeline/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"

namespace lasergrasp::test {

/// Image pixels of the demo scene (as in the screenshot tests): the cup's body, and the table
/// between the banana and the mouse, inside no object's box.
inline const cv::Point2f kDemoCup(175, 165);
inline const cv::Point2f kDemoTable(330, 290);

/// The real pipeline's result for the last of `frames` frames of the demo scene (seed 1, not
/// paced) with the laser aimed at `aim`: enough frames for the lock's dwell. Computed once per
/// aim and test run, since each costs about a second on two cores.
inline core::FrameResultPtr demoResult(const cv::Point2f& aim, int frames = 12) {
    static std::map<std::pair<float, float>, core::FrameResultPtr> cache;
    const auto key = std::make_pair(aim.x, aim.y);
    if (const auto found = cache.find(key); found != cache.end()) return found->second;
    core::ParameterSet params;
    params.set("sim.seed", 1);
    core::SimulatedSource source(core::demoScene(), params, /*realtime=*/false);
    source.aimLaserAt(aim);
    core::Pipeline pipeline(params);
    core::FrameResultPtr result;
    for (int i = 0; i < frames; ++i) {
        auto frame = source.grab();
        if (!frame) break;
        result = std::make_shared<const core::FrameResult>(
            pipeline.process(std::make_shared<const core::Frame>(std::move(*frame))));
    }
    cache[key] = result;
    return result;
}

}  // namespace lasergrasp::test
