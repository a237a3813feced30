#pragma once
/// @file GuideMesh.h
/// @brief The mesh that guides the exact march to each hit: the band mesh
/// with every vertex lifted along its normal until the mesh encloses the
/// exact surface, so a ray meets the guide before it meets the surface.

#include "softvdb/field/FieldSampler.h"
#include "softvdb/grid/Mesh.h"

namespace softvdb {

/// How far the guide lifts a vertex, in voxels.
struct GuideLift
{
    /// Times the estimated distance to the surface: the estimate is first
    /// order, and sharp features (creases, tips of exponents < 1) bend more
    /// between two vertices than their normals tell.
    double safety = 5.0;
    double floor = 0.05; ///< at least, for the float rounding of Embree's vertices and rays
    double cap = 1.5;    ///< at most (voxels): beyond, the exact march of the whole ray takes over
};

/// The guide's mesh and how far each of its vertices was lifted, world units.
struct GuideMesh
{
    Mesh mesh; ///< points and faces, no normals
    std::vector<float> lifts;
};

/// A copy of `mesh` (which has its normals) whose each vertex moves out along
/// its normal by an estimate of how far inside the exact surface the mesh
/// can lie near it: the vertex's own depth, (F − M)/|∇F| where F > M, plus
/// the sag of the surface over its edges, |nᵢ − nⱼ|·|pᵢ − pⱼ|/8 (a chord of
/// length L on a curve of curvature κ lies κL²/8 inside it, and
/// κ ≈ |nᵢ − nⱼ|/L), each times `lift.safety`, within [floor, cap] voxels.
GuideMesh liftedToEnclose(const Mesh& mesh, const FieldSampler& sampler, double magic, double voxelSize,
                          const GuideLift& lift = {});

} // namespace softvdb
