#include "common/Paths.h"

#include <cstdlib>
#include <filesystem>

#ifndef LASERGRASP_SOURCE_DIR
#error "LASERGRASP_SOURCE_DIR must be defined by the build"
#endif

namespace lasergrasp::core {

namespace fs = std::filesystem;

std::string repositoryRoot() {
    const char* env = std::getenv("LASERGRASP_ROOT");
    return env != nullptr && *env != '\0' ? std::string(env) : std::string(LASERGRASP_SOURCE_DIR);
}

std::string resolveResourcePath(const std::string& path) {
    const fs::path p(path);
    if (p.empty() || p.is_absolute() || fs::exists(p)) return path;
    return (fs::path(repositoryRoot()) / p).lexically_normal().string();
}

std::string sharedDataRoot(const std::string& repositoryRoot) {
    const char* env = std::getenv("LASERGRASP_SHARED_DATA");
    if (env != nullptr && *env != '\0') return fs::path(env).lexically_normal().string();
    return (fs::path(repositoryRoot) / ".." / "shared" / "data").lexically_normal().string();
}

std::string defaultTemplateDir() {
    const char* data = std::getenv("XDG_DATA_HOME");
    const char* home = std::getenv("HOME");
    const fs::path base = data != nullptr && *data != '\0'   ? fs::path(data)
                          : home != nullptr && *home != '\0' ? fs::path(home) / ".local" / "share"
                                                             : fs::temp_directory_path();
    return (base / "lasergrasp" / "templates").string();
}

}  // namespace lasergrasp::core
