#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace lasergrasp::fuzz {

/// A folder of this process's own in the system's temporary folder, made on first use and
/// removed at exit: loaders that take only a path read the fuzzer's input from there.
const std::filesystem::path& scratchFolder();

/// Writes `size` bytes of `data` to scratchFolder()/name (replacing it); returns its path.
std::string writeScratchFile(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace lasergrasp::fuzz
