#include "softvdb/AtomicFile.h"

#include "softvdb/Error.h"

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
std::atomic<bool> gUsed[kSlots];

int claimSlot(const std::string& path)
{
    if (path.size() >= kPathBytes) return -1;
    for (int i = 0; i < kSlots; ++i) {
        bool expected = false;
        if (gUsed[i].load(std::memory_order_relaxed)) continue;
        std::memcpy(gPaths[i], path.c_str(), path.size() + 1);
        if (gUsed[i].compare_exchange_strong(expected, true, std::memory_order_release)) return i;
    }
    return -1;  // more live outputs than slots: only the signal clean-up misses them
}
} // namespace

void removeTemporaryFiles() noexcept
{
    for (int i = 0; i < kSlots; ++i) {
        if (gUsed[i].load(std::memory_order_acquire)) ::unlink(gPaths[i]);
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
    if (mSlot >= 0) gUsed[mSlot].store(false, std::memory_order_release);
}

void AtomicFile::commit()
{
    if (std::rename(mTempPath.c_str(), mPath.c_str()) != 0) {
        throw IoError("cannot write " + mPath + ": " + std::strerror(errno));
    }
    mCommitted = true;
    if (mSlot >= 0) gUsed[mSlot].store(false, std::memory_order_release);
    mSlot = -1;
}

} // namespace softvdb
