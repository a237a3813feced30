#pragma once
/// @file Powers.h
/// @brief power() (ShapeUnit.h) of a few bases and one exponent at once,
/// in the vector lanes of the path in force (core/Simd.h), with power()'s
/// bits in each: the gauge shapes' bounds and values take the powers of
/// their three components together instead of one pow after another.

namespace softvdb {

/// Whether power(s, p) takes pow, so that powers() is worth its call: the
/// exponents power() has no exact form for.
inline bool powerTakesPow(double p)
{
    return !(p == 2.0 || p == 1.0 || p == 2.5 || p == 0.5 || p == 4.0 || p == 1.5 || p == 3.0 || p == 0.25);
}

/// out[i] = power(base[i], p) for i < count, count ≤ 8, each base ≥ 0.
void powers(const double* base, int count, double p, double* out);

} // namespace softvdb
