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

openvdb::Vec3SGrid::Ptr colorOverBand(const openvdb::FloatGrid& surface, const FieldSampler& sampler,
                                      double sharpness)
{
    openvdb::Vec3SGrid::Ptr cd = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    cd->setTransform(surface.transform().copy());
    cd->setName("Cd");
    cd->setGridClass(openvdb::GRID_UNKNOWN);
    cd->setVectorType(openvdb::VEC_INVARIANT);
    const Vec3d fallback(0.8);
    const auto colorAt = [&](const openvdb::Vec3d& index) {
        return openvdb::Vec3s(sampler.color(Vec3d(surface.transform().indexToWorld(index)), fallback, sharpness));
    };

    // The inside tiles (the level set's inactive negative tiles) with the
    // colour at their centre, then the band's voxels, which never share space
    // with a tile.
    struct Tile
    {
        openvdb::Index level;
        openvdb::CoordBBox box;
        openvdb::Vec3s color;
    };
    std::vector<Tile> tiles;
    auto it = surface.tree().cbeginValueAll();
    it.setMaxDepth(openvdb::FloatTree::ValueAllCIter::LEAF_DEPTH - 1);  // tiles only, not every voxel
    for (; it; ++it) {
        if (it.isTileValue() && *it < 0.0f) tiles.push_back({it.getLevel(), it.getBoundingBox(), openvdb::Vec3s(0.0f)});
    }
    tbb::parallel_for(std::size_t(0), tiles.size(), [&](std::size_t i) {
        const openvdb::CoordBBox& box = tiles[i].box;
        tiles[i].color = colorAt((box.min().asVec3d() + box.max().asVec3d()) * 0.5);
    });
    for (const Tile& tile : tiles) cd->tree().addTile(tile.level, tile.box.min(), tile.color, true);
    cd->tree().topologyUnion(surface.tree());
    openvdb::tree::LeafManager<openvdb::Vec3STree> leaves(cd->tree());
    leaves.foreach([&](openvdb::Vec3STree::LeafNodeType& leaf, std::size_t) {
        for (auto it = leaf.beginValueOn(); it; ++it) it.setValue(colorAt(it.getCoord().asVec3d()));
    });
    return cd;
}

} // namespace softvdb
