#pragma once
/// @file AtomicFile.h
/// @brief Write-then-rename, so a failed or interrupted write never leaves a
/// half-written output under the user's file name.

#include <string>

namespace softvdb {

class AtomicFile
{
public:
    /// Picks a temporary name beside `path` (same folder, so the rename is
    /// atomic). Throws IoError when the folder does not exist.
    explicit AtomicFile(std::string path);
    /// Removes the temporary file unless commit() succeeded.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return mPath; }
    /// Where to write.
    const std::string& tempPath() const { return mTempPath; }
    /// Renames the temporary file to path(). Throws IoError.
    void commit();

private:
    std::string mPath, mTempPath;
    bool mCommitted = false;
    int mSlot = -1;  // in the registry removeTemporaryFiles() reads
};

/// Unlinks every temporary file of a live AtomicFile. Async-signal-safe: for
/// a SIGINT/SIGTERM handler, so an interrupted run leaves nothing behind.
void removeTemporaryFiles() noexcept;

} // namespace softvdb
