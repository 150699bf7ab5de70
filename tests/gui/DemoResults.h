#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <tuple>
#include <utility>

#include <opencv2/core.hpp>

#include "pose/TemplateCapture.h"
#include "runtime/Pipeline.h"
#include "sim/SceneLoader.h"
#include "sim/SimulatedSource.h"
#include "sim/SimulatedTurntable.h"

namespace lasergrasp::test {

/// Image pixels of the demo scene (as in the screenshot tests): the cup's body, and the table
/// between the banana and the mouse, inside no object's box.
inline const cv::Point2f kDemoCup(175, 165);
inline const cv::Point2f kDemoTable(330, 290);

/// The parameters of the demo results: defaults with seed 1.
inline core::ParameterSet demoParameters() {
    core::ParameterSet params;
    params.set(core::param::sim_seed, 1);
    return params;
}

/// The id of the demo scene's cup.
inline int demoCupId() {
    const core::Scene scene = core::demoScene();
    return std::find_if(scene.objects.begin(), scene.objects.end(),
                        [](const auto& o) { return o.kind == core::ObjectKind::Cup; })
        ->id;
}

/// A library of `k` views of the demo scene's cup captured on the simulated turntable (seed 1),
/// as the template panel and `lasergrasp-cli capture-templates` capture it. Once per k and run.
inline std::shared_ptr<const core::TemplateLibrary> demoCupLibrary(int k = 6) {
    static std::map<int, std::shared_ptr<const core::TemplateLibrary>> cache;
    if (const auto found = cache.find(k); found != cache.end()) return found->second;
    const core::ParameterSet params = demoParameters();
    core::SimulatedTurntable turntable(core::demoScene(), demoCupId(), params);
    auto library = std::make_shared<const core::TemplateLibrary>(
        core::captureTemplates(turntable, "cup", core::ObjectKind::Cup, k, params));
    cache[k] = library;
    return library;
}

/// One run of the real pipeline on the demo scene: the result for its last frame, and that frame's
/// ground truth (which the result's frame does not carry: only the simulation knows it).
struct DemoRun {
    core::FrameResultPtr result;
    core::GroundTruth truth;
};

/// The real pipeline's run over `frames` frames of the demo scene (seed 1, not paced) with the
/// laser aimed at `aim`, with `library` in the pose stage when given: enough frames for the lock's
/// dwell. Computed once per aim, library and test run, since each costs about a second on two
/// cores.
inline const DemoRun& demoRun(
    const cv::Point2f& aim, int frames = 12,
    const std::shared_ptr<const core::TemplateLibrary>& library = nullptr) {
    static std::map<std::tuple<float, float, int, const void*>, DemoRun> cache;
    const auto key = std::make_tuple(aim.x, aim.y, frames, static_cast<const void*>(library.get()));
    if (const auto found = cache.find(key); found != cache.end()) return found->second;
    const core::ParameterSet params = demoParameters();
    core::SimulatedSource source(core::demoScene(), params, /*realtime=*/false);
    source.aimLaserAt(aim);
    core::Pipeline pipeline(params);
    if (library) pipeline.addTemplateLibrary(library);
    DemoRun run;
    for (int i = 0; i < frames; ++i) {
        auto simulated = source.grabWithTruth();
        if (!simulated) break;
        run.result = std::make_shared<const core::FrameResult>(
            pipeline.process(std::make_shared<const core::Frame>(std::move(simulated->frame))));
        run.truth = std::move(simulated->truth);
    }
    return cache[key] = std::move(run);
}

/// The real pipeline's result for the last of `frames` frames of the demo scene (see demoRun()).
inline core::FrameResultPtr demoResult(
    const cv::Point2f& aim, int frames = 12,
    const std::shared_ptr<const core::TemplateLibrary>& library = nullptr) {
    return demoRun(aim, frames, library).result;
}

/// The ground truth of that last frame.
inline const core::GroundTruth& demoTruth(
    const cv::Point2f& aim, int frames = 12,
    const std::shared_ptr<const core::TemplateLibrary>& library = nullptr) {
    return demoRun(aim, frames, library).truth;
}

/// The demo result with the laser on the cup and the cup's 6-view library in the pose stage.
inline core::FrameResultPtr demoPoseResult() {
    return demoResult(kDemoCup, 12, demoCupLibrary());
}

}  // namespace lasergrasp::test
