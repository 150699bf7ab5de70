#include "io/FolderFiles.h"

#include <algorithm>

#include "io/SourceError.h"

namespace lasergrasp::core {

namespace fs = std::filesystem;

void requireFolder(const fs::path& folder) {
    std::error_code error;
    if (!fs::is_directory(folder, error)) {
        throw SourceError(folder.string() + ": " +
                          (fs::exists(folder, error) ? "not a folder" : "no such folder"));
    }
}

std::vector<fs::path> sortedFiles(const fs::path& folder, bool (*keep)(const fs::path&)) {
    requireFolder(folder);
    std::error_code error;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder, error)) {
        if (entry.is_regular_file(error) && keep(entry.path())) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace lasergrasp::core
