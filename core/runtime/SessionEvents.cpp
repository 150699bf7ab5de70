#include "runtime/SessionEvents.h"

#include <nlohmann/json.hpp>

#include "lasergrasp/Version.h"

namespace lasergrasp::core {

namespace {

nlohmann::json boxJson(const cv::Rect2f& box) {
    return {box.x, box.y, box.width, box.height};
}

}  // namespace

void writeSessionFile(const std::filesystem::path& folder, const std::string& source,
                      const std::string& parametersJson) {
    const nlohmann::json session = {
        {"app", std::string("lasergrasp ") + kVersion},
        {"source", source},
        {"parameters", nlohmann::json::parse(parametersJson, nullptr, false)},
        {"layout", "TUM RGB-D (rgb.txt, depth.txt, associations.txt, intrinsics.json)"}};
    std::ofstream out(folder / "session.json");
    out << session.dump(2) << '\n';
    if (!out) throw std::runtime_error((folder / "session.json").string() + ": cannot write");
}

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
