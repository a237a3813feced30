#include "softvdb/grid/RoundRows.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/grid/Lattice.h"

#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace softvdb {

namespace {

using openvdb::Coord;
using openvdb::CoordBBox;
using FloatLeaf = openvdb::FloatTree::LeafNodeType;
using ActiveMask = openvdb::util::NodeMask<3>;

#if defined(__x86_64__)

template <typename Unit, typename = void> struct HasLanes : std::false_type
{};
template <typename Unit> struct HasLanes<
    Unit, std::void_t<decltype(Unit::valueLanes(std::declval<const KernelConstants&>(), std::declval<lanes::D2>()))>>
    : std::true_type
{};

/// fillRows' sphere loop (Rasterize.cpp) D::kWidth voxels at a time: per
/// row, t0 at the span's first voxel k0, then t = t0 + dt·(k - k0), q = |t|²,
/// the term where q < 1 and K(q) ≠ 0, with the scalar loop's operations in
/// its order. The lanes cover the leaf's whole row of 8, so each chunk is
/// stored as one masked write and the row's active bits are one byte.
template <typename D, typename Unit, RowWrite Write>
inline bool rows(const KeyEvaluator& key, double voxelSize, const CoordBBox& span, float* values, ActiveMask& active,
                 const KernelConstants& constants)
{
    const Vec3d dt = key.gaugeStep(Vec3d(0.0, 0.0, voxelSize));
    const D dtx(dt[0]), dty(dt[1]), dtz(dt[2]), weight(key.signedWeight());
    const int k0 = span.min().z();
    const int first = k0 & (kLeafDim - 1); // the span's first voxel in the leaf's row
    const double count = double(span.max().z() - k0 + 1);
    const D fromZero = D::iota(0.0);
    // A sphere's or an axis-aligned ellipsoid's row moves only t_z: t_x =
    // t0_x + 0·k is t0_x (a zero's sign aside, which its square drops), so
    // the lanes' t_x² + t_y² is the row's one number, taken once. Where it
    // is 1 or more, q = that + t_z² is too (rounding is monotone): no voxel.
    const bool alongZ = dt[0] == 0.0 && dt[1] == 0.0;
    bool any = false;
    for (int i = span.min().x(); i <= span.max().x(); ++i) {
        for (int j = span.min().y(); j <= span.max().y(); ++j) {
            const Vec3d t0 = key.gaugeCoordinates(Vec3d(i, j, k0) * voxelSize);
            const double across = t0[0] * t0[0] + t0[1] * t0[1];
            if (alongZ && !(across < 1.0)) continue;
            const D t0x(t0[0]), t0y(t0[1]), t0z(t0[2]), acrossLanes(across);
            const openvdb::Index rowStart = FloatLeaf::coordToOffset(Coord(i, j, k0)) - openvdb::Index(first);
            unsigned rowBits = 0;
            for (int l = 0; l < kLeafDim; l += D::kWidth) {
                const D k = fromZero + double(l - first); // k - k0, exact small integers
                const auto inSpan = (k >= 0.0) & (k < count);
                if (bits(inSpan) == 0) continue;
                const D tz = t0z + dtz * k;
                D q;
                if (alongZ) {
                    q = acrossLanes + tz * tz;
                } else {
                    const D tx = t0x + dtx * k, ty = t0y + dty * k;
                    q = tx * tx + ty * ty + tz * tz;
                }
                const auto inside = (q < 1.0) & inSpan;
                if (bits(inside) == 0) continue;
                const D f = select(inside, Unit::valueLanes(constants, q), D(0.0));
                const unsigned nonzero = bits(f != D(0.0));
                if (nonzero == 0) continue;
                if constexpr (Write == RowWrite::Store) {
                    storeFloats(values + rowStart + l, weight * f, nonzero);
                } else {
                    addFloats(values + rowStart + l, weight * f, nonzero);
                }
                rowBits |= nonzero << l;
            }
            if (rowBits == 0) continue;
            // A leaf row is one byte of the mask: offsets i·64 + j·8 + (k & 7).
            active.template getWord<std::uint8_t>(rowStart >> 3) |= std::uint8_t(rowBits);
            any = true;
        }
    }
    return any;
}

template <typename Unit, RowWrite Write> bool rowsSse2(const KeyEvaluator& key, double h, const CoordBBox& span,
                                                       float* values, ActiveMask& active,
                                                       const KernelConstants& constants)
{
    return rows<lanes::D2, Unit, Write>(key, h, span, values, active, constants);
}

template <typename Unit, RowWrite Write>
SOFTVDB_AVX_FUNCTION bool rowsAvx(const KeyEvaluator& key, double h, const CoordBBox& span, float* values,
                                  ActiveMask& active, const KernelConstants& constants)
{
    return rows<lanes::D4, Unit, Write>(key, h, span, values, active, constants);
}

template <typename Unit, RowWrite Write>
SOFTVDB_AVX512_FUNCTION bool rowsAvx512(const KeyEvaluator& key, double h, const CoordBBox& span, float* values,
                                        ActiveMask& active, const KernelConstants& constants)
{
    return rows<lanes::D8, Unit, Write>(key, h, span, values, active, constants);
}

template <typename Unit, RowWrite Write> bool rowsOn(SimdPath path, const KeyEvaluator& key, double h,
                                                     const CoordBBox& span, float* values, ActiveMask& active,
                                                     const KernelConstants& constants)
{
    switch (path) {
    case SimdPath::Avx512: return rowsAvx512<Unit, Write>(key, h, span, values, active, constants);
    case SimdPath::Avx: return rowsAvx<Unit, Write>(key, h, span, values, active, constants);
    case SimdPath::Sse2: return rowsSse2<Unit, Write>(key, h, span, values, active, constants);
    case SimdPath::Scalar: break;
    }
    throw std::logic_error("fillRoundRows on the scalar path (see roundRowsRun)");
}

#endif

} // namespace

bool roundRowsRun(KernelType kernel, SimdPath path)
{
#if defined(__x86_64__)
    if (path == SimdPath::Scalar) return false;
    return withKernel(kernel, [](auto unit) { return HasLanes<decltype(unit)>::value; });
#else
    (void)kernel;
    (void)path;
    return false;
#endif
}

bool fillRoundRows(const KeyEvaluator& key, double voxelSize, const CoordBBox& span, float* values, ActiveMask& active,
                   SimdPath path, RowWrite write)
{
#if defined(__x86_64__)
    const Kernel& kernel = key.falloff().kernel;
    return withKernel(kernel.type(), [&](auto unit) -> bool {
        using Unit = decltype(unit);
        if constexpr (HasLanes<Unit>::value) {
            if (write == RowWrite::Store) {
                return rowsOn<Unit, RowWrite::Store>(path, key, voxelSize, span, values, active, kernel.constants());
            }
            return rowsOn<Unit, RowWrite::Add>(path, key, voxelSize, span, values, active, kernel.constants());
        }
        throw std::logic_error("fillRoundRows without lanes for this key (see roundRowsRun)");
    });
#else
    (void)key, (void)voxelSize, (void)span, (void)values, (void)active, (void)path, (void)write;
    throw std::logic_error("fillRoundRows without lanes on this CPU (see roundRowsRun)");
#endif
}

} // namespace softvdb
