#include "softvdb/core/InputFile.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace softvdb {

RegularFile::RegularFile(const std::string& path, Symlinks symlinks)
{
    // O_NONBLOCK: opening a FIFO returns at once instead of waiting for a
    // writer; for a regular file it changes nothing.
    const int flags = O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC | (symlinks == Symlinks::Refuse ? O_NOFOLLOW : 0);
    const int fd = ::open(path.c_str(), flags);
    if (fd < 0) {
        mReason = errno == ELOOP && symlinks == Symlinks::Refuse ? "is a symlink" : std::strerror(errno);
        return;
    }
    struct stat info;
    if (::fstat(fd, &info) != 0) {
        mReason = std::strerror(errno);
    } else if (S_ISDIR(info.st_mode)) {
        mReason = "is a folder";
    } else if (!S_ISREG(info.st_mode)) {
        mReason = S_ISFIFO(info.st_mode) ? "is a pipe (FIFO)"
            : S_ISCHR(info.st_mode)      ? "is a character device"
            : S_ISBLK(info.st_mode)      ? "is a block device"
                                         : "is a socket";
    } else {
        mFd = fd;
        mSize = std::uint64_t(info.st_size);
        return;
    }
    ::close(fd);
}

RegularFile::~RegularFile()
{
    if (mFd >= 0) ::close(mFd);
}

bool RegularFile::readAt(void* data, std::size_t size, std::uint64_t offset) const
{
    char* at = static_cast<char*>(data);
    while (size > 0) {
        const ssize_t n = ::pread(mFd, at, size, off_t(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        at += n;
        size -= std::size_t(n);
        offset += std::uint64_t(n);
    }
    return true;
}

std::string readInputFile(const std::string& path, const char* kind)
{
    return readInputFile(path, kind, kMaxInputBytes);
}

std::string readInputFile(const std::string& path, const char* kind, std::size_t maxBytes)
{
    const RegularFile file(path, RegularFile::Symlinks::Follow);
    if (!file.isOpen()) {
        if (file.reason().rfind("is ", 0) == 0) {
            throw ParseError(path, 0, 0, "", file.reason() + ", not a " + kind + " file");
        }
        throw ParseError(path, 0, 0, "", std::string("cannot open the ") + kind + " file (" + file.reason() + ")");
    }
    if (file.size() > maxBytes) {
        throw ParseError(path, 0, 0, "",
                         std::string("is larger than the ") + std::to_string(maxBytes >> 20) + " MiB a " + kind
                             + " file may be");
    }
    std::string text(std::size_t(file.size()), '\0');
    if (!file.readAt(text.data(), text.size(), 0)) {
        throw ParseError(path, 0, 0, "", std::string("cannot read the ") + kind + " file (it shrank while read)");
    }
    return text;
}

BlockReader::BlockReader(const RegularFile& file, std::uint64_t offset)
    : mFile(file)
    , mOffset(offset)
    , mBlock(1 << 16)
{}

bool BlockReader::skip(std::uint64_t n)
{
    const std::uint64_t buffered = mEnd - mAt;
    if (n <= buffered) {
        mAt += std::size_t(n);
        return true;
    }
    if (n - buffered > mFile.size() - std::min(mOffset, mFile.size())) return false;
    mOffset += n - buffered;
    mAt = mEnd = 0;
    return true;
}

bool BlockReader::fill()
{
    if (mOffset >= mFile.size()) return false;
    const std::size_t n = std::size_t(std::min<std::uint64_t>(mBlock.size(), mFile.size() - mOffset));
    if (!mFile.readAt(mBlock.data(), n, mOffset)) return false;
    mOffset += n;
    mAt = 0;
    mEnd = n;
    return true;
}

} // namespace softvdb
