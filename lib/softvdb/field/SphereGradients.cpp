#include "softvdb/field/SphereGradients.h"

#include "softvdb/core/Lanes.h"
#include "softvdb/core/LanesLibm.h"
#include "softvdb/field/Kernel.h"

#include <stdexcept>
#include <type_traits>
#include <utility>

namespace softvdb {

namespace {

#if defined(__x86_64__)

template <typename Unit, typename = void> struct HasLanes : std::false_type
{};
template <typename Unit>
struct HasLanes<Unit,
                std::void_t<decltype(Unit::derivativeInsideLanes(std::declval<const KernelConstants&>(),
                                                                 std::declval<lanes::D2>()))>> : std::true_type
{};

/// Key::gradient's sphere case, D::kWidth points at a time: local = Rᵀ(x − p)
/// and R·(∂f/∂t / axes) as openvdb's Mat3 · Vec3 sums them, t = local / axes,
/// q = |t|², ∂f/∂t = t · 2K'(q) inside the ball and 0 outside.
template <typename D, typename Unit> inline bool gradients(const Key& key, std::size_t count, const double* x,
                                                           const double* y, const double* z, double* gx, double* gy,
                                                           double* gz)
{
    const Mat3d localFromWorld = key.worldFromLocal.transpose();
    const double* m = localFromWorld.asPointer();
    const double* r = key.worldFromLocal.asPointer();
    const D cx(key.center[0]), cy(key.center[1]), cz(key.center[2]);
    const D ax(key.axes[0]), ay(key.axes[1]), az(key.axes[2]);
    const double signedWeight = key.sign * key.weight;
    const KernelConstants& constants = key.kernel.constants();
    bool finite = true;
    for (std::size_t h = 0; h < count; h += D::kWidth) {
        const D dx = D::load(x + h) - cx, dy = D::load(y + h) - cy, dz = D::load(z + h) - cz;
        const D lx = dx * m[0] + dy * m[1] + dz * m[2];
        const D ly = dx * m[3] + dy * m[4] + dz * m[5];
        const D lz = dx * m[6] + dy * m[7] + dz * m[8];
        const D tx = lx / ax, ty = ly / ay, tz = lz / az;
        const D q = tx * tx + ty * ty + tz * tz;
        const auto inside = q < 1.0;
        const D k2 = select(inside, 2.0 * Unit::derivativeInsideLanes(constants, q), D(0.0));
        const D gxl = (tx * k2) / ax, gyl = (ty * k2) / ay, gzl = (tz * k2) / az;
        const D wx = (gxl * r[0] + gyl * r[1] + gzl * r[2]) * signedWeight;
        const D wy = (gxl * r[3] + gyl * r[4] + gzl * r[5]) * signedWeight;
        const D wz = (gxl * r[6] + gyl * r[7] + gzl * r[8]) * signedWeight;
        // x · 0 is NaN exactly where x is not finite.
        const unsigned bad =
            bits((gxl * 0.0) != (gxl * 0.0)) | bits((gyl * 0.0) != (gyl * 0.0)) | bits((gzl * 0.0) != (gzl * 0.0));
        const unsigned live = count - h >= unsigned(D::kWidth) ? (1u << D::kWidth) - 1 : (1u << (count - h)) - 1;
        if (bad & bits(inside) & live) finite = false;
        wx.store(gx + h);
        wy.store(gy + h);
        wz.store(gz + h);
    }
    return finite;
}

template <typename Unit> bool gradientsSse2(const Key& key, std::size_t count, const double* x, const double* y,
                                            const double* z, double* gx, double* gy, double* gz)
{
    return gradients<lanes::D2, Unit>(key, count, x, y, z, gx, gy, gz);
}

template <typename Unit> SOFTVDB_AVX_FUNCTION bool gradientsAvx(const Key& key, std::size_t count, const double* x,
                                                                const double* y, const double* z, double* gx,
                                                                double* gy, double* gz)
{
    return gradients<lanes::D4, Unit>(key, count, x, y, z, gx, gy, gz);
}

template <typename Unit> SOFTVDB_AVX512_FUNCTION bool gradientsAvx512(const Key& key, std::size_t count,
                                                                      const double* x, const double* y, const double* z,
                                                                      double* gx, double* gy, double* gz)
{
    return gradients<lanes::D8, Unit>(key, count, x, y, z, gx, gy, gz);
}

#endif

} // namespace

bool sphereGradientLanesRun(KernelType kernel, SimdPath path)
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

bool sphereGradients(const Key& key, std::size_t count, const double* x, const double* y, const double* z, double* gx,
                     double* gy, double* gz, SimdPath path)
{
#if defined(__x86_64__)
    return withKernel(key.kernel.type(), [&](auto unit) -> bool {
        using Unit = decltype(unit);
        if constexpr (HasLanes<Unit>::value) {
            switch (path) {
            case SimdPath::Avx512: return gradientsAvx512<Unit>(key, count, x, y, z, gx, gy, gz);
            case SimdPath::Avx: return gradientsAvx<Unit>(key, count, x, y, z, gx, gy, gz);
            case SimdPath::Sse2: return gradientsSse2<Unit>(key, count, x, y, z, gx, gy, gz);
            case SimdPath::Scalar: break;
            }
        }
        throw std::logic_error("sphereGradients without lanes for this key (see sphereGradientLanesRun)");
    });
#else
    (void)key, (void)count, (void)x, (void)y, (void)z, (void)gx, (void)gy, (void)gz, (void)path;
    throw std::logic_error("sphereGradients without lanes on this CPU (see sphereGradientLanesRun)");
#endif
}

} // namespace softvdb
