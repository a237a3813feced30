#include "softvdb/core/AtomicFile.h"

#include "softvdb/core/Error.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace softvdb {

namespace {
namespace fs = std::filesystem;

// Fixed storage, so a signal handler can read it without allocating: live
// temporary paths, one per slot, published with release stores.
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
char gPaths[kSlots][kPathBytes];
std::atomic<bool> gClaimed[kSlots];  // the slot belongs to a live AtomicFile
std::atomic<bool> gReady[kSlots];    // and its path is written

int claimSlot(const std::string& path)
{
    if (path.size() >= kPathBytes) return -1;
    for (int i = 0; i < kSlots; ++i) {
        bool expected = false;
        if (!gClaimed[i].compare_exchange_strong(expected, true, std::memory_order_acq_rel)) continue;
        std::memcpy(gPaths[i], path.c_str(), path.size() + 1);
        gReady[i].store(true, std::memory_order_release);
        return i;
    }
    return -1;  // more live outputs than slots: only the signal clean-up misses them
}

void releaseSlot(int slot)
{
    if (slot < 0) return;
    gReady[slot].store(false, std::memory_order_release);
    gClaimed[slot].store(false, std::memory_order_release);
}

/// fsync a file or folder by path. Returns errno, 0 on success.
int syncPath(const std::string& path, bool folder)
{
    const int fd = ::open(path.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
    if (fd < 0) return errno;
    const int rc = ::fsync(fd) == 0 ? 0 : errno;
    ::close(fd);
    return rc;
}

/// Whether process `pid` of this host still runs (or may: EPERM means it
/// exists but belongs to someone else).
bool processAlive(long pid)
{
    if (pid <= 0 || pid > long(INT_MAX)) return false;
    return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

/// Removes NAME.tmp-HOST-PID-N beside `target` whose PID no longer runs.
void removeStaleTemporaries(const fs::path& folder, const std::string& name)
{
    const std::string prefix = name + ".tmp-" + temporaryHostTag() + "-";
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string entry = it->path().filename().string();
        if (entry.compare(0, prefix.size(), prefix) != 0) continue;
        const std::string rest = entry.substr(prefix.size());  // PID-N
        const std::size_t dash = rest.find('-');
        if (dash == 0 || dash == std::string::npos) continue;
        if (rest.find_first_not_of("0123456789") != dash) continue;
        if (rest.find_first_not_of("0123456789", dash + 1) != std::string::npos || dash + 1 == rest.size()) continue;
        const long pid = std::strtol(rest.c_str(), nullptr, 10);
        if (pid == long(::getpid()) || processAlive(pid)) continue;
        std::error_code ignored;
        fs::remove(it->path(), ignored);
    }
}
} // namespace

const std::string& temporaryHostTag()
{
    static const std::string tag = [] {
        char host[256] = {0};
        if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') return std::string("localhost");
        std::string t(host);
        for (char& c : t) {
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_')) c = '_';
        }
        return t;
    }();
    return tag;
}

void removeTemporaryFiles() noexcept
{
    for (int i = 0; i < kSlots; ++i) {
        if (gReady[i].load(std::memory_order_acquire)) ::unlink(gPaths[i]);
    }
}

AtomicFile::AtomicFile(std::string path)
    : mPath(std::move(path))
{
    if (mPath.empty()) throw IoError("empty output file name");
    const fs::path target(mPath);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) {
        throw IoError("cannot write " + mPath + ": folder " + folder.string() + " does not exist");
    }
    if (fs::is_directory(target, ec)) throw IoError("cannot write " + mPath + ": it is a folder");
    removeStaleTemporaries(folder, target.filename().string());
    static std::atomic<unsigned> counter{0};
    mTempPath = mPath + ".tmp-" + temporaryHostTag() + "-" + std::to_string(::getpid()) + "-"
                + std::to_string(counter++);
    mSlot = claimSlot(mTempPath);
}

AtomicFile::~AtomicFile()
{
    if (!mCommitted) std::remove(mTempPath.c_str());
    releaseSlot(mSlot);
}

void AtomicFile::commit()
{
    // The data first, then the name: a crash between the two leaves a
    // temporary (removed by the next run), never a short file under mPath.
    if (const int e = syncPath(mTempPath, false)) {
        throw IoError("cannot write " + mPath + ": flushing to disk failed: " + std::strerror(e));
    }
    if (std::rename(mTempPath.c_str(), mPath.c_str()) != 0) {
        throw IoError("cannot write " + mPath + ": " + std::strerror(errno));
    }
    mCommitted = true;
    releaseSlot(mSlot);
    mSlot = -1;
    // The rename itself is durable once the folder's entry is on disk.
    const fs::path target(mPath);
    const std::string folder = target.has_parent_path() ? target.parent_path().string() : std::string(".");
    if (const int e = syncPath(folder, true)) {
        throw IoError("cannot write " + mPath + ": flushing its folder failed: " + std::strerror(e));
    }
}

} // namespace softvdb
