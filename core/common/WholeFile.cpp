#include "common/WholeFile.h"

#include "common/InputLimits.h"

#include <fstream>
#include <sstream>

namespace lasergrasp::core {

namespace fs = std::filesystem;

namespace {

/// What `path` is when it is not a regular file, for the message.
std::string kindOfEntry(const fs::file_status& status) {
    switch (status.type()) {
        case fs::file_type::not_found:
            return "missing";
        case fs::file_type::directory:
            return "a folder, not a file";
        case fs::file_type::fifo:
            return "a FIFO, not a file";
        case fs::file_type::socket:
            return "a socket, not a file";
        case fs::file_type::block:
        case fs::file_type::character:
            return "a device, not a file";
        default:
            return "not a regular file";
    }
}

}  // namespace

std::string readWholeFile(const fs::path& path) {
    return readWholeFile(path, inputLimits().textFileBytes());
}

std::string readWholeFile(const fs::path& path, std::uintmax_t maxBytes) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec && status.type() != fs::file_type::not_found)
        throw WholeFileError("cannot be read (" + ec.message() + ")");
    if (!fs::is_regular_file(status)) throw WholeFileError(kindOfEntry(status));
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > maxBytes) {
        throw WholeFileError("too large (" + std::to_string(size >> 20) + " MiB; the limit is " +
                             std::to_string(maxBytes >> 20) + " MiB)");
    }
    std::ifstream in(path, std::ios::binary);
    std::ostringstream content;
    if (in) content << in.rdbuf();
    if (!in || in.bad()) throw WholeFileError("cannot read the file");
    return content.str();
}

}  // namespace lasergrasp::core
