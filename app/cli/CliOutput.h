#pragma once

#include <string>

namespace lasergrasp::cli {

/// Writes a JSON report to `path`, or to stdout when `path` is empty or "-"; throws
/// std::runtime_error naming the file when it cannot.
void writeJson(const std::string& json, const std::string& path);

}  // namespace lasergrasp::cli
