#pragma once

#include <string>

namespace lasergrasp::core {

/// The folder that holds resources/ ($LASERGRASP_ROOT, else the source tree it was built from).
std::string repositoryRoot();

/// A path as given when absolute or existing from the working directory, else relative to
/// repositoryRoot() (so "resources/..." works from any working directory).
std::string resolveResourcePath(const std::string& path);

}  // namespace lasergrasp::core
