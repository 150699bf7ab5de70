#pragma once

#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>

#include "runtime/FrameResult.h"

namespace lasergrasp::core {

/// Writes `folder`/session.json: the app's version, the source, the parameters (a parameter
/// file's JSON, as ParameterSet::toJson gives) and the folder's layout. Throws
/// std::runtime_error naming the file when it cannot.
void writeSessionFile(const std::filesystem::path& folder, const std::string& source,
                      const std::string& parametersJson);

/// One frame of a session as a line of events.jsonl: the frame, the laser detection, the lock
/// state and its events, the status. Two runs of the same frames give the same lines.
std::string frameEventLine(const FrameResult& result);

/// A session's events.jsonl: one line per processed frame and per user command (aims, teach,
/// execute, stop), appended as they happen. Any thread.
class EventLog {
public:
    /// Creates or truncates `file`; throws std::runtime_error naming it when it cannot.
    explicit EventLog(const std::filesystem::path& file);

    void frame(const FrameResult& result);
    /// A command the user gave, e.g. command("aim", "{\"x\":320,\"y\":240}").
    void command(const std::string& name, const std::string& detailsJson = "{}");

private:
    std::mutex mutex_;
    std::ofstream out_;
};

}  // namespace lasergrasp::core
