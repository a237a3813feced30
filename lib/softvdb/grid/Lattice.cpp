#include "softvdb/grid/Lattice.h"

#include "softvdb/core/Error.h"

#include <cmath>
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
    return openvdb::math::Transform::createLinearTransform(voxelSize);
}

openvdb::CoordBBox keyIndexBounds(const Key& key, double voxelSize)
{
    const BBoxd world = key.worldBounds();
    openvdb::Coord lo, hi;
    for (int axis = 0; axis < 3; ++axis) {
        const double a = std::ceil(world.min()[axis] / voxelSize);
        const double b = std::floor(world.max()[axis] / voxelSize);
        if (!(std::abs(a) < kMaxIndex && std::abs(b) < kMaxIndex)) {
            std::ostringstream message;
            message << (key.sourceLine > 0 ? "key at line " + std::to_string(key.sourceLine) : std::string("a key"))
                    << " reaches voxel index " << (std::abs(a) > std::abs(b) ? a : b)
                    << " along axis " << "xyz"[axis] << ", beyond OpenVDB's coordinate range; use a larger voxel size";
            throw InputError(message.str());
        }
        lo[axis] = int(a);
        hi[axis] = int(b);
    }
    return openvdb::CoordBBox(lo, hi);
}

std::uint64_t voxelCount(const openvdb::CoordBBox& box)
{
    return box.empty() ? 0 : std::uint64_t(box.volume());
}

std::uint64_t leafCount(const openvdb::CoordBBox& box)
{
    if (box.empty()) return 0;
    std::uint64_t count = 1;
    for (int axis = 0; axis < 3; ++axis) {
        const std::int64_t lo = box.min()[axis] & ~(kLeafDim - 1);
        const std::int64_t hi = box.max()[axis] & ~(kLeafDim - 1);
        count *= std::uint64_t((hi - lo) / kLeafDim + 1);
    }
    return count;
}

} // namespace softvdb
