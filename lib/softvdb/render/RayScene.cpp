#include "softvdb/render/RayScene.h"

#include "softvdb/core/Error.h"
#include "softvdb/field/RayField.h"
#include "softvdb/field/RayLanes.h"

#include <embree3/rtcore.h>

#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

namespace softvdb {

namespace {

/// Embree's kernels for one instruction set on every CPU. Left to itself,
/// Embree picks the widest the CPU has (SSE4.2, AVX2, AVX-512), and their
/// triangle hits differ in the last bits, so the same render would differ
/// between two nodes of a farm. SSE2 is every x86-64 CPU's; it cost about 9%
/// of a `--surface mesh` render on the 2-core VM against its AVX-512.
constexpr const char* kEmbreeConfig = "isa=sse2";

/// The Embree device, with its error callback installed once: errors are
/// collected and thrown after the call that raised them.
class Device
{
public:
    Device()
        : mDevice(rtcNewDevice(kEmbreeConfig))
    {
        if (!mDevice) throw Error("Embree: cannot create a device");
        rtcSetDeviceErrorFunction(mDevice, &Device::onError, this);
    }
    ~Device() { rtcReleaseDevice(mDevice); }
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    RTCDevice get() const { return mDevice; }

    /// Throws the first error reported since the last check.
    void check(const char* what)
    {
        std::lock_guard<std::mutex> lock(mMutex);
        if (!mError.empty()) {
            const std::string message = "Embree: " + std::string(what) + ": " + mError;
            mError.clear();
            throw Error(message);
        }
    }

private:
    static void onError(void* self, RTCError, const char* message)
    {
        auto* device = static_cast<Device*>(self);
        std::lock_guard<std::mutex> lock(device->mMutex);
        if (device->mError.empty()) device->mError = message ? message : "unknown error";
    }

    RTCDevice mDevice;
    std::mutex mMutex;
    std::string mError;
};

RTCRayHit makeRayHit(const Ray& ray, double tMin, double tMax)
{
    RTCRayHit rh;
    rh.ray.org_x = float(ray.origin[0]);
    rh.ray.org_y = float(ray.origin[1]);
    rh.ray.org_z = float(ray.origin[2]);
    rh.ray.dir_x = float(ray.direction[0]);
    rh.ray.dir_y = float(ray.direction[1]);
    rh.ray.dir_z = float(ray.direction[2]);
    rh.ray.tnear = float(tMin);
    rh.ray.tfar = std::isfinite(tMax) ? float(tMax) : std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// Shared by both kinds: the device, one scene, a committed geometry.
class EmbreeRayScene : public RayScene
{
public:
    EmbreeRayScene()
        : mScene(rtcNewScene(mDevice.get()))
    {
        mDevice.check("new scene");
        rtcSetSceneBuildQuality(mScene, RTC_BUILD_QUALITY_HIGH);
    }
    ~EmbreeRayScene() override { rtcReleaseScene(mScene); }

    std::size_t primitiveCount() const override { return mPrimitives; }

    bool occluded(const Ray& ray, double tMin, double tMax) const override
    {
        if (!mayHit(ray, tMin, tMax)) return false;
        prepare(ray);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRay r = makeRayHit(ray, tMin, tMax).ray;
        rtcOccluded1(mScene, &context, &r);
        return r.tfar < 0.0f;
    }

protected:
    /// Attaches and commits; the geometry's buffers and callbacks must be set.
    void commit(RTCGeometry geometry, std::size_t primitives)
    {
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(mScene, geometry);
        rtcReleaseGeometry(geometry);
        rtcCommitScene(mScene);
        mDevice.check("building the scene");
        mPrimitives = primitives;
        RTCBounds b;
        rtcGetSceneBounds(mScene, &b);
        mBounds = primitives == 0
            ? BBoxd()
            : BBoxd(Vec3d(b.lower_x, b.lower_y, b.lower_z), Vec3d(b.upper_x, b.upper_y, b.upper_z));
    }

    /// Whether the ray's interval can meet the scene at all: most rays of a
    /// frame (the background, the ground's lit part) do not, and this test
    /// is far cheaper than a call into Embree.
    bool mayHit(const Ray& ray, double tMin, double tMax) const
    {
        double t0, t1;
        return mPrimitives > 0 && clipRayToBox(mBounds, ray.origin, ray.direction, tMin, tMax, t0, t1);
    }

    /// Called for each ray about to enter Embree, on the thread tracing it.
    virtual void prepare(const Ray&) const {}

    /// The nearest hit's t, primitive and barycentrics, if any.
    std::optional<RTCRayHit> trace(const Ray& ray, double tMin, double tMax) const
    {
        if (!mayHit(ray, tMin, tMax)) return std::nullopt;
        prepare(ray);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh = makeRayHit(ray, tMin, tMax);
        rtcIntersect1(mScene, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
        return rh;
    }

    Device mDevice;
    RTCScene mScene;
    std::size_t mPrimitives = 0;
    BBoxd mBounds; // of every primitive, as Embree holds them
};

// ---- Direct rendering: user geometry over the regions -----------------------

/// Each key as the current ray sees it, worked out at the first region of the
/// ray that needs it and reused by the rest: a ray crosses many regions, and
/// neighbouring regions share most of their keys. One per thread, since
/// Embree runs a single ray's callbacks on the thread that traces it.
struct RayKeyCache
{
    struct Entry
    {
        std::uint64_t ray = 0; // the ray this entry is for
        bool meets = false;    // whether that ray meets the key's support
        RayKey key;
    };
    const void* owner = nullptr;
    std::uint64_t ray = 0; // stamp of the ray being traced
    std::vector<Entry> entries;
    // The ray as Embree holds it (floats), with its inverse direction.
    Vec3d origin, direction, inverse;
    int originInside = -1; // whether F > M where the ray starts: -1 until asked
    RoundRayField lanes;   // a region's lines for the ray lanes, where its keys share them

    void begin(const void* scene, std::size_t keyCount, const Ray& r)
    {
        if (owner != scene || entries.size() != keyCount) {
            owner = scene;
            entries.assign(keyCount, Entry());
        }
        ++ray;
        originInside = -1;
        for (int a = 0; a < 3; ++a) {
            origin[a] = double(float(r.origin[a]));
            direction[a] = double(float(r.direction[a]));
            inverse[a] = 1.0 / direction[a];
        }
    }
};
thread_local RayKeyCache tRayKeys;

class FieldRayScene final : public EmbreeRayScene
{
public:
    FieldRayScene(SurfaceRegions regions, const FieldSampler& sampler, const MarchSettings& march, double normalStep)
        : mRegions(std::move(regions))
        , mSampler(sampler)
        , mMarch(march)
        , mNormalStep(normalStep)
    {
        RTCGeometry geometry = rtcNewGeometry(mDevice.get(), RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(geometry, unsigned(mRegions.regions.size()));
        rtcSetGeometryUserData(geometry, this);
        rtcSetGeometryBoundsFunction(geometry, &FieldRayScene::bounds, this);
        rtcSetGeometryIntersectFunction(geometry, &FieldRayScene::intersectRegion);
        rtcSetGeometryOccludedFunction(geometry, &FieldRayScene::occludedRegion);
        commit(geometry, mRegions.regions.size());
        const SimdPath path = simdPath();
        mRegionLanes.reserve(mRegions.regions.size());
        for (const SurfaceRegion& region : mRegions.regions) {
            mRegionLanes.push_back(sharedRoundRayLanes(sampler.evaluators(), mRegions.keys.data() + region.firstKey,
                                                       region.keyCount, path));
        }
    }

    std::optional<SurfaceHit> intersect(const Ray& ray, double tMin, double tMax) const override
    {
        const std::optional<RTCRayHit> rh = trace(ray, tMin, tMax);
        if (!rh) return std::nullopt;
        SurfaceHit hit;
        hit.t = rh->ray.tfar;
        const std::optional<Vec3d> n = mSampler.normal(ray.origin + ray.direction * hit.t, mNormalStep);
        hit.normal = n ? *n : -ray.direction;
        return hit;
    }

private:
    void prepare(const Ray& ray) const override { tRayKeys.begin(this, mSampler.evaluators().size(), ray); }

    static void bounds(const RTCBoundsFunctionArguments* args)
    {
        const auto* self = static_cast<const FieldRayScene*>(args->geometryUserPtr);
        const BBoxd& box = self->mRegions.regions[args->primID].bounds;
        // Round outwards so the float box holds the double one.
        const auto down = [](double v) { return std::nextafter(float(v), -INFINITY); };
        const auto up = [](double v) { return std::nextafter(float(v), INFINITY); };
        args->bounds_o->lower_x = down(box.min()[0]);
        args->bounds_o->lower_y = down(box.min()[1]);
        args->bounds_o->lower_z = down(box.min()[2]);
        args->bounds_o->upper_x = up(box.max()[0]);
        args->bounds_o->upper_y = up(box.max()[1]);
        args->bounds_o->upper_z = up(box.max()[2]);
    }

    /// The crossing inside region `primID` along a single ray, if any before tfar.
    std::optional<double> crossing(unsigned primID, const RTCRay& ray, CrossingQuery query) const
    {
        RayKeyCache& cache = tRayKeys;
        const Vec3d& origin = cache.origin;
        const Vec3d& direction = cache.direction;
        const SurfaceRegion& region = mRegions.regions[primID];
        double t0, t1;
        if (!clipRayToBoxInverse(region.bounds, origin, cache.inverse, ray.tnear, ray.tfar, t0, t1)) {
            return std::nullopt;
        }
        // The region's keys whose support the segment meets, in key order.
        constexpr std::uint32_t kInline = 64;
        std::array<const RayKey*, kInline> inlineKeys;
        std::vector<const RayKey*> manyKeys; // only for regions crowded beyond kInline keys
        const RayKey** active = inlineKeys.data();
        if (region.keyCount > kInline) {
            manyKeys.resize(region.keyCount);
            active = manyKeys.data();
        }
        std::uint32_t count = 0;
        const std::vector<KeyEvaluator>& evaluators = mSampler.evaluators();
        for (std::uint32_t i = 0; i < region.keyCount; ++i) {
            const std::uint32_t k = mRegions.keys[region.firstKey + i];
            RayKeyCache::Entry& entry = cache.entries[k];
            if (entry.ray != cache.ray) {
                entry.ray = cache.ray;
                entry.meets = evaluators[k].gaugeLine(origin, direction, entry.key.line);
                entry.key.key = &evaluators[k];
            }
            if (!entry.meets || entry.key.line.k1 < t0 || entry.key.line.k0 > t1) continue;
            active[count++] = &entry.key;
        }
        if (count == 0) return std::nullopt;
        const auto march = [&](const auto& field) -> std::optional<double> {
            // Most segments through a region pass the surface by: one bound on F
            // over the whole segment tells, before any marching.
            if (field.template bound<false>(t0, t1).high < mMarch.magic) return std::nullopt;
            const double entry = field.value(t0);
            if (entry > mMarch.magic && query == CrossingQuery::First && startsInside(cache, ray)) {
                // A camera inside the solid sees where F falls to M, the inner
                // side of the surface, not every region's entry (each would be a
                // hit at its box's face).
                MarchSettings negated = mMarch;
                negated.magic = -mMarch.magic;
                return firstCrossing(NegatedField{field}, t0, t1, negated, query, -entry);
            }
            return firstCrossing(field, t0, t1, mMarch, query, entry);
        };
        // The same bits either way; the lanes pay where a segment meets a few keys or more.
        if (count >= kRayLaneKeys && mRegionLanes[primID]) {
            cache.lanes.assign(*mRegionLanes[primID], active, count);
            return march(cache.lanes);
        }
        return march(RayField(active, count));
    }

    /// Whether F > M at the ray's start (asked once a ray, and only of a ray
    /// that meets F > M at a region's entry).
    bool startsInside(RayKeyCache& cache, const RTCRay& ray) const
    {
        if (cache.originInside < 0) {
            const Vec3d start = cache.origin + cache.direction * double(ray.tnear);
            cache.originInside = mSampler.value(start) > mMarch.magic ? 1 : 0;
        }
        return cache.originInside == 1;
    }

    static void intersectRegion(const RTCIntersectFunctionNArguments* args)
    {
        // rtcIntersect1 only: N is 1.
        if (!args->valid[0]) return;
        const auto* self = static_cast<const FieldRayScene*>(args->geometryUserPtr);
        auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
        const std::optional<double> t = self->crossing(args->primID, rh->ray, CrossingQuery::First);
        if (!t || !(*t < rh->ray.tfar)) return;
        rh->ray.tfar = float(*t);
        rh->hit.geomID = args->geomID;
        rh->hit.primID = args->primID;
        rh->hit.u = rh->hit.v = 0.0f;
        rh->hit.Ng_x = rh->hit.Ng_y = 0.0f;
        rh->hit.Ng_z = 1.0f;
        rh->hit.instID[0] = args->context->instID[0];
    }

    static void occludedRegion(const RTCOccludedFunctionNArguments* args)
    {
        if (!args->valid[0]) return;
        const auto* self = static_cast<const FieldRayScene*>(args->geometryUserPtr);
        auto* ray = reinterpret_cast<RTCRay*>(args->ray);
        if (self->crossing(args->primID, *ray, CrossingQuery::Any)) ray->tfar = -INFINITY;
    }

    SurfaceRegions mRegions;
    const FieldSampler& mSampler;
    MarchSettings mMarch;
    double mNormalStep;
    std::vector<const RoundRayLanes*> mRegionLanes; // each region's, where its keys share them
};

// ---- Mesh rendering: triangles ----------------------------------------------

/// Which faces of a mesh stop an occlusion ray.
enum class Occluders {
    AllFaces,
    /// Only faces the ray enters the solid through. A shading point on the
    /// exact surface can lie a little inside the mesh, which only
    /// approximates that surface; its shadow and occlusion rays then leave
    /// through the mesh's own nearby faces, and those must not shadow it.
    /// A ray from outside the solid enters any occluder before it leaves it.
    EnteredFaces,
};

class MeshRayScene final : public EmbreeRayScene
{
public:
    explicit MeshRayScene(const Mesh& mesh, Occluders occluders = Occluders::AllFaces)
        : mNormals(mesh.normals)
    {
        RTCGeometry geometry = rtcNewGeometry(mDevice.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
        if (occluders == Occluders::EnteredFaces)
            rtcSetGeometryOccludedFilterFunction(geometry, &MeshRayScene::enteredFacesOnly);
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.points.size()));
        for (std::size_t i = 0; i < mesh.points.size(); ++i) {
            for (int a = 0; a < 3; ++a) vertices[3 * i + a] = mesh.points[i][a];
        }
        const std::size_t triangles = mesh.triangles.size() + 2 * mesh.quads.size();
        mTriangles.reserve(triangles);
        for (const auto& t : mesh.triangles) mTriangles.push_back(t);
        for (const auto& q : mesh.quads) {
            mTriangles.emplace_back(q[0], q[1], q[2]);
            mTriangles.emplace_back(q[0], q[2], q[3]);
        }
        auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
        for (std::size_t i = 0; i < triangles; ++i) {
            for (int a = 0; a < 3; ++a) indices[3 * i + a] = mTriangles[i][a];
        }
        mDevice.check("mesh buffers");
        commit(geometry, triangles);
    }

    /// What an occlusion ray meets: a face that stops it, or only faces
    /// entered before `hintEnd`, which the caller must judge, or nothing.
    enum class Occlusion { Open, Occluded, Hinted };

    /// With EnteredFaces: a face entered before hintEnd does not stop the
    /// ray (traversal goes on) but makes the answer Hinted unless a face
    /// past it does. The answer does not depend on the order Embree meets them.
    Occlusion occlusion(const Ray& ray, double tMin, double hintEnd, double tMax) const
    {
        if (!mayHit(ray, tMin, tMax)) return Occlusion::Open;
        HintContext context;
        rtcInitIntersectContext(&context.base);
        context.hintEnd = float(hintEnd);
        RTCRay r = makeRayHit(ray, tMin, tMax).ray;
        rtcOccluded1(mScene, &context.base, &r);
        if (r.tfar < 0.0f) return Occlusion::Occluded;
        return context.hinted ? Occlusion::Hinted : Occlusion::Open;
    }

    bool occluded(const Ray& ray, double tMin, double tMax) const override
    {
        return occlusion(ray, tMin, -INFINITY, tMax) == Occlusion::Occluded;
    }

    std::optional<SurfaceHit> intersect(const Ray& ray, double tMin, double tMax) const override
    {
        const std::optional<RTCRayHit> rh = trace(ray, tMin, tMax);
        if (!rh) return std::nullopt;
        SurfaceHit hit;
        hit.t = rh->ray.tfar;
        // Embree's barycentrics: p = (1-u-v) v0 + u v1 + v v2.
        const openvdb::Vec3I& tri = mTriangles[rh->hit.primID];
        const double u = rh->hit.u, v = rh->hit.v;
        const Vec3d n =
            Vec3d(mNormals[tri[0]]) * (1.0 - u - v) + Vec3d(mNormals[tri[1]]) * u + Vec3d(mNormals[tri[2]]) * v;
        hit.normal = n.length() > 0.0 ? n.unit() : -ray.direction;
        return hit;
    }

    /// The nearest hit as Embree gives it (a mesh without normals can answer).
    std::optional<RTCRayHit> nearest(const Ray& ray, double tMin, double tMax) const { return trace(ray, tMin, tMax); }

    /// The triangle's vertices, as Embree holds them (quads split).
    const openvdb::Vec3I& triangle(unsigned primID) const { return mTriangles[primID]; }

private:
    /// Every occlusion query of this scene passes one (occlusion()), so the
    /// filter may read it.
    struct HintContext
    {
        RTCIntersectContext base; // first: Embree hands the filter its address
        float hintEnd = -INFINITY;
        bool hinted = false;
    };

    /// Embree's geometry normal is (v1 - v0) × (v2 - v0), outward for the
    /// mesh's counter-clockwise faces: a ray along it leaves the solid.
    static void enteredFacesOnly(const RTCFilterFunctionNArguments* args)
    {
        auto* context = reinterpret_cast<HintContext*>(args->context);
        const unsigned n = args->N;
        for (unsigned i = 0; i < n; ++i) {
            if (args->valid[i] != -1) continue;
            const float along = RTCRayN_dir_x(args->ray, n, i) * RTCHitN_Ng_x(args->hit, n, i)
                + RTCRayN_dir_y(args->ray, n, i) * RTCHitN_Ng_y(args->hit, n, i)
                + RTCRayN_dir_z(args->ray, n, i) * RTCHitN_Ng_z(args->hit, n, i);
            if (along > 0.0f) {
                args->valid[i] = 0;
            } else if (RTCRayN_tfar(args->ray, n, i) < context->hintEnd) {
                // The candidate hit's distance is in tfar while filters run.
                context->hinted = true;
                args->valid[i] = 0;
            }
        }
    }

    std::vector<openvdb::Vec3s> mNormals;
    std::vector<openvdb::Vec3I> mTriangles;
};

// ---- Mesh-guided exact hits --------------------------------------------------

/// The guide's march closes its brackets: the guided route's crossings need
/// not have the exact route's bits, only its tolerance.
MarchSettings closingBrackets(MarchSettings march)
{
    march.closeBrackets = true;
    return march;
}

/// The lifted mesh finds where a ray meets the surface, to within about a
/// voxel; the exact field, marched over a short window after that hit,
/// settles the crossing itself. Occlusion is the mesh's, but for a face
/// entered near the ray's start, which the exact field confirms.
class GuidedRayScene final : public RayScene
{
public:
    GuidedRayScene(const Mesh& mesh, const GuideMesh& guide, const GuideWindow& window, std::unique_ptr<RayScene> exact,
                   const FieldSampler& sampler, const MarchSettings& march, double normalStep)
        : mOccluders(mesh, Occluders::EnteredFaces)
        , mGuide(guide.mesh)
        , mLifts(guide.lifts)
        , mExact(std::move(exact))
        , mSampler(sampler)
        , mMarch(closingBrackets(march))
        , mNormalStep(normalStep)
        , mWindow(window)
    {}

    std::optional<SurfaceHit> intersect(const Ray& ray, double tMin, double tMax) const override
    {
        const std::optional<RTCRayHit> rh = mGuide.nearest(ray, tMin, tMax);
        if (!rh) return std::nullopt;
        const double guess = rh->ray.tfar;
        // The mesh lies about the lift behind the guide, along the face's
        // normal, so the crossing about lift / cos after the hit along the
        // ray; the window reaches twice that, and a margin.
        const openvdb::Vec3I& tri = mGuide.triangle(rh->hit.primID);
        const double u = rh->hit.u, v = rh->hit.v;
        const double lift = mLifts[tri[0]] * (1.0 - u - v) + mLifts[tri[1]] * u + mLifts[tri[2]] * v;
        const Vec3d ng(rh->hit.Ng_x, rh->hit.Ng_y, rh->hit.Ng_z);
        const double cosine = std::abs(ng.dot(ray.direction)) / std::max(ng.length() * ray.direction.length(), 1e-300);
        const double from = std::max(tMin, guess - mWindow.before);
        const double reach = std::min(mWindow.after, (2.0 * lift + mWindow.margin) / std::max(cosine, 0.05));
        // The guide encloses the surface, so F < M where the window opens, and
        // the window's first crossing is the ray's. A hit at the window's
        // very start means F ≥ M there instead: the surface comes earlier.
        if (std::optional<SurfaceHit> hit = settle(ray, from, std::min(tMax, guess + reach), tMin)) return hit;
        if (reach < mWindow.after) {
            if (std::optional<SurfaceHit> hit = settle(ray, from, std::min(tMax, guess + mWindow.after), tMin))
                return hit;
        }
        // The guide strays from the exact surface by more than the window
        // along this ray (a ray grazing the guide past the surface, a
        // feature below the voxel): the whole ray's exact march answers.
        return mExact->intersect(ray, tMin, tMax);
    }

    bool occluded(const Ray& ray, double tMin, double tMax) const override
    {
        // A shading point lies on the exact surface, which the mesh only
        // approximates: a ray leaving it at a grazing angle can enter the
        // mesh within a voxel or two where the two part (single dark pixels
        // on lit faces). So a face entered within the guide's window of the
        // start is only a hint: unless a face past the window stops the ray,
        // the exact field decides for the whole of it (the occluder hinted
        // at may reach past the window).
        switch (mOccluders.occlusion(ray, tMin, std::min(tMax, tMin + mWindow.after), tMax)) {
        case MeshRayScene::Occlusion::Open: return false;
        case MeshRayScene::Occlusion::Occluded: return true;
        case MeshRayScene::Occlusion::Hinted: break;
        }
        return mExact->occluded(ray, tMin, tMax);
    }

    std::size_t primitiveCount() const override { return mGuide.primitiveCount(); }

private:
    /// The exact crossing in [from, to], unless the march finds F ≥ M where
    /// the window opens (after the ray's own start). The window is a few
    /// voxels long: its keys come from the sampler's cells around it, and
    /// it is marched as the exact route marches a region, on the ray as
    /// Embree holds it (floats), without a trip through Embree's regions.
    std::optional<SurfaceHit> settle(const Ray& ray, double from, double to, double tMin) const
    {
        WindowKeys& w = tWindowKeys;
        Vec3d origin, direction;
        for (int a = 0; a < 3; ++a) {
            origin[a] = double(float(ray.origin[a]));
            direction[a] = double(float(ray.direction[a]));
        }
        const Vec3d a = origin + direction * from, b = origin + direction * to;
        const Vec3d lo(std::min(a[0], b[0]), std::min(a[1], b[1]), std::min(a[2], b[2]));
        const Vec3d hi(std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2]));
        const std::vector<KeyEvaluator>& evaluators = mSampler.evaluators();
        w.keys.clear();
        w.indices.clear();
        mSampler.forEachKeyMeeting(lo, hi, w.scratch, [&](std::uint32_t k) {
            RayKey key{GaugeLine(), &evaluators[k]};
            if (evaluators[k].gaugeLine(origin, direction, key.line) && key.line.k1 >= from && key.line.k0 <= to) {
                w.keys.push_back(key);
                w.indices.push_back(k);
            }
        });
        if (w.keys.empty()) return std::nullopt;
        w.pointers.resize(w.keys.size());
        for (std::size_t i = 0; i < w.keys.size(); ++i) w.pointers[i] = &w.keys[i];
        const std::uint32_t count = std::uint32_t(w.pointers.size());
        // The same bits either way (field/RayLanes.h).
        const RoundRayLanes* lanes =
            count >= kRayLaneKeys ? sharedRoundRayLanes(evaluators, w.indices.data(), count, mPath) : nullptr;
        if (lanes) w.lanes.assign(*lanes, w.pointers.data(), count);
        const std::optional<double> t = lanes
            ? firstCrossing(w.lanes, from, to, mMarch, CrossingQuery::First)
            : firstCrossing(RayField(w.pointers.data(), count), from, to, mMarch, CrossingQuery::First);
        if (!t || (from > tMin && *t <= from)) return std::nullopt;
        SurfaceHit hit;
        hit.t = *t;
        const std::optional<Vec3d> n = mSampler.normal(ray.origin + ray.direction * hit.t, mNormalStep);
        hit.normal = n ? *n : -ray.direction;
        return hit;
    }

    /// A window's keys, per thread (Embree is not involved: the thread that
    /// settles a hit is the one tracing its ray).
    struct WindowKeys
    {
        std::vector<RayKey> keys;
        std::vector<const RayKey*> pointers;
        std::vector<std::uint32_t> scratch, indices; // indices: of the keys
        RoundRayField lanes;
    };
    static thread_local WindowKeys tWindowKeys;

    MeshRayScene mOccluders;
    MeshRayScene mGuide;
    std::vector<float> mLifts;
    std::unique_ptr<RayScene> mExact;
    const FieldSampler& mSampler;
    MarchSettings mMarch;
    double mNormalStep;
    GuideWindow mWindow;
    SimdPath mPath = simdPath();
};
thread_local GuidedRayScene::WindowKeys GuidedRayScene::tWindowKeys;

} // namespace

std::unique_ptr<RayScene> RayScene::guided(const Mesh& mesh, const GuideMesh& guide, const GuideWindow& window,
                                           std::unique_ptr<RayScene> exact, const FieldSampler& sampler,
                                           const MarchSettings& march, double normalStep)
{
    return std::make_unique<GuidedRayScene>(mesh, guide, window, std::move(exact), sampler, march, normalStep);
}

std::unique_ptr<RayScene> RayScene::fromField(SurfaceRegions regions, const FieldSampler& sampler,
                                              const MarchSettings& march, double normalStep)
{
    return std::make_unique<FieldRayScene>(std::move(regions), sampler, march, normalStep);
}

std::unique_ptr<RayScene> RayScene::fromMesh(const Mesh& mesh) { return std::make_unique<MeshRayScene>(mesh); }

} // namespace softvdb
