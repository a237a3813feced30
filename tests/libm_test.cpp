// core/Libm.h: the elementary functions whose bits do not depend on the
// CPU, against glibc's (within an ULP, exactly on the special values), and
// consistent among themselves. That they are glibc's non-FMA pow and exp bit
// for bit, and that no output changes with glibc's paths, cpu_paths_test
// checks by running the outputs under GLIBC_TUNABLES.

#include <softvdb/core/Libm.h>
#include <softvdb/core/Simd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

using namespace softvdb;

namespace {

/// How many doubles lie between a and b (0 for equal bits, or both NaN).
std::int64_t ulpsApart(double a, double b)
{
    if (std::isnan(a) && std::isnan(b)) return 0;
    if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<std::int64_t>::max();
    const auto ordered = [](double x) {
        std::int64_t i;
        std::memcpy(&i, &x, sizeof i);
        return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
    };
    const std::int64_t d = ordered(a) - ordered(b);
    return d < 0 ? -d : d;
}

} // namespace

TEST(Libm, PowIsGlibcsWithinAnUlpAndExactlyOnSpecialValues)
{
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::int64_t worst = 0, differing = 0;
    const int count = 2000000;
    for (int i = 0; i < count; ++i) {
        // The field's arguments (gauge terms in [0, 4], exponents n, 2/n and
        // n - 1 for n in [0.8, 6]), and the whole range of doubles.
        const double n = 0.8 + 5.2 * unit(random);
        double x = 4.0 * unit(random), y = i % 3 == 0 ? n : i % 3 == 1 ? 2.0 / n : n - 1.0;
        if (i % 4 == 3) {
            x = std::ldexp(unit(random), int(unit(random) * 2100.0) - 1074);
            y = (unit(random) - 0.5) * 400.0;
        }
        const std::int64_t d = ulpsApart(libm::pow(x, y), std::pow(x, y));
        worst = std::max(worst, d);
        differing += d != 0;
    }
    EXPECT_LE(worst, 1);
    // glibc is correctly rounded on most arguments, and so is this.
    EXPECT_LT(double(differing) / count, 1e-2);

    const double special[] = {0.0,       -0.0,    1.0,      -1.0,      2.0,
                              -2.0,      0.5,     3.0,      -3.0,      0x1p-1074,
                              0x1p-1022, 1e300,   INFINITY, -INFINITY, std::numeric_limits<double>::quiet_NaN(),
                              1e-20,     0x1p-70, 1e20};
    for (const double x : special) {
        for (const double y : special) {
            const double a = libm::pow(x, y), b = std::pow(x, y);
            EXPECT_EQ(ulpsApart(a, b), 0) << "pow(" << x << ", " << y << ") = " << a << ", glibc " << b;
            if (a == 0.0 && b == 0.0) {
                EXPECT_EQ(std::signbit(a), std::signbit(b)) << "pow(" << x << ", " << y << ")";
            }
        }
    }
}

TEST(Libm, ExpIsGlibcsWithinAnUlp)
{
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> wide(-760.0, 720.0), narrow(-10.0, 0.0);
    std::int64_t worst = 0;
    for (int i = 0; i < 2000000; ++i) {
        const double x = i % 2 ? wide(random) : narrow(random); // blinn's exp(-b q), and everything
        worst = std::max(worst, ulpsApart(libm::exp(x), std::exp(x)));
    }
    EXPECT_LE(worst, 1);
    for (const double x : {0.0, -0.0, 1.0, -1.0, 709.9, 710.0, -745.2, -746.0, -708.5, double(INFINITY),
                           -double(INFINITY), std::numeric_limits<double>::quiet_NaN(), 1e-300, -1e-300}) {
        EXPECT_EQ(ulpsApart(libm::exp(x), std::exp(x)), 0) << "exp(" << x << ")";
    }
}

TEST(Libm, TheOthersAreGlibcsWithinAnUlp)
{
    std::mt19937_64 random(13);
    std::uniform_real_distribution<double> angle(-20.0, 20.0), positive(1e-6, 1e6);
    std::int64_t worst[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < 500000; ++i) {
        const double a = angle(random), p = positive(random);
        worst[0] = std::max(worst[0], ulpsApart(libm::sin(a), std::sin(a)));
        worst[1] = std::max(worst[1], ulpsApart(libm::cos(a), std::cos(a)));
        worst[2] = std::max(worst[2], ulpsApart(libm::tan(a), std::tan(a)));
        worst[3] = std::max(worst[3], ulpsApart(libm::atan(a), std::atan(a)));
        worst[4] = std::max(worst[4], ulpsApart(libm::log(p), std::log(p)));
    }
    // Each within 1 ULP of the true value, so within 2 of glibc's.
    for (const std::int64_t w : worst) EXPECT_LE(w, 2);
    EXPECT_EQ(libm::sin(0.0), 0.0);
    EXPECT_EQ(libm::cos(0.0), 1.0);
    EXPECT_EQ(libm::log(1.0), 0.0);
    EXPECT_TRUE(std::isnan(libm::log(-1.0)));
}

TEST(Libm, SinCosIsSinAndCosBitForBitOnEveryPath)
{
    // Sample angles as the renderer makes them, wide ones, and the special
    // values; an odd count, so every width's loop and the scalar tail run.
    std::mt19937_64 random(29);
    std::uniform_real_distribution<double> unit(0.0, 1.0), wide(-1e6, 1e6);
    std::vector<double> x;
    for (int i = 0; i < 200001; ++i) x.push_back(i % 3 == 0 ? wide(random) : 2.0 * M_PI * unit(random));
    for (const double special : {0.0, -0.0, 1e-310, -1e-300, 1e300, double(INFINITY), -double(INFINITY),
                                 std::numeric_limits<double>::quiet_NaN(), M_PI, 2.0 * M_PI, 0.5 * M_PI}) {
        x.push_back(special);
    }
    const auto bitsOf = [](double v) {
        std::uint64_t b;
        std::memcpy(&b, &v, sizeof b);
        return b;
    };
    for (const SimdPath path : {SimdPath::Scalar, SimdPath::Sse2, SimdPath::Avx, SimdPath::Avx512}) {
        if (static_cast<int>(path) > static_cast<int>(widestSimdPath())) {
            std::cout << "not on this CPU: " << simdPathName(path) << "\n";
            continue;
        }
        setSimdPath(path);
        std::vector<double> sines(x.size()), cosines(x.size());
        libm::sinCos(x.data(), sines.data(), cosines.data(), x.size());
        std::size_t differing = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            differing += bitsOf(sines[i]) != bitsOf(libm::sin(x[i])) || bitsOf(cosines[i]) != bitsOf(libm::cos(x[i]));
        }
        EXPECT_EQ(differing, 0u) << simdPathName(path);
    }
    setSimdPath(widestSimdPath());
}
