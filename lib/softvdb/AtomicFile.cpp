#include "softvdb/AtomicFile.h"

#include "softvdb/Error.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace softvdb {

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
}

AtomicFile::~AtomicFile()
{
    if (!mCommitted) std::remove(mTempPath.c_str());
}

void AtomicFile::commit()
{
    if (std::rename(mTempPath.c_str(), mPath.c_str()) != 0) {
        throw IoError("cannot write " + mPath + ": " + std::strerror(errno));
    }
    mCommitted = true;
}

} // namespace softvdb
