#pragma once

#include <string>

namespace lasergrasp::core {

/// The folder that holds resources/ ($LASERGRASP_ROOT, else the source tree it was built from).
std::string repositoryRoot();

/// A path as given when absolute or existing from the working directory, else relative to
/// repositoryRoot() (so "resources/..." works from any working directory).
std::string resolveResourcePath(const std::string& path);

/// The folder of third-party data: $LASERGRASP_SHARED_DATA when set, else
/// <repositoryRoot>/../shared/data.
std::string sharedDataRoot(const std::string& repositoryRoot);

/// Where template libraries live unless pose.library_dir says otherwise:
/// $XDG_DATA_HOME/lasergrasp/templates, else ~/.local/share/lasergrasp/templates.
std::string defaultTemplateDir();

}  // namespace lasergrasp::core
