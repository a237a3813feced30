#include "softvdb/field/GaugeGradients.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/ShapeLanes.h"

#include <stdexcept>

namespace softvdb {

namespace {

#if defined(__x86_64__)

using lanes::powerLanes;
using lanes::signOfLanes;

/// Key::gradient with GaugeShape::superellipseGradient, D::kWidth points at
/// a time: local = Rᵀ(x − p) as openvdb's Mat3 · Vec3 sums it, t = local /
/// axes, ∂f/∂t as superellipseGradient takes it (0 outside the support and,
/// for n ≥ 1, at the centre), then R·(∂f/∂t / axes)·s·w.
template <typename D, typename Unit, bool kCylinder>
inline bool gradients(const Key& key, std::size_t count, const double* x, const double* y, const double* z, double* gx,
                      double* gy, double* gz)
{
    const Mat3d localFromWorld = key.worldFromLocal.transpose();
    const double* m = localFromWorld.asPointer();
    const double* r = key.worldFromLocal.asPointer();
    const D cx(key.center[0]), cy(key.center[1]), cz(key.center[2]);
    const D ax(key.axes[0]), ay(key.axes[1]), az(key.axes[2]);
    const double signedWeight = key.sign * key.weight;
    const KernelConstants& constants = key.kernel.constants();
    const double n = key.n;
    bool finite = true;
    for (std::size_t h = 0; h < count; h += D::kWidth) {
        const D dx = D::load(x + h) - cx, dy = D::load(y + h) - cy, dz = D::load(z + h) - cz;
        const D lx = dx * m[0] + dy * m[1] + dz * m[2];
        const D ly = dx * m[3] + dy * m[4] + dz * m[5];
        const D lz = dx * m[6] + dy * m[7] + dz * m[8];
        const D tx = lx / ax, ty = ly / ay, tz = lz / az;
        const D abx = abs(tx), aby = abs(ty), abz = abs(tz);
        D s = powerLanes(abx, n) + powerLanes(aby, n);
        if constexpr (!kCylinder) s = s + powerLanes(abz, n);
        const D radial = powerLanes(s, 2.0 / n);
        const D axial = kCylinder ? tz * tz : D(0.0);
        const D q = select(radial < axial, axial, radial); // std::max(radial, axial)
        const auto inside = q < 1.0;
        const auto beyondCentre = q > 0.0;
        D dTx, dTy, dTz;
        if (n == 2.0) {
            dTx = 2.0 * tx;
            dTy = 2.0 * ty;
            dTz = kCylinder ? D(0.0) : 2.0 * tz;
        } else {
            const D scale = 2.0 * lanes::powLanes(s, 2.0 / n - 1.0);
            dTx = scale * lanes::powLanes(abx, n - 1.0) * signOfLanes(tx);
            dTy = scale * lanes::powLanes(aby, n - 1.0) * signOfLanes(ty);
            dTz = kCylinder ? D(0.0) : scale * lanes::powLanes(abz, n - 1.0) * signOfLanes(tz);
        }
        if constexpr (kCylinder) {
            // The axial term's where it is the larger (radial < axial).
            const auto axialWins = radial < axial;
            dTx = select(axialWins, D(0.0), dTx);
            dTy = select(axialWins, D(0.0), dTy);
            dTz = select(axialWins, 2.0 * tz, dTz);
        }
        const D k = Unit::derivativeInsideLanes(constants, select(inside, q, D(0.0)));
        // 0 outside the support and at the centre.
        const auto live = inside & beyondCentre;
        dTx = select(live, dTx * k, D(0.0));
        dTy = select(live, dTy * k, D(0.0));
        dTz = select(live, dTz * k, D(0.0));
        const D gxl = dTx / ax, gyl = dTy / ay, gzl = dTz / az;
        const D wx = (gxl * r[0] + gyl * r[1] + gzl * r[2]) * signedWeight;
        const D wy = (gxl * r[3] + gyl * r[4] + gzl * r[5]) * signedWeight;
        const D wz = (gxl * r[6] + gyl * r[7] + gzl * r[8]) * signedWeight;
        const unsigned bad = bits((gxl * 0.0) != (gxl * 0.0)) | bits((gyl * 0.0) != (gyl * 0.0))
            | bits((gzl * 0.0) != (gzl * 0.0)) | (n < 1.0 ? bits(inside) & ~bits(beyondCentre) : 0u);
        const unsigned mine = count - h >= unsigned(D::kWidth) ? (1u << D::kWidth) - 1 : (1u << (count - h)) - 1;
        if (bad & mine) finite = false;
        wx.store(gx + h);
        wy.store(gy + h);
        wz.store(gz + h);
    }
    return finite;
}

template <typename Unit, bool kCylinder> bool gradientsSse2(const Key& key, std::size_t count, const double* x,
                                                            const double* y, const double* z, double* gx, double* gy,
                                                            double* gz)
{
    return gradients<lanes::D2, Unit, kCylinder>(key, count, x, y, z, gx, gy, gz);
}

template <typename Unit, bool kCylinder>
SOFTVDB_AVX_FUNCTION bool gradientsAvx(const Key& key, std::size_t count, const double* x, const double* y,
                                       const double* z, double* gx, double* gy, double* gz)
{
    return gradients<lanes::D4, Unit, kCylinder>(key, count, x, y, z, gx, gy, gz);
}

template <typename Unit, bool kCylinder>
SOFTVDB_AVX512_FUNCTION bool gradientsAvx512(const Key& key, std::size_t count, const double* x, const double* y,
                                             const double* z, double* gx, double* gy, double* gz)
{
    return gradients<lanes::D8, Unit, kCylinder>(key, count, x, y, z, gx, gy, gz);
}

template <bool kCylinder> bool dispatch(const Key& key, std::size_t count, const double* x, const double* y,
                                        const double* z, double* gx, double* gy, double* gz, SimdPath path)
{
    return withKernel(key.kernel.type(), [&](auto unit) -> bool {
        using Unit = decltype(unit);
        switch (path) {
        case SimdPath::Avx512: return gradientsAvx512<Unit, kCylinder>(key, count, x, y, z, gx, gy, gz);
        case SimdPath::Avx: return gradientsAvx<Unit, kCylinder>(key, count, x, y, z, gx, gy, gz);
        case SimdPath::Sse2: return gradientsSse2<Unit, kCylinder>(key, count, x, y, z, gx, gy, gz);
        case SimdPath::Scalar: break;
        }
        throw std::logic_error("gaugeGradients on the scalar path (see gaugeGradientLanesRun)");
    });
}

#endif

} // namespace

bool gaugeGradientLanesRun(const Key& key, SimdPath path)
{
#if defined(__x86_64__)
    return path != SimdPath::Scalar && (key.shape == Shape::Superellipsoid || key.shape == Shape::Cylinder);
#else
    (void)key;
    (void)path;
    return false;
#endif
}

bool gaugeGradients(const Key& key, std::size_t count, const double* x, const double* y, const double* z, double* gx,
                    double* gy, double* gz, SimdPath path)
{
#if defined(__x86_64__)
    if (key.shape == Shape::Cylinder) return dispatch<true>(key, count, x, y, z, gx, gy, gz, path);
    return dispatch<false>(key, count, x, y, z, gx, gy, gz, path);
#else
    (void)key, (void)count, (void)x, (void)y, (void)z, (void)gx, (void)gy, (void)gz, (void)path;
    throw std::logic_error("gaugeGradients without lanes on this CPU (see gaugeGradientLanesRun)");
#endif
}

} // namespace softvdb
