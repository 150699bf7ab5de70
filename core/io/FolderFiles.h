#pragma once

#include <filesystem>
#include <vector>

namespace lasergrasp::core {

/// Throws SourceError unless `folder` is an existing folder ("no such folder", "not a folder").
void requireFolder(const std::filesystem::path& folder);
/// Files of `folder` that `keep` accepts, sorted by name; throws SourceError when the folder
/// is missing or not a folder.
std::vector<std::filesystem::path> sortedFiles(const std::filesystem::path& folder,
                                               bool (*keep)(const std::filesystem::path&));

}  // namespace lasergrasp::core
