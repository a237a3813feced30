#pragma once
/// @file AtomicFile.h
/// @brief Durable write-then-rename, so a failed, interrupted or crashed
/// write never leaves a partial output under the user's file name.
///
/// The content goes to `NAME.tmp-HOST-PID-N` in the target's folder. commit()
/// flushes it to disk (fsync), renames it to NAME, and flushes the folder
/// (fsync), so after a crash or power loss a file under a final name is
/// either absent or whole. Temporaries of NAME left by a process of this
/// host that no longer runs (killed with SIGKILL, a node reboot) are removed
/// when a new AtomicFile for NAME is made.

#include <string>

namespace softvdb {

class AtomicFile
{
public:
    /// Picks a temporary name beside `path` (same folder, so the rename is
    /// atomic) and removes stale temporaries of `path`. Throws IoError when
    /// the folder does not exist or `path` is a folder.
    explicit AtomicFile(std::string path);
    /// Removes the temporary file unless commit() succeeded.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return mPath; }
    /// Where to write.
    const std::string& tempPath() const { return mTempPath; }
    /// fsync the temporary file, rename it to path(), fsync the folder.
    /// Throws IoError (the temporary file is then removed).
    void commit();

private:
    std::string mPath, mTempPath;
    bool mCommitted = false;
    int mSlot = -1;  // in the registry removeTemporaryFiles() reads
};

/// This host's name as temporary names carry it (characters other than
/// letters, digits, '.' and '_' replaced by '_').
const std::string& temporaryHostTag();

/// Unlinks every temporary file of a live AtomicFile. Async-signal-safe: for
/// a SIGINT/SIGTERM handler, so an interrupted run leaves nothing behind.
void removeTemporaryFiles() noexcept;

} // namespace softvdb
