#include "softvdb/core/AtomicFile.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Identifiers.h"
#include "softvdb/core/SharedFolder.h"

#include <xxhash.h>

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/xattr.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace softvdb {

namespace {

// Fixed storage, so a signal handler can read it without allocating: the
// folder descriptor and temporary name of each live AtomicFile, published
// with release stores.
constexpr int kSlots = 64;
constexpr std::size_t kNameBytes = 64;
char gNames[kSlots][kNameBytes];
int gDirFds[kSlots];
std::atomic<bool> gClaimed[kSlots]; // the slot belongs to a live AtomicFile
std::atomic<bool> gReady[kSlots];   // and its name is written

int claimSlot(int dirFd, const std::string& name)
{
    if (name.size() >= kNameBytes) return -1;
    for (int i = 0; i < kSlots; ++i) {
        bool expected = false;
        if (!gClaimed[i].compare_exchange_strong(expected, true, std::memory_order_acq_rel)) continue;
        std::memcpy(gNames[i], name.c_str(), name.size() + 1);
        gDirFds[i] = dirFd;
        gReady[i].store(true, std::memory_order_release);
        return i;
    }
    return -1; // more live outputs than slots: only the signal clean-up misses them
}

void releaseSlot(int slot)
{
    if (slot < 0) return;
    gReady[slot].store(false, std::memory_order_release);
    gClaimed[slot].store(false, std::memory_order_release);
}

constexpr std::size_t kRandomDigits = 8;

bool sameFile(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

bool isLowerHex(const std::string& s)
{
    return !s.empty() && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

/// Removes the stale temporaries of `name` in the folder `dirFd`: entries
/// named exactly prefix + 8 hex digits that are symlinks (a temporary is
/// never one: it was planted) or regular files whose writer's lock is free.
void removeStaleTemporaries(int dirFd, const std::string& name)
{
    const std::string prefix = AtomicFile::temporaryPrefix(name);
    const int listFd = ::openat(dirFd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (listFd < 0) return;
    DIR* dir = ::fdopendir(listFd);
    if (!dir) {
        ::close(listFd);
        return;
    }
    while (const dirent* entry = ::readdir(dir)) {
        const std::string entryName = entry->d_name;
        if (entryName.size() != prefix.size() + kRandomDigits || entryName.compare(0, prefix.size(), prefix) != 0
            || !isLowerHex(entryName.substr(prefix.size()))) {
            continue;
        }
        struct stat named;
        if (::fstatat(dirFd, entryName.c_str(), &named, AT_SYMLINK_NOFOLLOW) != 0) continue;
        if (S_ISLNK(named.st_mode)) {
            ::unlinkat(dirFd, entryName.c_str(), 0);
            continue;
        }
        if (!S_ISREG(named.st_mode)) continue;
        // O_NONBLOCK: should the name become a FIFO meanwhile, opening it
        // does not wait for a writer.
        const int fd = ::openat(dirFd, entryName.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
        if (fd < 0) continue;
        struct stat opened;
        if (::fstat(fd, &opened) == 0 && S_ISREG(opened.st_mode) && sameFile(opened, named)
            && ::flock(fd, LOCK_EX | LOCK_NB) == 0) {
            // Nobody writes it. Unlinked while we hold the lock, so a writer
            // that has just created it and waits for its lock sees it gone.
            struct stat again;
            if (::fstatat(dirFd, entryName.c_str(), &again, AT_SYMLINK_NOFOLLOW) == 0 && sameFile(again, opened)) {
                ::unlinkat(dirFd, entryName.c_str(), 0);
            }
        }
        ::close(fd);
    }
    ::closedir(dir);
}

std::string reason(int error) { return std::strerror(error); }

} // namespace

std::string AtomicFile::temporaryPrefix(const std::string& name) { return ".softvdb-tmp-" + stableHashHex(name) + "-"; }

void removeTemporaryFiles() noexcept
{
    for (int i = 0; i < kSlots; ++i) {
        if (gReady[i].load(std::memory_order_acquire)) ::unlinkat(gDirFds[i], gNames[i], 0);
    }
}

AtomicFile::AtomicFile(std::string path)
    : mPath(std::move(path))
{
    if (mPath.empty()) throw IoError("empty output file name");
    const std::size_t slash = mPath.find_last_of('/');
    const std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : mPath.substr(0, slash);
    mName = slash == std::string::npos ? mPath : mPath.substr(slash + 1);
    if (mName.empty() || mName == "." || mName == "..") throw IoError("cannot write " + mPath + ": it is a folder");
    refuseForeignLinks(folder, mPath);
    mDirFd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (mDirFd < 0) {
        const int e = errno;
        if (e == ENOENT || e == ENOTDIR)
            throw IoError("cannot write " + mPath + ": folder " + folder + " does not exist");
        throw IoError("cannot write " + mPath + ": cannot open folder " + folder + ": " + reason(e));
    }
    try {
        struct stat existing;
        int mode = -1; // the permission bits to keep, or none
        if (::fstatat(mDirFd, mName.c_str(), &existing, AT_SYMLINK_NOFOLLOW) == 0) {
            if (S_ISDIR(existing.st_mode)) throw IoError("cannot write " + mPath + ": it is a folder");
            // The replaced file's permissions carry over only from a file of
            // this user's: a 0777 file another user planted in a shared
            // folder must not make the output theirs to write.
            if (S_ISREG(existing.st_mode) && existing.st_uid == ::geteuid()) mode = int(existing.st_mode & 0777);
        }
        removeStaleTemporaries(mDirFd, mName);
        const std::string prefix = temporaryPrefix(mName);
        for (int attempt = 0; mFd < 0; ++attempt) {
            if (attempt == 100) throw IoError("cannot write " + mPath + ": no free temporary name in " + folder);
            const std::string name = prefix + randomHex(kRandomDigits);
            const int fd = ::openat(mDirFd, name.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
            if (fd < 0) {
                if (errno == EEXIST) continue; // taken, or planted: never opened, another name
                throw IoError("cannot write " + mPath + ": " + reason(errno));
            }
            // Locked before anything is written; a clean-up that unlinked the
            // name between its creation and this lock leaves it with no link.
            struct stat created;
            const bool locked = ::flock(fd, LOCK_EX) == 0;
            if (locked && (::fstat(fd, &created) != 0 || created.st_nlink == 0)) {
                ::close(fd);
                continue;
            }
            // Without locks (some network file systems) the file is still
            // exclusive; only the stale clean-up cannot tell it is live, and
            // then leaves it alone.
            mFd = fd;
            mTempName = name;
        }
        mSlot = claimSlot(mDirFd, mTempName);
        if (mode >= 0 && ::fchmod(mFd, mode_t(mode)) != 0)
            throw IoError("cannot write " + mPath + ": " + reason(errno));
    } catch (...) {
        removeTemporary();
        if (mDirFd >= 0) ::close(mDirFd);
        throw;
    }
}

void AtomicFile::removeTemporary() noexcept
{
    if (mFd >= 0) {
        // Unlink by name only while the name still holds our file: another
        // user may have replaced it in a folder without the sticky bit.
        struct stat ours, named;
        if (::fstat(mFd, &ours) == 0 && ::fstatat(mDirFd, mTempName.c_str(), &named, AT_SYMLINK_NOFOLLOW) == 0
            && sameFile(ours, named)) {
            ::unlinkat(mDirFd, mTempName.c_str(), 0);
        }
        ::close(mFd);
        mFd = -1;
    }
    releaseSlot(mSlot);
    mSlot = -1;
}

AtomicFile::~AtomicFile()
{
    if (!mCommitted) removeTemporary();
    releaseSlot(mSlot);
    if (mFd >= 0) ::close(mFd);
    if (mDirFd >= 0) ::close(mDirFd);
}

void AtomicFile::write(const void* data, std::size_t size)
{
    const char* at = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t written = ::write(mFd, at, size);
        if (written < 0) {
            if (errno == EINTR) continue;
            throw IoError("cannot write " + mPath + ": " + reason(errno));
        }
        at += written;
        size -= std::size_t(written);
    }
}

void AtomicFile::startWriteBack(int fd) noexcept
{
    // SYNC_FILE_RANGE_WRITE alone: submit what is not yet under write-out,
    // whole file (offset 0, length 0), and return. Errors are fsync's to report.
    (void)::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
}

namespace {

constexpr const char* kChecksumAttribute = "user.softvdb.xxh3";

/// The XXH3-64 of the whole file open on fd, in 16 hex digits; nothing if
/// it cannot be read.
std::optional<std::string> contentHash(int fd)
{
    std::unique_ptr<XXH3_state_t, decltype(&XXH3_freeState)> state(XXH3_createState(), &XXH3_freeState);
    if (!state || XXH3_64bits_reset(state.get()) != XXH_OK) return std::nullopt;
    std::vector<char> buffer(std::size_t(1) << 20);
    for (off_t at = 0;;) {
        const ssize_t n = ::pread(fd, buffer.data(), buffer.size(), at);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return std::nullopt;
        if (n == 0) break;
        XXH3_64bits_update(state.get(), buffer.data(), std::size_t(n));
        at += n;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(XXH3_64bits_digest(state.get())));
    return std::string(hex, 16);
}

} // namespace

std::optional<bool> holdsWhatWasWritten(const std::string& path)
{
    const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return false;
    char stored[32];
    const ssize_t size = ::fgetxattr(fd, kChecksumAttribute, stored, sizeof stored);
    const int error = errno;
    std::optional<bool> result;
    if (size < 0) {
        if (error != ENOTSUP) result = false; // ENODATA: no checksum of ours
    } else {
        const std::optional<std::string> now = contentHash(fd);
        result = now && *now == std::string(stored, std::size_t(size));
    }
    ::close(fd);
    return result;
}

void AtomicFile::commit()
{
    const auto fail = [&](const std::string& what) {
        removeTemporary();
        throw IoError("cannot write " + mPath + ": " + what);
    };
    // The checksum a later run checks the file against. A file system
    // without extended attributes (or one out of room for them) keeps none,
    // and the file is then only checked for its form.
    if (const std::optional<std::string> hash = contentHash(mFd)) {
        [[maybe_unused]] const int set = ::fsetxattr(mFd, kChecksumAttribute, hash->data(), hash->size(), 0);
    }
    // The data first, then the name: a crash between the two leaves a
    // temporary (removed by the next run), never a short file under mPath.
    if (::fsync(mFd) != 0) fail("flushing to disk failed: " + reason(errno));
    struct stat ours, named;
    if (::fstat(mFd, &ours) != 0) fail(reason(errno));
    if (::fstatat(mDirFd, mTempName.c_str(), &named, AT_SYMLINK_NOFOLLOW) != 0 || !sameFile(ours, named)) {
        fail("its temporary " + mTempName + " was removed or replaced by another process");
    }
    if (::renameat(mDirFd, mTempName.c_str(), mDirFd, mName.c_str()) != 0) fail(reason(errno));
    mCommitted = true;
    releaseSlot(mSlot);
    mSlot = -1;
    ::close(mFd);
    mFd = -1;
    if (::fstatat(mDirFd, mName.c_str(), &named, AT_SYMLINK_NOFOLLOW) != 0 || !sameFile(ours, named)) {
        throw IoError("cannot write " + mPath + ": it was replaced by another process as it was renamed into place");
    }
    // The rename itself is durable once the folder's entry is on disk.
    if (::fsync(mDirFd) != 0) throw IoError("cannot write " + mPath + ": flushing its folder failed: " + reason(errno));
}

} // namespace softvdb
