#include "eval/FootageEvaluation.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/Percentiles.h"
#include "runtime/Pipeline.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    std::string field;
    while (std::getline(in, field, ',')) fields.push_back(field);
    return fields;
}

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

std::map<std::uint64_t, LaserLabel> readLaserLabels(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file.string() + ": cannot read the labels");
    std::string line;
    if (!std::getline(in, line) || line.rfind("frame,visible,x,y", 0) != 0) {
        throw std::runtime_error(file.string() + ": the first line must be frame,visible,x,y");
    }
    std::map<std::uint64_t, LaserLabel> labels;
    for (int number = 2; std::getline(in, line); ++number) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        const auto fields = splitCsv(line);
        try {
            if (fields.size() < 4) throw std::invalid_argument("too few fields");
            LaserLabel label;
            label.visible = std::stoi(fields[1]) != 0;
            label.pixel = {label.visible ? std::stof(fields[2]) : 0.0f,
                           label.visible ? std::stof(fields[3]) : 0.0f};
            if (fields.size() > 4 && !fields[4].empty()) label.object = std::stoi(fields[4]);
            labels[std::stoull(fields[0])] = label;
        } catch (const std::exception&) {
            throw std::runtime_error(file.string() + ", line " + std::to_string(number) +
                                     ": expected frame,visible,x,y[,object], got '" + line + "'");
        }
    }
    return labels;
}

void writeLaserLabels(const fs::path& file, const std::map<std::uint64_t, LaserLabel>& labels) {
    std::ofstream out(file);
    out << "frame,visible,x,y,object\n";
    for (const auto& [frame, label] : labels) {
        out << frame << ',' << (label.visible ? 1 : 0) << ',' << label.pixel.x << ','
            << label.pixel.y << ',' << (label.object ? std::to_string(*label.object) : "") << '\n';
    }
    if (!out) throw std::runtime_error(file.string() + ": cannot write the labels");
}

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
