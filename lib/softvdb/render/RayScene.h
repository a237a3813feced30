#pragma once
/// @file RayScene.h
/// @brief Ray queries against the Magic surface, accelerated by Embree: the
/// surface as user geometry over SurfaceRegions (marched directly in the
/// exact field, no mesh), as the extracted mesh's triangles, or as both, the
/// mesh guiding the exact march. Embree is included by RayScene.cpp alone.

#include "softvdb/field/FieldSampler.h"
#include "softvdb/field/RayMarch.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/render/Camera.h"
#include "softvdb/render/GuideMesh.h"
#include "softvdb/render/SurfaceRegions.h"

#include <memory>
#include <optional>
#include <vector>

namespace softvdb {

struct SurfaceHit
{
    double t = 0.0;    ///< along the ray, world units
    Vec3d normal{0.0}; ///< outward unit normal
};

/// Where the exact march looks around a guide's hit, world units.
struct GuideWindow
{
    double before = 0.0; ///< the window opens this far before the hit
    double margin = 0.0; ///< it closes this far past where the mesh lies behind the guide, along the normal
    double after = 0.0;  ///< or, failing that or at the most, this far after the hit
};

class RayScene
{
public:
    /// Direct rendering: Embree user geometry, one primitive per region; a
    /// primitive's intersector marches the exact field through its box.
    /// `normalStep` is the central-difference step where the analytic gradient
    /// is undefined, world units.
    static std::unique_ptr<RayScene> fromField(SurfaceRegions regions, const FieldSampler& sampler,
                                               const MarchSettings& march, double normalStep);

    /// Mesh-guided exact hits. The guide (the mesh lifted to enclose the
    /// surface, GuideMesh.h) finds each hit, ahead of the surface; the exact
    /// field, marched as fromField's over [hit - before, hit + after],
    /// settles it. Where that window holds no crossing or opens inside the
    /// surface, `exact` (fromField's scene of the same keys) marches the
    /// whole ray. Occlusion is the mesh's, counting only the faces a ray
    /// enters through.
    static std::unique_ptr<RayScene> guided(const Mesh& mesh, const GuideMesh& guide, const GuideWindow& window,
                                            std::unique_ptr<RayScene> exact, const FieldSampler& sampler,
                                            const MarchSettings& march, double normalStep);

    /// Mesh rendering: Embree triangles (quads split), normals interpolated
    /// from the mesh's vertex normals.
    static std::unique_ptr<RayScene> fromMesh(const Mesh& mesh);

    virtual ~RayScene() = default;

    /// The nearest surface crossing in (tMin, tMax). Thread-safe.
    virtual std::optional<SurfaceHit> intersect(const Ray& ray, double tMin, double tMax) const = 0;

    /// Whether any surface lies in (tMin, tMax) along the ray. Thread-safe.
    virtual bool occluded(const Ray& ray, double tMin, double tMax) const = 0;

    /// Number of Embree primitives (regions or triangles).
    virtual std::size_t primitiveCount() const = 0;
};

} // namespace softvdb
