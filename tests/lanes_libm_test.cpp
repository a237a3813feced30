// core/LanesLibm.h: pow and exp on vector lanes give core/Libm.h's scalar
// bits in every lane, at every width this CPU runs, for ordinary arguments
// (the lanes' own path) and for every special one (zeros, subnormals,
// infinities, NaN, negative bases, results that overflow, underflow or
// round to 1, which the lanes hand to the scalar function).

#include <softvdb/core/LanesLibm.h>
#include <softvdb/core/Simd.h>
#include <softvdb/field/Kernel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

using namespace softvdb;

namespace {

template <typename D> inline void powBlock(const double* x, double y, double* out, std::size_t count)
{
    for (std::size_t i = 0; i < count; i += D::kWidth) lanes::powLanes(D::load(x + i), y).store(out + i);
}
template <typename D> inline void expBlock(const double* x, double* out, std::size_t count)
{
    for (std::size_t i = 0; i < count; i += D::kWidth) lanes::expLanes(D::load(x + i)).store(out + i);
}

void powSse2(const double* x, double y, double* out, std::size_t n) { powBlock<lanes::D2>(x, y, out, n); }
SOFTVDB_AVX_FUNCTION void powAvx(const double* x, double y, double* out, std::size_t n)
{
    powBlock<lanes::D4>(x, y, out, n);
}
SOFTVDB_AVX512_FUNCTION void powAvx512(const double* x, double y, double* out, std::size_t n)
{
    powBlock<lanes::D8>(x, y, out, n);
}
void expSse2(const double* x, double* out, std::size_t n) { expBlock<lanes::D2>(x, out, n); }
SOFTVDB_AVX_FUNCTION void expAvx(const double* x, double* out, std::size_t n) { expBlock<lanes::D4>(x, out, n); }
SOFTVDB_AVX512_FUNCTION void expAvx512(const double* x, double* out, std::size_t n) { expBlock<lanes::D8>(x, out, n); }

// Through a kernel unit's lanes, as the rows and gradients call them: an
// always-inline function compiled without the vector target in between.
template <typename D>
inline void blinnBlock(const KernelConstants& c, const double* q, double* value, double* slope, std::size_t count)
{
    for (std::size_t i = 0; i < count; i += D::kWidth) {
        BlinnKernel::valueLanes(c, D::load(q + i)).store(value + i);
        BlinnKernel::derivativeInsideLanes(c, D::load(q + i)).store(slope + i);
    }
}
using BlinnFunction = void (*)(const KernelConstants&, const double*, double*, double*, std::size_t);
void blinnSse2(const KernelConstants& c, const double* q, double* v, double* s, std::size_t n)
{
    blinnBlock<lanes::D2>(c, q, v, s, n);
}
SOFTVDB_AVX_FUNCTION void blinnAvx(const KernelConstants& c, const double* q, double* v, double* s, std::size_t n)
{
    blinnBlock<lanes::D4>(c, q, v, s, n);
}
SOFTVDB_AVX512_FUNCTION void blinnAvx512(const KernelConstants& c, const double* q, double* v, double* s, std::size_t n)
{
    blinnBlock<lanes::D8>(c, q, v, s, n);
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Bases: log-uniform over the normal range, many near 1 and in [0, 1] (the
/// gauges' range), and the special values, shuffled among them so that a
/// vector holds ordinary and special lanes together.
std::vector<double> bases()
{
    std::mt19937_64 random(20261222);
    std::uniform_real_distribution<double> exponent(-1022.0, 1023.0), unit(0.0, 1.0), near(-1e-9, 1e-9);
    std::vector<double> x;
    for (int i = 0; i < 60000; ++i) x.push_back(std::exp2(exponent(random)) * (1.0 + unit(random)));
    for (int i = 0; i < 60000; ++i) x.push_back(unit(random));
    for (int i = 0; i < 5000; ++i) x.push_back(1.0 + near(random));
    const double specials[] = {0.0,
                               -0.0,
                               1.0,
                               -1.0,
                               -2.5,
                               std::numeric_limits<double>::denorm_min(),
                               3e-310,
                               std::numeric_limits<double>::min(),
                               std::numeric_limits<double>::max(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::quiet_NaN(),
                               1e-300,
                               1e300};
    for (int i = 0; i < 4000; ++i) x.push_back(specials[i % std::size(specials)]);
    std::shuffle(x.begin(), x.end(), random);
    while (x.size() % 8) x.push_back(0.5);
    return x;
}

using PowFunction = void (*)(const double*, double, double*, std::size_t);
using ExpFunction = void (*)(const double*, double*, std::size_t);
struct Path
{
    SimdPath path;
    PowFunction pow;
    ExpFunction exp;
};
const Path kPaths[] = {
    {SimdPath::Sse2, powSse2, expSse2}, {SimdPath::Avx, powAvx, expAvx}, {SimdPath::Avx512, powAvx512, expAvx512}};

bool runs(SimdPath path)
{
    if (static_cast<int>(path) <= static_cast<int>(widestSimdPath())) return true;
    std::cout << "not on this CPU: " << simdPathName(path) << "\n";
    return false;
}

} // namespace

TEST(LanesLibm, PowLanesAreTheScalarPowBitForBit)
{
    const std::vector<double> x = bases();
    // The shapes' exponents (n, 2/n, n − 1, 2/n − 1 for n from 0.8 to 6),
    // negative, tiny, huge and special ones.
    const double exponents[] = {0.8,
                                2.0 / 0.8,
                                2.0 / 3.0,
                                5.1,
                                2.0 / 5.1,
                                1.7,
                                0.7,
                                -0.2,
                                1.0 / 3.0,
                                -3.0,
                                2.0,
                                0.5,
                                1e-70,
                                -1e-70,
                                1e70,
                                7e18,
                                0.0,
                                -0.0,
                                std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN(),
                                1075.5,
                                -1080.25};
    std::vector<double> out(x.size());
    for (const Path& path : kPaths) {
        if (!runs(path.path)) continue;
        for (const double y : exponents) {
            path.pow(x.data(), y, out.data(), x.size());
            for (std::size_t i = 0; i < x.size(); ++i) {
                const double expected = libm::pow(x[i], y);
                ASSERT_TRUE(sameBits(out[i], expected)) << simdPathName(path.path) << ": pow(" << x[i] << ", " << y
                                                        << ") = " << out[i] << ", the scalar " << expected;
            }
        }
    }
}

TEST(LanesLibm, ExpLanesAreTheScalarExpBitForBit)
{
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> wide(-760.0, 720.0), kernel(-30.0, 0.0), tiny(-1e-15, 1e-15);
    std::vector<double> x;
    for (int i = 0; i < 100000; ++i) x.push_back(wide(random));
    for (int i = 0; i < 100000; ++i) x.push_back(kernel(random)); // Blinn's −B·q
    for (int i = 0; i < 5000; ++i) x.push_back(tiny(random));
    const double specials[] = {0.0,
                               -0.0,
                               1e-300,
                               511.9,
                               512.0,
                               709.7,
                               709.8,
                               -708.0,
                               -745.2,
                               -746.0,
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::denorm_min()};
    for (int i = 0; i < 2000; ++i) x.push_back(specials[i % std::size(specials)]);
    std::shuffle(x.begin(), x.end(), random);
    while (x.size() % 8) x.push_back(0.5);
    std::vector<double> out(x.size());
    for (const Path& path : kPaths) {
        if (!runs(path.path)) continue;
        path.exp(x.data(), out.data(), x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double expected = libm::exp(x[i]);
            ASSERT_TRUE(sameBits(out[i], expected))
                << simdPathName(path.path) << ": exp(" << x[i] << ") = " << out[i] << ", the scalar " << expected;
        }
    }
}

TEST(LanesLibm, BlinnKernelLanesAreItsScalarValuesWithCentresAmongThem)
{
    // q = 0 (a key's centre) sends exp to the scalar function in one lane
    // while the others take the vector path.
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> q;
    for (int i = 0; i < 40000; ++i) q.push_back(i % 7 == 3 ? 0.0 : unit(random));
    std::vector<double> value(q.size()), slope(q.size());
    const struct
    {
        SimdPath path;
        BlinnFunction run;
    } paths[] = {{SimdPath::Sse2, blinnSse2}, {SimdPath::Avx, blinnAvx}, {SimdPath::Avx512, blinnAvx512}};
    for (const double blobbiness : {0.5, 3.0, 12.0}) {
        const Kernel kernel(KernelType::Blinn, blobbiness);
        for (const auto& path : paths) {
            if (!runs(path.path)) continue;
            path.run(kernel.constants(), q.data(), value.data(), slope.data(), q.size());
            for (std::size_t i = 0; i < q.size(); ++i) {
                ASSERT_TRUE(sameBits(value[i], BlinnKernel::value(kernel.constants(), q[i])))
                    << simdPathName(path.path) << " K(" << q[i] << ")";
                ASSERT_TRUE(sameBits(slope[i], BlinnKernel::derivativeInside(kernel.constants(), q[i])))
                    << simdPathName(path.path) << " K'(" << q[i] << ")";
            }
        }
    }
}
