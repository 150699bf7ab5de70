#include "support/TestData.h"

#include <filesystem>

#ifndef LASERGRASP_SHARED_DATA
#define LASERGRASP_SHARED_DATA "../shared/data"
#endif
#ifndef LASERGRASP_SOURCE_DIR
#define LASERGRASP_SOURCE_DIR "."
#endif

namespace lasergrasp::test {

std::string sharedDataPath(const std::string& relative) {
    const char* env = std::getenv("LASERGRASP_SHARED_DATA");
    const std::filesystem::path root = env && *env ? env : LASERGRASP_SHARED_DATA;
    return (root / relative).lexically_normal().string();
}

bool hasSharedData(const std::string& relative) {
    return std::filesystem::exists(sharedDataPath(relative));
}

std::string sourcePath(const std::string& relative) {
    return (std::filesystem::path(LASERGRASP_SOURCE_DIR) / relative).lexically_normal().string();
}

}  // namespace lasergrasp::test
