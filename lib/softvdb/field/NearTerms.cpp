#include "softvdb/field/NearTerms.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/KernelLanes.h"
#include "softvdb/field/RayLanes.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace softvdb {

namespace {

#if defined(__x86_64__)

/// |a| where a is not NaN; a NaN stays a NaN, which every comparison
/// below treats as std::abs's NaN.
template <typename D> SOFTVDB_LANE_INLINE D magnitude(D a) { return select(a < 0.0, D(0.0) - a, a); }

/// The scalar code, D::kWidth points at a time:
/// * BBoxd::isInside: x > min − 10⁻¹⁵ and x < max + 10⁻¹⁵ on each axis;
/// * t = G·(x − p) as openvdb's Mat3 · Vec3 sums it, q = |t|²;
/// * mayReachWithin: no |t_i| − r_i > 1, and q against (1 + max r_i)²
///   with its margin, where the square root decides;
/// * Falloff::value: 0 where some |t_i| > 1 or q ≥ 1, else K(q);
/// * the gradient where f ≠ 0: the sphere's t · 2K'(q), the
///   superellipsoid's (2t) · K'(q) (0 at q = 0), then (∂f/∂t · G) · s·w
///   as openvdb's Vec3 · Mat3 sums it.
template <typename D, typename Unit, bool kSphere>
inline void addTerms(const KeyEvaluator& key, const BBoxd& box, bool everywhere, double radius,
                     const NearTermSums& sums, std::uint64_t* reaches, std::uint64_t* undefined)
{
    const double* m = key.gaugeFromWorld().asPointer();
    const D cx(key.center()[0]), cy(key.center()[1]), cz(key.center()[2]);
    const double signedWeight = key.signedWeight();
    const KernelConstants& constants = key.falloff().kernel.constants();
    const Vec3d& inverseAxes = key.inverseAxes();
    double r[3], roundReach = 0.0;
    for (int i = 0; i < 3; ++i) {
        r[i] = radius * inverseAxes[i];
        roundReach = std::max(roundReach, r[i]);
    }
    const double edge = (1.0 + roundReach) * (1.0 + roundReach);
    const double inner = edge * (1.0 - 1e-12), outer = edge * (1.0 + 1e-12);
    const double tolerance = openvdb::math::Tolerance<double>::value();
    double low[3], high[3];
    for (int i = 0; i < 3; ++i) {
        low[i] = box.min()[i] - tolerance;
        high[i] = box.max()[i] + tolerance;
    }
    for (std::size_t h = 0; h < sums.count; h += D::kWidth) {
        const unsigned live =
            sums.count - h >= std::size_t(D::kWidth) ? (1u << D::kWidth) - 1 : (1u << (sums.count - h)) - 1;
        const D x = D::load(sums.x + h), y = D::load(sums.y + h), z = D::load(sums.z + h);
        const auto inBox = (x > low[0]) & (x < high[0]) & (y > low[1]) & (y < high[1]) & (z > low[2]) & (z < high[2]);
        const unsigned boxBits = everywhere ? live : bits(inBox) & live;
        if (!boxBits) continue;
        const D dx = x - cx, dy = y - cy, dz = z - cz;
        const D tx = dx * m[0] + dy * m[1] + dz * m[2];
        const D ty = dx * m[3] + dy * m[4] + dz * m[5];
        const D tz = dx * m[6] + dy * m[7] + dz * m[8];
        const D ax = magnitude(tx), ay = magnitude(ty), az = magnitude(tz);
        const D q = tx * tx + ty * ty + tz * tz;
        // √q − reach > 1 matters only in the margin, where q < inner fails
        // and q > outer does too; elsewhere the comparisons of q settle it.
        const auto far = (ax - r[0] > 1.0) | (ay - r[1] > 1.0) | (az - r[2] > 1.0) | (q > outer)
            | ((sqrt(q) - roundReach > 1.0) & (q >= inner));
        const unsigned reach = boxBits & ~bits(far);
        if (!reach) continue;
        const auto outside = (ax > 1.0) | (ay > 1.0) | (az > 1.0) | (q >= 1.0);
        const D f = select(outside, D(0.0), Unit::valueLanes(constants, q));
        const D k = Unit::derivativeInsideLanes(constants, q);
        D gtx, gty, gtz;
        if constexpr (kSphere) {
            const D k2 = 2.0 * k;
            gtx = tx * k2, gty = ty * k2, gtz = tz * k2;
        } else {
            const auto centre = q != D(0.0);
            gtx = select(centre, (2.0 * tx) * k, D(0.0));
            gty = select(centre, (2.0 * ty) * k, D(0.0));
            gtz = select(centre, (2.0 * tz) * k, D(0.0));
        }
        const auto nonZero = f != D(0.0);
        const D gx = select(nonZero, (gtx * m[0] + gty * m[3] + gtz * m[6]) * signedWeight, D(0.0));
        const D gy = select(nonZero, (gtx * m[1] + gty * m[4] + gtz * m[7]) * signedWeight, D(0.0));
        const D gz = select(nonZero, (gtx * m[2] + gty * m[5] + gtz * m[8]) * signedWeight, D(0.0));
        // x · 0 is NaN exactly where x is not finite.
        const unsigned bad =
            bits(((gx * 0.0) != (gx * 0.0)) | ((gy * 0.0) != (gy * 0.0)) | ((gz * 0.0) != (gz * 0.0))) & reach;
        // Out of reach a lane adds +0, which leaves a sum without −0 as it is.
        D addF = select(far, D(0.0), signedWeight * f);
        D addX = select(far, D(0.0), gx), addY = select(far, D(0.0), gy), addZ = select(far, D(0.0), gz);
        if (!everywhere) {
            addF = select(inBox, addF, D(0.0));
            addX = select(inBox, addX, D(0.0));
            addY = select(inBox, addY, D(0.0));
            addZ = select(inBox, addZ, D(0.0));
        }
        (D::load(sums.f + h) + addF).store(sums.f + h);
        (D::load(sums.gx + h) + addX).store(sums.gx + h);
        (D::load(sums.gy + h) + addY).store(sums.gy + h);
        (D::load(sums.gz + h) + addZ).store(sums.gz + h);
        reaches[h / 64] |= std::uint64_t(reach) << (h % 64);
        undefined[h / 64] |= std::uint64_t(bad) << (h % 64);
    }
}

/// KeyEvaluator::gaugeLine of a round key (fitSupport's round case: no
/// slab of the box, the ellipsoid's chord), D::kWidth points at a time, each
/// sum and comparison as the scalar code writes it: t0 = G·(x − p),
/// dt = G·direction, a = |dt|², kv = −b/a with b = t0·dt, qv = |t(kv)|²,
/// and the chord kv ± √((1 − qv)/a) where a > 0.
template <typename D> inline void lines(const KeyEvaluator& key, std::size_t count, const double* x, const double* y,
                                        const double* z, const double* ux, const double* uy, const double* uz,
                                        RayKey* out, std::uint64_t wanted, std::uint64_t& fits)
{
    const double* m = key.gaugeFromWorld().asPointer();
    const D cx(key.center()[0]), cy(key.center()[1]), cz(key.center()[2]);
    for (std::size_t h = 0; h < count; h += D::kWidth) {
        const unsigned live = count - h >= std::size_t(D::kWidth) ? (1u << D::kWidth) - 1 : (1u << (count - h)) - 1;
        const unsigned asked = unsigned(wanted >> h) & live;
        if (!asked) continue;
        const D dx = D::load(x + h) - cx, dy = D::load(y + h) - cy, dz = D::load(z + h) - cz;
        const D t0 = dx * m[0] + dy * m[1] + dz * m[2];
        const D t1 = dx * m[3] + dy * m[4] + dz * m[5];
        const D t2 = dx * m[6] + dy * m[7] + dz * m[8];
        const D vx = D::load(ux + h), vy = D::load(uy + h), vz = D::load(uz + h);
        const D d0 = vx * m[0] + vy * m[1] + vz * m[2];
        const D d1 = vx * m[3] + vy * m[4] + vz * m[5];
        const D d2 = vx * m[6] + vy * m[7] + vz * m[8];
        const D a = ((D(0.0) + d0 * d0) + d1 * d1) + d2 * d2;
        const D b = ((D(0.0) + t0 * d0) + t1 * d1) + t2 * d2;
        const auto sloped = a > 0.0;
        const D kv = select(sloped, ((-1.0) * b) / a, D(0.0));
        const D v0 = t0 + d0 * kv, v1 = t1 + d1 * kv, v2 = t2 + d2 * kv;
        const D qv = ((D(0.0) + v0 * v0) + v1 * v1) + v2 * v2;
        const D half = sqrt((1.0 - qv) / a);
        const D low = kv - half, high = kv + half;
        // std::max(−∞, low) and std::min(+∞, high), NaN included.
        const D k0 = select(sloped, select(D(-INFINITY) < low, low, D(-INFINITY)), D(-INFINITY));
        const D k1 = select(sloped, select(high < D(INFINITY), high, D(INFINITY)), D(INFINITY));
        const unsigned ok = ~bits(qv >= 1.0) & bits(k0 <= k1) & asked;
        double l[11][D::kWidth];
        t0.store(l[0]), t1.store(l[1]), t2.store(l[2]), d0.store(l[3]), d1.store(l[4]), d2.store(l[5]);
        k0.store(l[6]), k1.store(l[7]), a.store(l[8]), kv.store(l[9]), qv.store(l[10]);
        for (int lane = 0; lane < D::kWidth; ++lane) {
            if (!(asked >> lane & 1u)) continue;
            RayKey& r = out[h + lane];
            r.key = &key;
            r.line.t0 = Vec3d(l[0][lane], l[1][lane], l[2][lane]);
            r.line.dt = Vec3d(l[3][lane], l[4][lane], l[5][lane]);
            r.line.k0 = l[6][lane];
            r.line.k1 = l[7][lane];
            r.line.a = l[8][lane];
            r.line.kv = l[9][lane];
            r.line.qv = l[10][lane];
        }
        fits |= std::uint64_t(ok) << h;
    }
}

void linesSse2(const KeyEvaluator& key, std::size_t count, const double* x, const double* y, const double* z,
               const double* ux, const double* uy, const double* uz, RayKey* out, std::uint64_t wanted,
               std::uint64_t& fits)
{
    lines<lanes::D2>(key, count, x, y, z, ux, uy, uz, out, wanted, fits);
}

SOFTVDB_AVX_FUNCTION void linesAvx(const KeyEvaluator& key, std::size_t count, const double* x, const double* y,
                                   const double* z, const double* ux, const double* uy, const double* uz, RayKey* out,
                                   std::uint64_t wanted, std::uint64_t& fits)
{
    lines<lanes::D4>(key, count, x, y, z, ux, uy, uz, out, wanted, fits);
}

SOFTVDB_AVX512_FUNCTION void linesAvx512(const KeyEvaluator& key, std::size_t count, const double* x, const double* y,
                                         const double* z, const double* ux, const double* uy, const double* uz,
                                         RayKey* out, std::uint64_t wanted, std::uint64_t& fits)
{
    lines<lanes::D8>(key, count, x, y, z, ux, uy, uz, out, wanted, fits);
}

template <typename Unit, bool kSphere> void addSse2(const KeyEvaluator& key, const BBoxd& box, bool everywhere,
                                                    double radius, const NearTermSums& sums, std::uint64_t* reaches,
                                                    std::uint64_t* undefined)
{
    addTerms<lanes::D2, Unit, kSphere>(key, box, everywhere, radius, sums, reaches, undefined);
}

template <typename Unit, bool kSphere>
SOFTVDB_AVX_FUNCTION void addAvx(const KeyEvaluator& key, const BBoxd& box, bool everywhere, double radius,
                                 const NearTermSums& sums, std::uint64_t* reaches, std::uint64_t* undefined)
{
    addTerms<lanes::D4, Unit, kSphere>(key, box, everywhere, radius, sums, reaches, undefined);
}

template <typename Unit, bool kSphere>
SOFTVDB_AVX512_FUNCTION void addAvx512(const KeyEvaluator& key, const BBoxd& box, bool everywhere, double radius,
                                       const NearTermSums& sums, std::uint64_t* reaches, std::uint64_t* undefined)
{
    addTerms<lanes::D8, Unit, kSphere>(key, box, everywhere, radius, sums, reaches, undefined);
}

template <typename Unit, bool kSphere> void addOn(SimdPath path, const KeyEvaluator& key, const BBoxd& box,
                                                  bool everywhere, double radius, const NearTermSums& sums,
                                                  std::uint64_t* reaches, std::uint64_t* undefined)
{
    switch (path) {
    case SimdPath::Avx512: return addAvx512<Unit, kSphere>(key, box, everywhere, radius, sums, reaches, undefined);
    case SimdPath::Avx: return addAvx<Unit, kSphere>(key, box, everywhere, radius, sums, reaches, undefined);
    case SimdPath::Sse2: return addSse2<Unit, kSphere>(key, box, everywhere, radius, sums, reaches, undefined);
    case SimdPath::Scalar: break;
    }
    throw std::logic_error("addNearTerms on the scalar path (see nearTermLanesRun)");
}

#endif

} // namespace

bool nearTermLanesRun(const KeyEvaluator& key, SimdPath path)
{
#if defined(__x86_64__)
    if (path == SimdPath::Scalar || !roundRayKey(key)) return false;
    return withKernel(key.falloff().kernel.type(), [](auto unit) { return KernelHasLanes<decltype(unit)>::value; });
#else
    (void)key;
    (void)path;
    return false;
#endif
}

void addNearTerms(const KeyEvaluator& key, const BBoxd& box, bool everywhere, double radius, const NearTermSums& sums,
                  std::uint64_t* reaches, std::uint64_t* undefined, SimdPath path)
{
#if defined(__x86_64__)
    if (roundRayKey(key)) {
        const bool sphere = key.falloff().shape == Shape::Sphere;
        withKernel(key.falloff().kernel.type(), [&](auto unit) {
            using Unit = decltype(unit);
            if constexpr (KernelHasLanes<Unit>::value) {
                if (sphere) return addOn<Unit, true>(path, key, box, everywhere, radius, sums, reaches, undefined);
                return addOn<Unit, false>(path, key, box, everywhere, radius, sums, reaches, undefined);
            }
            throw std::logic_error("addNearTerms without lanes for this kernel (see nearTermLanesRun)");
        });
        return;
    }
#else
    (void)key, (void)box, (void)everywhere, (void)radius, (void)sums, (void)reaches, (void)undefined, (void)path;
#endif
    throw std::logic_error("addNearTerms for a key it does not run (see nearTermLanesRun)");
}

void addNearLines(const KeyEvaluator& key, std::size_t count, std::uint64_t wanted, const double* x, const double* y,
                  const double* z, const double* dx, const double* dy, const double* dz, RayKey* lines,
                  std::uint64_t& fits, SimdPath path)
{
#if defined(__x86_64__)
    if (roundRayKey(key) && count <= 64) {
        switch (path) {
        case SimdPath::Avx512: return linesAvx512(key, count, x, y, z, dx, dy, dz, lines, wanted, fits);
        case SimdPath::Avx: return linesAvx(key, count, x, y, z, dx, dy, dz, lines, wanted, fits);
        case SimdPath::Sse2: return linesSse2(key, count, x, y, z, dx, dy, dz, lines, wanted, fits);
        case SimdPath::Scalar: break;
        }
    }
#else
    (void)key, (void)count, (void)wanted, (void)x, (void)y, (void)z, (void)dx, (void)dy, (void)dz, (void)lines,
        (void)fits, (void)path;
#endif
    throw std::logic_error("addNearLines for a key or path it does not run (see nearTermLanesRun)");
}

} // namespace softvdb
