#pragma once
/// @file InputFile.h
/// @brief Opening and reading files the library did not just write (scenes,
/// rigs, outputs checked for completeness), with the errors a user can act on.
/// Such a file may be anything another user of a shared folder planted: it
/// is opened without blocking (a FIFO never waits for a writer) and read
/// only when it is a regular file.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace softvdb {

/// A regular file open for reading.
class RegularFile
{
public:
    enum class Symlinks { Follow, Refuse };
    /// Opens `path`; with Symlinks::Refuse a symlink there is refused. On
    /// failure fd() is -1 and reason() says why, in words that follow the
    /// path: "is a folder", "is a pipe (FIFO)", "is a character device"…, or the
    /// system's reason.
    RegularFile(const std::string& path, Symlinks symlinks);
    ~RegularFile();
    bool isOpen() const { return mFd >= 0; }
    const std::string& reason() const { return mReason; }
    RegularFile(const RegularFile&) = delete;
    RegularFile& operator=(const RegularFile&) = delete;

    int fd() const { return mFd; }
    /// Bytes, as fstat gave them when the file was opened.
    std::uint64_t size() const { return mSize; }
    /// Reads exactly `size` bytes at `offset`; false on a short read or an error.
    bool readAt(void* data, std::size_t size, std::uint64_t offset) const;

private:
    int mFd = -1;
    std::uint64_t mSize = 0;
    std::string mReason;
};

/// Reads a RegularFile front to back in blocks of 64 KiB, from an offset:
/// a walk through a file too large to hold.
class BlockReader
{
public:
    BlockReader(const RegularFile& file, std::uint64_t offset);
    /// The next byte, or -1 at the end (or on a read error).
    int next()
    {
        if (mAt == mEnd && !fill()) return -1;
        return static_cast<unsigned char>(mBlock[mAt++]);
    }
    /// Skips `n` bytes; false when the file ends first.
    bool skip(std::uint64_t n);
    /// The offset of the next byte.
    std::uint64_t offset() const { return mOffset - (mEnd - mAt); }

private:
    bool fill();
    const RegularFile& mFile;
    std::uint64_t mOffset;
    std::vector<char> mBlock;
    std::size_t mAt = 0, mEnd = 0;
};

/// The whole text of an input file; `kind` names it in messages ("scene",
/// "rig"). Throws ParseError for a folder, a FIFO, a device or a file that
/// cannot be opened or read, or one larger than kMaxInputBytes.
std::string readInputFile(const std::string& path, const char* kind);
/// The same with a cap of `maxBytes` instead of kMaxInputBytes.
std::string readInputFile(const std::string& path, const char* kind, std::size_t maxBytes);

} // namespace softvdb
