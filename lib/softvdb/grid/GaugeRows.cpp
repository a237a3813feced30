#include "softvdb/grid/GaugeRows.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/ShapeLanes.h"
#include "softvdb/grid/Lattice.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace softvdb {

namespace {

using openvdb::Coord;
using openvdb::CoordBBox;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using ActiveMask = openvdb::util::NodeMask<3>;

#if defined(__x86_64__)

using lanes::powerLanes;

/// fillRows' loop (Rasterize.cpp) D::kWidth voxels at a time: per row, t0 at
/// the span's first voxel k0 and the row cut to the key's support as there,
/// then t = t0 + dt·(k - k0) and Falloff::value's operations in its order.
template <typename D, typename Unit, bool kCylinder>
inline bool rows(const KeyEvaluator& key, double voxelSize, const CoordBBox& span, float* values, ActiveMask& active,
                 const KernelConstants& constants)
{
    const Vec3d dt = key.gaugeStep(Vec3d(0.0, 0.0, voxelSize));
    const D dtx(dt[0]), dty(dt[1]), dtz(dt[2]), weight(key.signedWeight());
    const double n = key.falloff().n, rootExponent = 2.0 / n;
    const int k0 = span.min().z();
    const int first = k0 & (kLeafDim - 1); // the span's first voxel in the leaf's row
    const D fromZero = D::iota(0.0);
    bool any = false;
    for (int i = span.min().x(); i <= span.max().x(); ++i) {
        for (int j = span.min().y(); j <= span.max().y(); ++j) {
            const Vec3d t0 = key.gaugeCoordinates(Vec3d(i, j, k0) * voxelSize);
            double m0, m1;
            if (!key.supportInterval(t0, dt, m0, m1)) continue;
            m0 -= 1e-9;
            m1 += 1e-9;
            const int lo = std::max(k0, k0 + int(std::ceil(std::clamp(m0, -1.0, double(kLeafDim)))));
            const int hi = std::min(span.max().z(), k0 + int(std::floor(std::clamp(m1, -1.0, double(kLeafDim)))));
            if (lo > hi) continue;
            const double from = double(lo - k0), to = double(hi - k0);
            const D t0x(t0[0]), t0y(t0[1]), t0z(t0[2]);
            const openvdb::Index rowStart = FloatLeaf::coordToOffset(Coord(i, j, k0)) - openvdb::Index(first);
            unsigned rowBits = 0;
            for (int l = (lo - k0 + first) & ~(D::kWidth - 1); l <= hi - k0 + first; l += D::kWidth) {
                const D k = fromZero + double(l - first); // k - k0, exact small integers
                const auto inSpan = (k >= from) & (k < to + 0.5);
                const D tx = t0x + dtx * k, ty = t0y + dty * k, tz = t0z + dtz * k;
                // Falloff::value's box: 0 where any |t_i| > 1 (t is finite).
                const auto live = inSpan & (abs(tx) <= 1.0) & (abs(ty) <= 1.0) & (abs(tz) <= 1.0);
                unsigned inside = bits(live);
                if (inside == 0) continue;
                // The other lanes get 1/2, which takes pow's main path.
                const D ax = select(live, abs(tx), D(0.5)), ay = select(live, abs(ty), D(0.5)),
                        az = select(live, abs(tz), D(0.5));
                D q;
                if constexpr (kCylinder) {
                    const D radial =
                        n == 2.0 ? tx * tx + ty * ty : powerLanes(powerLanes(ax, n) + powerLanes(ay, n), rootExponent);
                    const D axial = tz * tz;
                    q = select(radial < axial, axial, radial); // std::max(radial, axial)
                } else {
                    const D s = powerLanes(ax, n) + powerLanes(ay, n) + powerLanes(az, n);
                    const auto below = live & (s < 1.0);
                    inside = bits(below);
                    if (inside == 0) continue;
                    q = powerLanes(select(below, s, D(0.5)), rootExponent);
                }
                inside &= bits(q < 1.0);
                if (inside == 0) continue;
                const D f = Unit::valueLanes(constants, q);
                const unsigned nonzero = inside & bits(f != D(0.0));
                if (nonzero == 0) continue;
                storeFloats(values + rowStart + l, weight * f, nonzero);
                rowBits |= nonzero << l;
            }
            if (rowBits == 0) continue;
            active.template getWord<std::uint8_t>(rowStart >> 3) |= std::uint8_t(rowBits);
            any = true;
        }
    }
    return any;
}

template <typename Unit, bool kCylinder> bool rowsSse2(const KeyEvaluator& key, double h, const CoordBBox& span,
                                                       float* values, ActiveMask& active,
                                                       const KernelConstants& constants)
{
    return rows<lanes::D2, Unit, kCylinder>(key, h, span, values, active, constants);
}

template <typename Unit, bool kCylinder>
SOFTVDB_AVX_FUNCTION bool rowsAvx(const KeyEvaluator& key, double h, const CoordBBox& span, float* values,
                                  ActiveMask& active, const KernelConstants& constants)
{
    return rows<lanes::D4, Unit, kCylinder>(key, h, span, values, active, constants);
}

template <typename Unit, bool kCylinder>
SOFTVDB_AVX512_FUNCTION bool rowsAvx512(const KeyEvaluator& key, double h, const CoordBBox& span, float* values,
                                        ActiveMask& active, const KernelConstants& constants)
{
    return rows<lanes::D8, Unit, kCylinder>(key, h, span, values, active, constants);
}

template <bool kCylinder> bool dispatch(const KeyEvaluator& key, double h, const CoordBBox& span, float* values,
                                        ActiveMask& active, SimdPath path)
{
    const Kernel& kernel = key.falloff().kernel;
    return withKernel(kernel.type(), [&](auto unit) -> bool {
        using Unit = decltype(unit);
        switch (path) {
        case SimdPath::Avx512: return rowsAvx512<Unit, kCylinder>(key, h, span, values, active, kernel.constants());
        case SimdPath::Avx: return rowsAvx<Unit, kCylinder>(key, h, span, values, active, kernel.constants());
        case SimdPath::Sse2: return rowsSse2<Unit, kCylinder>(key, h, span, values, active, kernel.constants());
        case SimdPath::Scalar: break;
        }
        throw std::logic_error("fillGaugeRows on the scalar path (see gaugeRowsRun)");
    });
}

#endif

} // namespace

bool gaugeRowsRun(const Falloff& falloff, SimdPath path)
{
#if defined(__x86_64__)
    if (path == SimdPath::Scalar) return false;
    // A superellipsoid of n = 2 is an ellipsoid: RoundRows' (its value has
    // another form).
    return (falloff.shape == Shape::Superellipsoid && falloff.n != 2.0) || falloff.shape == Shape::Cylinder;
#else
    (void)falloff;
    (void)path;
    return false;
#endif
}

bool fillGaugeRows(const KeyEvaluator& key, double voxelSize, const CoordBBox& span, float* values, ActiveMask& active,
                   SimdPath path)
{
#if defined(__x86_64__)
    if (key.falloff().shape == Shape::Cylinder) return dispatch<true>(key, voxelSize, span, values, active, path);
    return dispatch<false>(key, voxelSize, span, values, active, path);
#else
    (void)key, (void)voxelSize, (void)span, (void)values, (void)active, (void)path;
    throw std::logic_error("fillGaugeRows without lanes on this CPU (see gaugeRowsRun)");
#endif
}

} // namespace softvdb
