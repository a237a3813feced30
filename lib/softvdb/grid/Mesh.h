#pragma once
/// @file Mesh.h
/// @brief The Magic surface F = M as a polygon mesh, extracted from the summed field.

#include "softvdb/core/Defaults.h"
#include "softvdb/field/FieldSampler.h"
#include "softvdb/scene/FrameMotion.h"

#include <openvdb/openvdb.h>

#include <array>
#include <cstdint>
#include <vector>

namespace softvdb {

/// Triangles and quads over shared points, wound counter-clockwise seen from
/// outside (so the signed volume is positive), with unit per-vertex normals.
struct Mesh
{
    std::vector<openvdb::Vec3s> points;     ///< world units
    std::vector<openvdb::Vec3s> normals;    ///< one per point, outward
    std::vector<openvdb::Vec3s> colors;     ///< linear RGB, one per point; empty when not asked for
    std::vector<openvdb::Vec3s> velocities; ///< world units per second, one per point; empty for a still frame
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    /// Whether the vertices carry colours and velocities, even when there
    /// are none: a sequence's files keep one layout through an empty frame.
    bool colored = false, moving = false;

    std::size_t faceCount() const { return triangles.size() + quads.size(); }
    bool hasColors() const { return colors.size() == points.size() && (colored || !colors.empty()); }
    bool hasVelocities() const { return velocities.size() == points.size() && (moving || !velocities.empty()); }
};

struct MeshSettings
{
    double magic = kDefaultMagic; ///< iso value M
    /// OpenVDB's adaptivity in [0, 1]: 0 keeps every voxel-sized polygon,
    /// larger values merge flat regions into bigger ones.
    double adaptivity = 0.0;
};

/// Extracts F = M from the summed field with OpenVDB's volumeToMesh, turns the
/// polygons outwards (a fog field is inside-greater, so volumeToMesh winds them
/// inwards), and sets normals from the sampler's analytic gradient (central
/// differences of the exact field where that is undefined).
Mesh extractMesh(const openvdb::FloatGrid& field, const FieldSampler& sampler, const MeshSettings& settings);

/// extractMesh in two steps, so that a caller can free the grid before the
/// sampler is built: the polygons, turned outwards and welded (no normals)...
Mesh polygonize(const openvdb::FloatGrid& field, const MeshSettings& settings);
/// ...the same from a grid the caller gives up: it is dropped (freed, when
/// this held the last reference) as soon as OpenVDB has found the
/// polygons, before they are copied out of its pools.
Mesh polygonize(openvdb::FloatGrid::Ptr field, const MeshSettings& settings);
/// ...then the normals, with the grid's voxel size for the fallbacks' steps.
void setNormals(Mesh& mesh, const FieldSampler& sampler, double voxelSize);

/// How far from a vertex its attributes are looked for where no key
/// contributes at it: two voxels (world units), more than the distance from
/// an interpolated vertex to its edge's inside end.
inline double attributeSearchRadius(double voxelSize) { return 2.0 * voxelSize; }

/// Sets each vertex's colour to the key colours blended at it
/// (FieldSampler::color with that sharpness). A vertex where no key
/// contributes (at a small magic the surface meets the supports' edge) takes
/// the colour of the nearest point where one does, within
/// attributeSearchRadius(voxelSize); 0.8 grey where none is that near.
void colorMesh(Mesh& mesh, const FieldSampler& sampler, double sharpness, double voxelSize);

/// Sets each vertex's velocity: the field's motion at it (FrameMotion) times
/// the frame rate, in world units per second; taken where colorMesh takes
/// the colour.
void moveMesh(Mesh& mesh, const FieldSampler& sampler, const FrameMotion& motion, double framesPerSecond,
              double voxelSize);

} // namespace softvdb
