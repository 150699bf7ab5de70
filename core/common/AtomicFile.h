#pragma once

#include <string>

namespace lasergrasp::core {

/// The temporary name beside `path` that writeFileAtomically() uses: same folder, so that the
/// final rename stays within one file system and is atomic.
std::string temporaryPathFor(const std::string& path);

/// Writes `bytes` to `path` so that a reader (or a crash) sees the old file or the new one, never
/// a part: the bytes go to temporaryPathFor(path), are flushed to disk, and the file is renamed
/// over `path`. Throws std::runtime_error "PATH: cannot write the file" or "PATH: cannot replace
/// the file"; the temporary file is removed on failure.
void writeFileAtomically(const std::string& path, const std::string& bytes);

/// Finishes an atomic write done by a library that writes files itself (e.g. PCL): flushes the
/// complete file `tmp` to disk and renames it over `path`, which must be in the same folder.
/// Throws std::runtime_error "PATH: cannot replace the file" and removes `tmp` on failure.
void replaceFileAtomically(const std::string& tmp, const std::string& path);

/// Keeps every other writer out of a folder while it lives, across threads and processes: an
/// exclusive POSIX flock() on `folder/.lock` (the standard library has no file lock, and the
/// project needs nothing more). Two saves into one folder would delete each other's files.
class FolderWriteLock {
public:
    /// Takes the lock without waiting; throws std::runtime_error "another save into FOLDER is in
    /// progress" when another writer holds it, "FOLDER: cannot lock the folder (why)" else.
    explicit FolderWriteLock(const std::string& folder);
    ~FolderWriteLock();
    FolderWriteLock(const FolderWriteLock&) = delete;
    FolderWriteLock& operator=(const FolderWriteLock&) = delete;

    /// The lock file's name in the folder, which readers and cleaners leave alone.
    static constexpr const char* kFileName = ".lock";

private:
    int fd_ = -1;
};

}  // namespace lasergrasp::core
