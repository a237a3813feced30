#include "softvdb/io/VdbIO.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Text.h"
#include "softvdb/core/Version.h"

#include <fmt/format.h>
#include <openvdb/io/GridDescriptor.h>
#include <openvdb/io/io.h>
#include <xxhash.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <vector>

namespace softvdb {

namespace {

void initializeOpenVdb()
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// OpenVDB's header: magic (8 bytes), file version (4), library major and minor
// version (4 + 4), has-grid-offsets flag (1), then the UUID as 36 ASCII characters.
constexpr std::size_t kUuidOffset = 8 + 4 + 4 + 4 + 1;
constexpr std::size_t kUuidLength = 36;

/// The file's content after the UUID, hashed (XXH3, 128 bits) into the UUID,
/// so the same grids give the same bytes on every run.
void stampContentUuid(int fd, const std::string& path)
{
    struct stat info;
    if (::fstat(fd, &info) != 0 || std::size_t(info.st_size) < kUuidOffset + kUuidLength) {
        throw IoError(path + ": file too short for a VDB header");
    }
    const std::size_t size = std::size_t(info.st_size);
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    if (map == MAP_FAILED) throw IoError("cannot reread " + path + ": " + std::strerror(errno));
    const std::size_t body = kUuidOffset + kUuidLength;
    const XXH128_hash_t hash = XXH3_128bits(static_cast<const char*>(map) + body, size - body);
    ::munmap(map, size);
    // Version-4-style layout with the variant bits set, so readers that parse
    // the UUID accept it.
    const std::string uuid =
        fmt::format("{:08x}-{:04x}-4{:03x}-{:04x}-{:012x}", std::uint32_t(hash.high64 >> 32),
                    std::uint32_t(hash.high64 >> 16) & 0xffff, std::uint32_t(hash.high64) & 0xfff,
                    (std::uint32_t(hash.low64 >> 48) & 0x3fff) | 0x8000, hash.low64 & 0xffffffffffffull);
    const ssize_t written = ::pwrite(fd, uuid.data(), uuid.size(), off_t(kUuidOffset));
    if (written != ssize_t(uuid.size())) {
        throw IoError("cannot write " + path + ": " + std::strerror(written < 0 ? errno : EIO));
    }
}

/// A file stream buffer that always copies into a large buffer and writes
/// in big blocks: libstdc++'s filebuf sends every write of 1 KiB or more
/// straight to the kernel, which for a VDB is a system call per leaf. Seeks
/// (OpenVDB fills in grid offsets) flush first. Errors stay sticky and
/// are reported by failed().
class BlockFileBuf : public std::streambuf
{
public:
    explicit BlockFileBuf(int fd)
        : mFd(fd)
        , mBuffer(std::size_t(4) << 20)
    {
        setp(mBuffer.data(), mBuffer.data() + mBuffer.size());
    }
    bool failed() const { return mError != 0; }
    int error() const { return mError; }

protected:
    int_type overflow(int_type c) override
    {
        if (!flushBuffer()) return traits_type::eof();
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
        }
        return traits_type::not_eof(c);
    }
    std::streamsize xsputn(const char* data, std::streamsize n) override
    {
        std::streamsize done = 0;
        while (done < n) {
            if (pptr() == epptr() && !flushBuffer()) return done;
            const std::streamsize room = std::min<std::streamsize>(epptr() - pptr(), n - done);
            std::memcpy(pptr(), data + done, std::size_t(room));
            pbump(int(room));
            done += room;
        }
        return done;
    }
    int sync() override { return flushBuffer() ? 0 : -1; }
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override
    {
        if (!flushBuffer()) return pos_type(off_type(-1));
        const int whence = dir == std::ios_base::beg ? SEEK_SET : dir == std::ios_base::cur ? SEEK_CUR : SEEK_END;
        const off_t at = ::lseek(mFd, off_t(off), whence);
        if (at < 0) mError = errno;
        return pos_type(off_type(at));
    }
    pos_type seekpos(pos_type pos, std::ios_base::openmode mode) override
    {
        return seekoff(off_type(pos), std::ios_base::beg, mode);
    }

private:
    bool flushBuffer()
    {
        const char* at = pbase();
        while (at < pptr()) {
            const ssize_t written = ::write(mFd, at, std::size_t(pptr() - at));
            if (written < 0) {
                if (errno == EINTR) continue;
                mError = errno;
                break;
            }
            at += written;
        }
        // Each full buffer (4 MiB) on its way to disk while the grid streams on.
        if (mError == 0 && pptr() == epptr()) AtomicFile::startWriteBack(mFd);
        setp(mBuffer.data(), mBuffer.data() + mBuffer.size());
        return mError == 0;
    }

    int mFd;
    std::vector<char> mBuffer;
    int mError = 0;
};

/// OpenVDB's archive writer on a stream we own, so that every byte's fate is
/// checked: File::write keeps its stream to itself and reports nothing when
/// the disk fills.
class CheckedArchive : public openvdb::io::Archive
{
public:
    void writeTo(std::ostream& out, const openvdb::GridPtrVec& grids, const openvdb::MetaMap& meta) const
    {
        openvdb::io::Archive::write(out, grids, /*seekable=*/true, meta);
    }
};

/// An input stream buffer over a RegularFile, by pread: seeks are free.
class RegularFileBuf : public std::streambuf
{
public:
    explicit RegularFileBuf(const RegularFile& file)
        : mFile(file)
        , mBuffer(std::size_t(1) << 16)
    {}

protected:
    int_type underflow() override
    {
        const std::uint64_t at = mOffset + std::uint64_t(gptr() - eback());
        if (at >= mFile.size()) return traits_type::eof();
        const std::size_t n = std::size_t(std::min<std::uint64_t>(mBuffer.size(), mFile.size() - at));
        if (!mFile.readAt(mBuffer.data(), n, at)) return traits_type::eof();
        mOffset = at;
        setg(mBuffer.data(), mBuffer.data(), mBuffer.data() + n);
        return traits_type::to_int_type(mBuffer[0]);
    }
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override
    {
        const std::int64_t here = std::int64_t(mOffset) + (gptr() - eback());
        const std::int64_t base = dir == std::ios_base::beg ? 0
            : dir == std::ios_base::cur                     ? here
                                                            : std::int64_t(mFile.size());
        const std::int64_t to = base + off;
        if (to < 0) return pos_type(off_type(-1));
        mOffset = std::uint64_t(to);
        setg(mBuffer.data(), mBuffer.data(), mBuffer.data()); // empty: the next read fills from mOffset
        return pos_type(off_type(to));
    }
    pos_type seekpos(pos_type pos, std::ios_base::openmode mode) override
    {
        return seekoff(off_type(pos), std::ios_base::beg, mode);
    }

private:
    const RegularFile& mFile;
    std::vector<char> mBuffer;
    std::uint64_t mOffset = 0; // of eback()
};

/// OpenVDB's own reading of a file's header, metadata and grid descriptors,
/// to find where its last grid ends (File keeps these to itself).
class ArchiveExtent : public openvdb::io::Archive
{
public:
    /// The offset just past the last grid; -1 when the archive cannot say.
    std::int64_t end(std::istream& in)
    {
        readHeader(in);
        openvdb::io::StreamMetadata::Ptr streamMeta = std::make_shared<openvdb::io::StreamMetadata>();
        streamMeta->setSeekable(true);
        openvdb::io::setStreamMetadataPtr(in, streamMeta, /*transfer=*/false);
        setFormatVersion(in);
        setLibraryVersion(in);
        setDataCompression(in);
        openvdb::MetaMap meta;
        meta.readMeta(in);
        if (!inputHasGridOffsets()) return -1;
        std::int64_t end = std::int64_t(in.tellg());
        for (std::int32_t i = 0, n = readGridCount(in); i < n; ++i) {
            openvdb::io::GridDescriptor descriptor;
            descriptor.read(in);
            if (!in || descriptor.getEndPos() < std::int64_t(in.tellg())) return -1;
            end = descriptor.getEndPos();
            descriptor.seekToEnd(in);
        }
        return in ? end : -1;
    }
};

void addMetadata(openvdb::MetaMap& meta, const VdbMetadata& metadata)
{
    meta.insertMeta("magic", openvdb::DoubleMetadata(metadata.magic));
    meta.insertMeta("voxel_size", openvdb::DoubleMetadata(metadata.voxelSize));
    meta.insertMeta("frame", openvdb::Int32Metadata(metadata.frame));
    meta.insertMeta("source", openvdb::StringMetadata(metadata.source));
    meta.insertMeta("creator", openvdb::StringMetadata(std::string("softvdb ") + kVersion));
}

} // namespace

void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids, const VdbMetadata& metadata,
              const VdbWriteSettings& settings)
{
    initializeOpenVdb();
    AtomicFile output(path);
    try {
        for (const auto& grid : grids) {
            addMetadata(*grid, metadata);
            grid->setSaveFloatAsHalf(settings.half);
        }
        openvdb::MetaMap fileMeta;
        addMetadata(fileMeta, metadata);
        CheckedArchive archive;
        // Blosc (LZ4) where OpenVDB has it: several times faster than ZIP for
        // a little more size; inactive values are left out either way.
        archive.setCompression(
            (openvdb::io::Archive::hasBloscCompression() ? openvdb::io::COMPRESS_BLOSC : openvdb::io::COMPRESS_ZIP)
            | openvdb::io::COMPRESS_ACTIVE_MASK);
        BlockFileBuf buffer(output.fd());
        {
            std::ostream out(&buffer);
            archive.writeTo(out, grids, fileMeta);
            out.flush();
        }
        if (buffer.failed()) throw IoError("cannot write " + path + ": " + std::strerror(buffer.error()));
    } catch (const openvdb::Exception& e) {
        throw IoError("cannot write " + path + ": " + e.what());
    }
    stampContentUuid(output.fd(), path);
    output.commit();
}

bool vdbFileIsWhole(const std::string& path)
{
    initializeOpenVdb();
    const RegularFile file(path, RegularFile::Symlinks::Refuse);
    if (!file.isOpen()) return false;
    try {
        RegularFileBuf buffer(file);
        std::istream in(&buffer);
        return ArchiveExtent().end(in) == std::int64_t(file.size());
    } catch (const std::exception&) {
        return false;
    }
}

openvdb::GridPtrVecPtr readVdb(const std::string& path)
{
    initializeOpenVdb();
    try {
        openvdb::io::File file(path);
        file.open();
        auto grids = file.getGrids();
        file.close();
        return grids;
    } catch (const openvdb::Exception& e) {
        throw IoError("cannot read " + path + ": " + briefMessage(e.what()));
    }
}

} // namespace softvdb
