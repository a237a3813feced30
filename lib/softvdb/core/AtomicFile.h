#pragma once
/// @file AtomicFile.h
/// @brief The one way the library creates a file: exclusively, without
/// following symlinks, durably, and renamed into place only when whole, so
/// a shared output folder cannot redirect a write and a failed, interrupted
/// or crashed write never leaves a partial output under the user's name.
///
/// The content goes to a temporary `.softvdb-tmp-HHHHHHHHHHHHHHHH-RRRRRRRR`
/// in the target's folder (H: a hash of the final name, R: random), created
/// with O_CREAT | O_EXCL | O_NOFOLLOW relative to a descriptor of the folder;
/// a name that exists, a planted symlink included, is never opened but
/// replaced by a fresh random one. The name is 38 characters whatever the
/// final name, so any final name the file system allows still fits. The
/// writer holds an exclusive flock(2) on its temporary for its whole life:
/// that lock, not a PID, says the temporary is live, so it holds across PID
/// namespaces (containers) and hosts sharing a folder over NFS.
///
/// commit() flushes the data to disk (fsync), checks that the temporary's
/// name still holds this file, renames it to the final name (replacing a
/// file or a symlink there, never following it), checks the final name
/// holds this file, and flushes the folder (fsync). A new file gets
/// 0666 & ~umask; a regular file of the user's own that it replaces keeps
/// its permission bits. Before the flush, the file's XXH3-64 goes into its
/// extended attribute `user.softvdb.xxh3` (where the file system keeps
/// them), so that a later run can tell the file is still what was written.
///
/// Making an AtomicFile for NAME removes the stale temporaries of NAME: the
/// regular files and symlinks whose names match exactly and whose lock
/// nobody holds (the writer was killed with SIGKILL, or its node was lost).
/// Folders and other files are never touched.

#include <cstddef>
#include <optional>
#include <string>

namespace softvdb {

class AtomicFile
{
public:
    /// Creates the temporary beside `path` (same folder, so the rename is
    /// atomic) and removes stale temporaries of `path`. Throws IoError when
    /// the folder does not exist, `path` is a folder, or the temporary
    /// cannot be created (with the system's reason).
    explicit AtomicFile(std::string path);
    /// Removes the temporary file unless commit() succeeded.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// The final name, as given.
    const std::string& path() const { return mPath; }
    /// The temporary's descriptor, open for reading and writing. Write
    /// through it (or a dup of it); never reopen the file by name.
    int fd() const { return mFd; }
    /// The temporary's name in the folder (for messages and tests).
    const std::string& temporaryName() const { return mTempName; }
    /// Writes all of `data` at the descriptor's offset. Throws IoError
    /// naming path() and the system's reason.
    void write(const void* data, std::size_t size);
    /// fsync the temporary, rename it to path(), fsync the folder. Throws
    /// IoError (the temporary file is then removed).
    void commit();

    /// Asks the system to start writing the dirty pages of the file open on
    /// `fd` to disk now, without waiting, so that commit()'s fsync finds
    /// little left to do: a writer of a large file calls it as it goes, and
    /// the disk works while the writer encodes the rest. Never fails (a file
    /// system without it is flushed whole by fsync, as before).
    static void startWriteBack(int fd) noexcept;

    /// The temporary-name prefix of a final file name `name` (no folder):
    /// `.softvdb-tmp-` and 16 hex digits of its hash, then `-`.
    static std::string temporaryPrefix(const std::string& name);

private:
    void removeTemporary() noexcept;

    std::string mPath, mName, mTempName;
    int mDirFd = -1, mFd = -1;
    bool mCommitted = false;
    int mSlot = -1; // in the registry removeTemporaryFiles() reads
};

/// Unlinks every temporary file of a live AtomicFile. Async-signal-safe: for
/// a signal handler, so an interrupted run leaves nothing behind.
void removeTemporaryFiles() noexcept;

/// Whether the regular file at `path` holds what an AtomicFile wrote there:
/// its content's XXH3-64 equals its `user.softvdb.xxh3` attribute. Nothing
/// where the file system keeps no extended attributes (no way to tell);
/// false where the attribute is missing (another program's file, a copy
/// that dropped it, an older softvdb's) or differs (changed since).
std::optional<bool> holdsWhatWasWritten(const std::string& path);

} // namespace softvdb
