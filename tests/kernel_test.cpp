// Kernels against their closed forms (docs/model.md §2) and the properties every
// kernel must have: K(0) = 1, K(1) = 0, K'(1) = 0, monotone on [0, 1].

#include <softvdb/field/Kernel.h>

#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace softvdb;
using softvdb::test::allKernels;
using softvdb::test::allShapes;

namespace {

const std::vector<KernelType> kAll = allKernels();

// Closed forms written out independently of Kernel.h.
double closedForm(KernelType type, double q, double b = 3.0)
{
    const double g = std::sqrt(q);
    switch (type) {
    case KernelType::Quartic: return 1.0 - 2.0 * q + q * q;
    case KernelType::Wyvill: return 1.0 - 22.0 / 9.0 * q + 17.0 / 9.0 * q * q - 4.0 / 9.0 * q * q * q;
    case KernelType::Hermite: return 2.0 * g * g * g - 3.0 * g * g + 1.0;
    case KernelType::Blinn: return (std::exp(-b * q) - std::exp(-b)) / (1.0 - std::exp(-b));
    case KernelType::CubicSpline: {
        // π C(2g), C splashsurf's spline (kernel.rs).
        const double u = 2.0 * g;
        if (u < 1.0) return M_PI * (3.0 / (2.0 * M_PI)) * (2.0 / 3.0 - u * u + 0.5 * u * u * u);
        return M_PI * (1.0 / (4.0 * M_PI)) * (2.0 - u) * (2.0 - u) * (2.0 - u);
    }
    }
    return NAN;
}

} // namespace

TEST(Kernel, MatchesClosedForms)
{
    for (KernelType type : kAll) {
        const Kernel kernel(type);
        for (int i = 0; i <= 100; ++i) {
            const double q = i / 100.0;
            // Tolerance: the two are the same polynomial in other orders of operations.
            EXPECT_NEAR(kernel.value(q), i == 100 ? 0.0 : closedForm(type, q), 1e-14) << kernelName(type) << " q=" << q;
        }
    }
}

TEST(Kernel, EndpointsAndFlatAtBoundary)
{
    for (KernelType type : kAll) {
        const Kernel kernel(type);
        EXPECT_DOUBLE_EQ(kernel.value(0.0), 1.0) << kernelName(type);
        EXPECT_NEAR(kernel.value(1.0 - 1e-15), 0.0, 1e-12) << kernelName(type);
        EXPECT_EQ(kernel.value(1.0), 0.0);
        EXPECT_EQ(kernel.value(1.5), 0.0);
        if (type == KernelType::Blinn) continue; // see BlinnSlopeAtBoundary
        // K'(1) = 0: the field is C¹ across the key's boundary.
        EXPECT_NEAR(kernel.derivative(1.0 - 1e-12), 0.0, 1e-9) << kernelName(type);
        // And the closed form itself is flat there: K(1 - ε) = O(ε²).
        EXPECT_LT(std::abs(closedForm(type, 1.0 - 1e-6)), 1e-10) << kernelName(type);
    }
}

TEST(Kernel, BlinnSlopeAtBoundary)
{
    // The bounded Gaussian of docs/model.md §2 is shifted to reach 0 at q = 1 but not
    // flattened: K'(1) = -B e^(-B) / (1 - e^(-B)), small but not 0 (C⁰ at
    // the boundary). We keep that formula; the model reference says so.
    for (double b : {1.0, 3.0, 10.0}) {
        const Kernel kernel(KernelType::Blinn, b);
        EXPECT_NEAR(kernel.derivative(1.0 - 1e-15), -b * std::exp(-b) / (1.0 - std::exp(-b)), 1e-12);
    }
}

TEST(Kernel, WyvillHalfAtQuarter) { EXPECT_NEAR(Kernel(KernelType::Wyvill).value(0.25), 0.5, 1e-15); }

TEST(Kernel, DerivativeMatchesCentralDifferences)
{
    for (KernelType type : kAll) {
        const Kernel kernel(type);
        for (int i = 1; i < 100; ++i) {
            const double q = i / 100.0, h = 1e-6;
            const double fd = (kernel.value(q + h) - kernel.value(q - h)) / (2.0 * h);
            // Central differences are O(h²) accurate; rounding adds ~1e-16/h.
            EXPECT_NEAR(kernel.derivative(q), fd, 1e-8) << kernelName(type) << " q=" << q;
        }
    }
}

TEST(Kernel, MonotoneAndInvertible)
{
    for (KernelType type : kAll) {
        const Kernel kernel(type);
        double previous = 2.0;
        for (int i = 0; i <= 1000; ++i) {
            const double value = kernel.value(i / 1000.0);
            EXPECT_LT(value, previous) << kernelName(type);
            previous = value;
        }
        for (double m : {0.01, 0.25, 0.5, 0.9, 1.0}) {
            EXPECT_NEAR(kernel.value(kernel.inverse(m)), m, 1e-12) << kernelName(type) << " M=" << m;
        }
    }
    // Quartic: K⁻¹(1/2) = 1 - 1/√2 in closed form.
    EXPECT_NEAR(Kernel(KernelType::Quartic).inverse(0.5), 1.0 - std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(Kernel(KernelType::Wyvill).inverse(0.5), 0.25, 1e-12);
}

TEST(Kernel, BlinnBlobbiness)
{
    EXPECT_THROW(Kernel(KernelType::Blinn, 0.0), std::exception);
    EXPECT_THROW(Kernel(KernelType::Blinn, -1.0), std::exception);
    for (double b : {0.5, 3.0, 10.0}) {
        const Kernel kernel(KernelType::Blinn, b);
        EXPECT_NEAR(kernel.value(0.3), closedForm(KernelType::Blinn, 0.3, b), 1e-14);
    }
}

TEST(Kernel, Names)
{
    for (KernelType type : kAll) EXPECT_EQ(kernelFromName(kernelName(type)), type);
    EXPECT_FALSE(kernelFromName("gauss").has_value());
}

TEST(Kernel, SlopeInQFallsAsQRises)
{
    // RayField's segment bounds take |dK/dq| at the segment's least q.
    for (KernelType type : allKernels()) {
        for (double b : {0.5, 3.0, 12.0}) {
            const Kernel k(type, b);
            double previous = INFINITY;
            for (int i = 0; i <= 1000; ++i) {
                const double slope = std::abs(k.derivative(i / 1000.0));
                EXPECT_LE(slope, previous + 1e-15) << kernelName(type) << " q=" << i / 1000.0;
                previous = slope;
            }
        }
    }
}

TEST(Kernel, MaxSlopeBoundsTheSlopeForEveryBlobbiness)
{
    // Blinn with B ≤ 1/2 peaks at the boundary itself, where the slope jumps
    // to 0 outside: the bound must take the limit from inside.
    for (KernelType type : allKernels()) {
        for (double b : {0.1, 0.3, 0.5, 0.7, 3.0, 12.0}) {
            const Kernel k(type, b);
            double steepest = 0.0;
            for (int i = 1; i < 10000; ++i) {
                const double g = i / 10000.0;
                steepest = std::max(steepest, std::abs(2.0 * g * k.derivative(g * g)));
                EXPECT_GE(k.maxSlope(std::max(0.0, g - 0.01), std::min(1.0, g + 0.01)) * (1.0 + 1e-9),
                          std::abs(2.0 * g * k.derivative(g * g)));
            }
            EXPECT_GT(k.maxSlope(), 0.0);
            EXPECT_GE(k.maxSlope(), steepest) << kernelName(type) << " B=" << b;
            EXPECT_GE(k.maxSlope(0.999, 1.5), std::abs(2.0 * 0.9999 * k.derivative(0.9999 * 0.9999)) * 0.999);
        }
    }
}
