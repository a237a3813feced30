#include "softvdb/grid/Lattice.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Limits.h"

#include <algorithm>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace softvdb {

namespace {
// OpenVDB coordinates are 32-bit; stay well inside so leaf origins and
// neighbour offsets cannot overflow.
constexpr double kMaxIndex = double(1 << 30);
} // namespace

openvdb::math::Transform::Ptr voxelTransform(double voxelSize)
{
    // Where the voxel size comes from a particle radius (r/2), the readers
    // have not seen it: this names it before OpenVDB refuses it.
    if (!(voxelSize >= kMinVoxelSize && voxelSize <= kMaxVoxelSize)) {
        std::ostringstream what;
        what << "the voxel size " << voxelSize << " is outside " << kMinVoxelSize << " to " << kMaxVoxelSize
             << ", the range OpenVDB's grids take: give another with --voxel-size";
        throw InputError(what.str());
    }
    return openvdb::math::Transform::createLinearTransform(voxelSize);
}

namespace {
/// How a scene-level refusal names a key: "FILE:LINE: the key", or "FILE: a key".
std::string keyInSource(const Key& key, const std::string& source)
{
    return source + (key.sourceLine > 0 ? ":" + std::to_string(key.sourceLine) + ": the key" : ": a key");
}

/// The reason a key's index box leaves OpenVDB's range (the text after the
/// key's name), or nothing, with the box in `box` when asked.
std::optional<std::string> indexRangeProblem(const Key& key, double voxelSize, openvdb::CoordBBox* box = nullptr)
{
    const BBoxd world = key.worldBounds();
    openvdb::Coord lo, hi;
    for (int axis = 0; axis < 3; ++axis) {
        const double a = std::ceil(world.min()[axis] / voxelSize);
        const double b = std::floor(world.max()[axis] / voxelSize);
        if (!(std::abs(a) < kMaxIndex && std::abs(b) < kMaxIndex)) {
            std::ostringstream message;
            message << " reaches voxel index " << (std::abs(a) > std::abs(b) ? a : b) << " along axis "
                    << "xyz"[axis] << ", beyond OpenVDB's coordinate range; use a larger voxel size";
            return message.str();
        }
        lo[axis] = int(a);
        hi[axis] = int(b);
    }
    if (box) *box = openvdb::CoordBBox(lo, hi);
    return std::nullopt;
}
} // namespace

openvdb::CoordBBox keyIndexBounds(const Key& key, double voxelSize)
{
    openvdb::CoordBBox box;
    if (const std::optional<std::string> problem = indexRangeProblem(key, voxelSize, &box)) {
        throw InputError((key.sourceLine > 0 ? "key at line " + std::to_string(key.sourceLine) : std::string("a key"))
                         + *problem);
    }
    return box;
}

void checkIndexRange(const std::vector<Key>& keys, double voxelSize, const std::string& source)
{
    for (const Key& key : keys) {
        if (const std::optional<std::string> problem = indexRangeProblem(key, voxelSize)) {
            throw InputError(keyInSource(key, source) + *problem);
        }
    }
}

void checkFloatPrecision(const std::vector<Key>& keys, double voxelSize, const char* what, const std::string& source)
{
    const double limit = kMaxOriginDistanceVoxels * voxelSize;
    for (const Key& key : keys) {
        const BBoxd box = key.worldBounds();
        const double far = std::max({std::abs(box.min()[0]), std::abs(box.min()[1]), std::abs(box.min()[2]),
                                     std::abs(box.max()[0]), std::abs(box.max()[1]), std::abs(box.max()[2])});
        if (far <= limit) continue;
        std::ostringstream message;
        message.precision(3);
        message << keyInSource(key, source) << " reaches " << far
                << " units from the origin, where float coordinates are " << far * 0x1p-23
                << " apart, more than a sixteenth of the voxel size " << voxelSize << ": " << what
                << " would lose the geometry; move the scene nearer the origin or raise --voxel-size";
        throw InputError(message.str());
    }
}

double voxelCount(const openvdb::CoordBBox& box)
{
    if (box.empty()) return 0.0;
    double count = 1.0;
    for (int axis = 0; axis < 3; ++axis) count *= double(std::int64_t(box.max()[axis]) - box.min()[axis] + 1);
    return count;
}

double nodeCount(const openvdb::CoordBBox& box, int log2Edge)
{
    if (box.empty()) return 0.0;
    double count = 1.0;
    for (int axis = 0; axis < 3; ++axis) {
        const std::int64_t lo = std::int64_t(box.min()[axis]) >> log2Edge;
        const std::int64_t hi = std::int64_t(box.max()[axis]) >> log2Edge;
        count *= double(hi - lo + 1);
    }
    return count;
}

double treeBytes(const openvdb::CoordBBox& box)
{
    return nodeCount(box, 3) * kLeafBytes + nodeCount(box, 7) * kLevel1NodeBytes + nodeCount(box, 12) * kLevel2NodeBytes
        + 256.0; // and the root
}

} // namespace softvdb
