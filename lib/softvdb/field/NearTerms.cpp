#include "softvdb/field/NearTerms.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace softvdb {

namespace {

bool isRound(const KeyEvaluator& key)
{
    const Falloff& falloff = key.falloff();
    return falloff.shape == Shape::Sphere || (falloff.shape == Shape::Superellipsoid && falloff.n == 2.0);
}

#if defined(__x86_64__)

template <typename Unit, typename = void> struct HasLanes : std::false_type
{};
template <typename Unit> struct HasLanes<
    Unit,
    std::void_t<decltype(Unit::valueLanes(std::declval<const KernelConstants&>(), std::declval<lanes::D2>())),
                decltype(Unit::derivativeInsideLanes(std::declval<const KernelConstants&>(),
                                                     std::declval<lanes::D2>()))>> : std::true_type
{};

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
    if (path == SimdPath::Scalar || !isRound(key)) return false;
    return withKernel(key.falloff().kernel.type(), [](auto unit) { return HasLanes<decltype(unit)>::value; });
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
    if (isRound(key)) {
        const bool sphere = key.falloff().shape == Shape::Sphere;
        withKernel(key.falloff().kernel.type(), [&](auto unit) {
            using Unit = decltype(unit);
            if constexpr (HasLanes<Unit>::value) {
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

} // namespace softvdb
