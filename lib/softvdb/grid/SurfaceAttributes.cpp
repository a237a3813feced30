#include "softvdb/grid/SurfaceAttributes.h"

#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tree/LeafManager.h>

#include <tbb/parallel_for.h>

#include <vector>

namespace softvdb {

openvdb::FloatGrid::Ptr densityFromLevelSet(const openvdb::FloatGrid& surface)
{
    openvdb::FloatGrid::Ptr density = surface.deepCopy();
    openvdb::tools::sdfToFogVolume(*density);
    density->setName("density");
    density->setGridClass(openvdb::GRID_FOG_VOLUME);
    return density;
}

namespace {

/// A Vec3 grid on the level set's topology: `at(index-space point)` at every
/// active band voxel, and on each inside tile its value at the tile's centre
/// (the band's leaves never share space with a tile).
template <typename At>
openvdb::Vec3SGrid::Ptr overBand(const openvdb::FloatGrid& surface, const char* name, openvdb::VecType type, At&& at)
{
    openvdb::Vec3SGrid::Ptr grid = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    grid->setTransform(surface.transform().copy());
    grid->setName(name);
    grid->setGridClass(openvdb::GRID_UNKNOWN);
    grid->setVectorType(type);
    struct Tile
    {
        openvdb::Index level;
        openvdb::CoordBBox box;
        openvdb::Vec3s value;
    };
    std::vector<Tile> tiles;
    auto it = surface.tree().cbeginValueAll();
    it.setMaxDepth(openvdb::FloatTree::ValueAllCIter::LEAF_DEPTH - 1); // tiles only, not every voxel
    for (; it; ++it) {
        if (it.isTileValue() && *it < 0.0f) tiles.push_back({it.getLevel(), it.getBoundingBox(), openvdb::Vec3s(0.0f)});
    }
    tbb::parallel_for(std::size_t(0), tiles.size(), [&](std::size_t i) {
        const openvdb::CoordBBox& box = tiles[i].box;
        tiles[i].value = at((box.min().asVec3d() + box.max().asVec3d()) * 0.5);
    });
    for (const Tile& tile : tiles) grid->tree().addTile(tile.level, tile.box.min(), tile.value, true);
    grid->tree().topologyUnion(surface.tree());
    openvdb::tree::LeafManager<openvdb::Vec3STree> leaves(grid->tree());
    leaves.foreach ([&](openvdb::Vec3STree::LeafNodeType& leaf, std::size_t) {
        for (auto v = leaf.beginValueOn(); v; ++v) v.setValue(at(v.getCoord().asVec3d()));
    });
    return grid;
}

} // namespace

openvdb::Vec3SGrid::Ptr colorOverBand(const openvdb::FloatGrid& surface, const FieldSampler& sampler, double sharpness)
{
    const Vec3d fallback(0.8);
    return overBand(surface, "Cd", openvdb::VEC_INVARIANT, [&](const openvdb::Vec3d& index) {
        return openvdb::Vec3s(sampler.color(Vec3d(surface.transform().indexToWorld(index)), fallback, sharpness));
    });
}

openvdb::Vec3SGrid::Ptr velocityOverBand(const openvdb::FloatGrid& surface, const FieldSampler& sampler,
                                         const FrameMotion& motion, double framesPerSecond)
{
    return overBand(surface, "v", openvdb::VEC_CONTRAVARIANT_RELATIVE, [&](const openvdb::Vec3d& index) {
        const Vec3d world(surface.transform().indexToWorld(index));
        return openvdb::Vec3s(motion.velocity(sampler, world) * framesPerSecond);
    });
}

} // namespace softvdb
