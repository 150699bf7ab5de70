#include "common/AtomicFile.h"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace lasergrasp::core {

namespace {

/// Flushes a file's data to the disk. Without it the rename can reach the disk before the data
/// does, and a power cut leaves an empty file under the final name.
bool syncFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool synced = ::fsync(fd) == 0;
    return ::close(fd) == 0 && synced;
}

/// Makes a rename in `dir` durable, so that files renamed before a later one (a library's
/// clouds before its metadata) are on disk first. Best effort: some file systems refuse to sync
/// a folder, and the rename itself has already succeeded.
void syncFolder(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

std::string temporaryPathFor(const std::string& path) {
    return path + ".tmp";
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
    const std::string tmp = temporaryPathFor(path);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(path + ": cannot write the file");
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        written += static_cast<std::size_t>(n);
    }
    const bool complete = written == bytes.size() && ::fsync(fd) == 0;
    if (::close(fd) != 0 || !complete) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write the file");
    }
    replaceFileAtomically(tmp, path);
}

void replaceFileAtomically(const std::string& tmp, const std::string& path) {
    if (!syncFile(tmp) || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot replace the file");
    }
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    syncFolder(parent.empty() ? "." : parent.string());
}

FolderWriteLock::FolderWriteLock(const std::string& folder) {
    const std::string path = (std::filesystem::path(folder) / kFileName).string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        throw std::runtime_error(folder + ": cannot lock the folder (" +
                                 std::generic_category().message(errno) + ")");
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        ::close(fd_);
        fd_ = -1;
        if (error == EWOULDBLOCK) {
            throw std::runtime_error("another save into " + folder + " is in progress");
        }
        throw std::runtime_error(folder + ": cannot lock the folder (" +
                                 std::generic_category().message(error) + ")");
    }
}

FolderWriteLock::~FolderWriteLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace lasergrasp::core
