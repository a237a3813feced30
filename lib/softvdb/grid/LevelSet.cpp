#include "softvdb/grid/LevelSet.h"

#include "softvdb/grid/Rasterize.h"

#include <openvdb/tools/MeshToVolume.h>

namespace softvdb {

openvdb::FloatGrid::Ptr buildLevelSet(const Mesh& mesh, double voxelSize, double halfWidthVoxels)
{
    const auto xform = voxelTransform(voxelSize);
    // meshToLevelSet takes world-space points and finds the sign by flood
    // fill, so it depends on the mesh being closed, not on its winding.
    auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, mesh.points, mesh.triangles,
                                                                   mesh.quads, float(halfWidthVoxels));
    grid->setName("surface");
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    return grid;
}

} // namespace softvdb
