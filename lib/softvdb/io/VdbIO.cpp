#include "softvdb/io/VdbIO.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/Version.h"

#include <fmt/format.h>

#include <cstdint>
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

/// 64-bit FNV-1a; two seeds give the 128 bits a UUID holds.
std::uint64_t fnv1a(const std::vector<char>& bytes, std::size_t from, std::uint64_t seed)
{
    std::uint64_t hash = seed;
    for (std::size_t i = from; i < bytes.size(); ++i) {
        hash ^= std::uint8_t(bytes[i]);
        hash *= 0x100000001b3ull;
    }
    return hash;
}

void stampContentUuid(const std::string& path)
{
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (!file.good() && !file.eof()) throw IoError("cannot reread " + path);
    if (bytes.size() < kUuidOffset + kUuidLength) throw IoError(path + ": file too short for a VDB header");
    const std::size_t body = kUuidOffset + kUuidLength;
    const std::uint64_t hi = fnv1a(bytes, body, 0xcbf29ce484222325ull);
    const std::uint64_t lo = fnv1a(bytes, body, 0x84222325cbf29ce4ull);
    // Version-4-style layout with the variant bits set, so readers that parse
    // the UUID accept it.
    const std::string uuid = fmt::format("{:08x}-{:04x}-4{:03x}-{:04x}-{:012x}", std::uint32_t(hi >> 32),
                                         std::uint32_t(hi >> 16) & 0xffff, std::uint32_t(hi) & 0xfff,
                                         (std::uint32_t(lo >> 48) & 0x3fff) | 0x8000, lo & 0xffffffffffffull);
    file.clear();
    file.seekp(std::streamoff(kUuidOffset));
    file.write(uuid.data(), std::streamsize(uuid.size()));
    file.flush();
    if (!file) throw IoError("cannot write " + path);
}

void addMetadata(openvdb::MetaMap& meta, const VdbMetadata& metadata)
{
    meta.insertMeta("magic", openvdb::DoubleMetadata(metadata.magic));
    meta.insertMeta("voxel_size", openvdb::DoubleMetadata(metadata.voxelSize));
    meta.insertMeta("frame", openvdb::Int32Metadata(metadata.frame));
    meta.insertMeta("source", openvdb::StringMetadata(metadata.source));
    meta.insertMeta("creator", openvdb::StringMetadata(std::string("softvdb ") + kVersion));
}

} // namespace

void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids, const VdbMetadata& metadata)
{
    initializeOpenVdb();
    AtomicFile output(path);
    try {
        for (const auto& grid : grids) addMetadata(*grid, metadata);
        openvdb::MetaMap fileMeta;
        addMetadata(fileMeta, metadata);
        openvdb::io::File file(output.tempPath());
        file.write(grids, fileMeta);
        file.close();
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
