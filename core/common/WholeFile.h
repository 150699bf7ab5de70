#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace lasergrasp::core {

/// Why readWholeFile() refused a file; what() is the problem only, without the path, so that
/// each loader names the file in its own message style.
class WholeFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The whole content of `path`. Refuses, before opening it, anything but a regular file (opening
/// a FIFO blocks until a writer comes, a directory reads as empty) and a file of more than
/// `maxBytes` (read whole, it would be held two or three times in memory); by default the text
/// file limit in force (io.limits.text_file_mib). Throws WholeFileError.
std::string readWholeFile(const std::filesystem::path& path);
std::string readWholeFile(const std::filesystem::path& path, std::uintmax_t maxBytes);

}  // namespace lasergrasp::core
