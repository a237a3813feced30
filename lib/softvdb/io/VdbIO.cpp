#include "softvdb/io/VdbIO.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/Version.h"

#include <fmt/format.h>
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
void stampContentUuid(const std::string& path)
{
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) throw IoError("cannot reread " + path + ": " + std::strerror(errno));
    struct stat info;
    if (::fstat(fd, &info) != 0 || std::size_t(info.st_size) < kUuidOffset + kUuidLength) {
        ::close(fd);
        throw IoError(path + ": file too short for a VDB header");
    }
    const std::size_t size = std::size_t(info.st_size);
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_SHARED, fd, 0);
    if (map == MAP_FAILED) {
        ::close(fd);
        throw IoError("cannot reread " + path + ": " + std::strerror(errno));
    }
    const std::size_t body = kUuidOffset + kUuidLength;
    const XXH128_hash_t hash = XXH3_128bits(static_cast<const char*>(map) + body, size - body);
    ::munmap(map, size);
    // Version-4-style layout with the variant bits set, so readers that parse
    // the UUID accept it.
    const std::string uuid = fmt::format("{:08x}-{:04x}-4{:03x}-{:04x}-{:012x}", std::uint32_t(hash.high64 >> 32),
                                         std::uint32_t(hash.high64 >> 16) & 0xffff, std::uint32_t(hash.high64) & 0xfff,
                                         (std::uint32_t(hash.low64 >> 48) & 0x3fff) | 0x8000,
                                         hash.low64 & 0xffffffffffffull);
    const ssize_t written = ::pwrite(fd, uuid.data(), uuid.size(), off_t(kUuidOffset));
    const int error = errno;
    if (::close(fd) != 0 || written != ssize_t(uuid.size())) {
        throw IoError("cannot write " + path + ": " + std::strerror(written < 0 ? error : errno));
    }
}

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
        archive.setCompression((openvdb::io::Archive::hasBloscCompression() ? openvdb::io::COMPRESS_BLOSC
                                                                             : openvdb::io::COMPRESS_ZIP)
                               | openvdb::io::COMPRESS_ACTIVE_MASK);
        std::ofstream out;
        std::vector<char> buffer(1 << 20);
        out.rdbuf()->pubsetbuf(buffer.data(), std::streamsize(buffer.size()));
        out.open(output.tempPath(), std::ios::binary | std::ios::trunc);
        if (!out) throw IoError("cannot write " + path + ": " + std::strerror(errno));
        archive.writeTo(out, grids, fileMeta);
        out.flush();
        if (!out) throw IoError("cannot write " + path + ": " + std::strerror(errno));
        out.close();
        if (!out) throw IoError("cannot write " + path + ": " + std::strerror(errno));
    } catch (const openvdb::Exception& e) {
        throw IoError("cannot write " + path + ": " + e.what());
    }
    stampContentUuid(output.tempPath());
    output.commit();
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
        throw IoError("cannot read " + path + ": " + e.what());
    }
}

} // namespace softvdb
