#include "softvdb/core/AtomicFile.h"

#include "softvdb/core/Error.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace softvdb {

namespace {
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
} // namespace

void removeTemporaryFiles() noexcept
{
    for (int i = 0; i < kSlots; ++i) {
        if (gReady[i].load(std::memory_order_acquire)) ::unlink(gPaths[i]);
    }
}

AtomicFile::AtomicFile(std::string path)
    : mPath(std::move(path))
{
    namespace fs = std::filesystem;
    if (mPath.empty()) throw IoError("empty output file name");
    const fs::path target(mPath);
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) {
        throw IoError("cannot write " + mPath + ": folder " + folder.string() + " does not exist");
    }
    if (fs::is_directory(target, ec)) throw IoError("cannot write " + mPath + ": it is a folder");
    static std::atomic<unsigned> counter{0};
    mTempPath = mPath + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    mSlot = claimSlot(mTempPath);
}

AtomicFile::~AtomicFile()
{
    if (!mCommitted) std::remove(mTempPath.c_str());
    releaseSlot(mSlot);
}

void AtomicFile::commit()
{
    if (std::rename(mTempPath.c_str(), mPath.c_str()) != 0) {
        throw IoError("cannot write " + mPath + ": " + std::strerror(errno));
    }
    mCommitted = true;
    releaseSlot(mSlot);
    mSlot = -1;
}

} // namespace softvdb
