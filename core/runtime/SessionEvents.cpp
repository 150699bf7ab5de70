#include "runtime/SessionEvents.h"

#include <nlohmann/json.hpp>

namespace lasergrasp::core {

namespace {

nlohmann::json boxJson(const cv::Rect2f& box) {
    return {box.x, box.y, box.width, box.height};
}

}  // namespace

std::string frameEventLine(const FrameResult& result) {
    nlohmann::json j;
    j["frame"] = result.frame ? result.frame->sequence : 0;
    j["t"] = result.frame ? result.frame->timestampS : 0.0;
    const auto& laser = result.detections.laser;
    j["laser"] = laser ? nlohmann::json{{"x", laser->centre().x},
                                        {"y", laser->centre().y},
                                        {"score", laser->score}}
                       : nlohmann::json(nullptr);
    const LockState& lock = result.lock;
    j["lock"] = {{"locked", lock.locked},
                 {"box", lock.target ? boxJson(lock.target->box) : nlohmann::json(nullptr)},
                 {"dwell", lock.dwell}};
    nlohmann::json events = nlohmann::json::array();
    for (LockEvent e : lock.events) events.push_back(lockEventName(e));
    j["events"] = events;
    j["status"] = result.status;
    if (!result.ok()) j["error"] = result.error;
    return j.dump();
}

EventLog::EventLog(const std::filesystem::path& file) : out_(file) {
    if (!out_) throw std::runtime_error(file.string() + ": cannot write the file");
}

void EventLog::frame(const FrameResult& result) {
    const std::string line = frameEventLine(result);
    std::lock_guard<std::mutex> lock(mutex_);
    out_ << line << '\n';
    out_.flush();
}

void EventLog::command(const std::string& name, const std::string& detailsJson) {
    nlohmann::json j = {{"command", name}};
    const nlohmann::json details = nlohmann::json::parse(detailsJson, nullptr, false);
    if (!details.is_discarded()) j["details"] = details;
    std::lock_guard<std::mutex> lock(mutex_);
    out_ << j.dump() << '\n';
    out_.flush();
}

}  // namespace lasergrasp::core
