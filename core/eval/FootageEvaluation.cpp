#include "eval/FootageEvaluation.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "common/Percentiles.h"
#include "runtime/Pipeline.h"

namespace lasergrasp::core {

namespace {

double stageMs(const FrameResult& r, const std::string& stage) {
    for (const auto& t : r.timings) {
        if (t.stage == stage) return t.ms;
    }
    return 0.0;
}

double ratio(int a, int b) {
    return b > 0 ? double(a) / double(b) : 0.0;
}

}  // namespace

std::string FootageScore::toJson() const {
    const nlohmann::json j = {{"source", source},
                              {"frames", frames},
                              {"labelled", labelled},
                              {"visible", visible},
                              {"dotless", dotless},
                              {"detections", detections},
                              {"laser_recall", ratio(hits4, visible)},
                              {"laser_precision", ratio(hits4, detections)},
                              {"laser_recall_8px", ratio(hits8, visible)},
                              {"laser_precision_8px", ratio(hits8, detections)},
                              {"fp_rate", ratio(falseOnDotless, dotless)},
                              {"px_error_p50", percentile(pxErrors, 50)},
                              {"ms_per_frame_p50", percentile(msPerFrame, 50)},
                              {"ms_per_frame_p95", percentile(msPerFrame, 95)},
                              {"error", error}};
    return j.dump(2);
}

FootageScore evaluateFootage(FrameSource& source, const std::map<std::uint64_t, LaserLabel>& labels,
                             const ParameterSet& params) {
    FootageScore score;
    score.source = source.name();
    Pipeline pipeline(params);
    while (const auto frame = source.grab()) {
        ++score.frames;
        const FrameResult r = pipeline.process(std::make_shared<const Frame>(*frame));
        score.msPerFrame.push_back(stageMs(r, "preprocess") + stageMs(r, "laser"));
        const auto label = labels.find(frame->sequence);
        if (label == labels.end()) continue;
        ++score.labelled;
        const auto& laser = r.detections.laser;
        score.detections += laser ? 1 : 0;
        if (!label->second.visible) {
            ++score.dotless;
            score.falseOnDotless += laser ? 1 : 0;
            continue;
        }
        ++score.visible;
        if (!laser) continue;
        const cv::Point2f d = laser->centre() - label->second.pixel;
        const double error = std::hypot(d.x, d.y);
        score.pxErrors.push_back(error);
        score.hits4 += error <= 4.0 ? 1 : 0;
        score.hits8 += error <= 8.0 ? 1 : 0;
    }
    score.error = source.lastError();
    return score;
}

}  // namespace lasergrasp::core
