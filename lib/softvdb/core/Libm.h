#pragma once
/// @file Libm.h
/// @brief The elementary functions every output depends on, with the same
/// bits on every x86-64 CPU. glibc chooses its pow, exp, log, sin, cos, tan
/// and atan at run time by the CPU (with FMA or without), and the two give
/// different bits for some arguments: an output made on one node of a farm
/// would then differ from another's. These are fixed code paths instead:
/// pow and exp a port of Arm's optimized-routines (glibc's own algorithm,
/// its path without FMA, within 0.54 ULP; Libm.cpp), the others SLEEF's
/// functions without FMA (Debian's libsleef, within 1 ULP). The library
/// calls these, never std::pow and its kin (tests/libm_test.cpp checks
/// them against glibc, and that no source calls the std:: ones).

#include <cstddef>

namespace softvdb::libm {

double pow(double x, double y);
double exp(double x);
double log(double x);
double sin(double x);
double cos(double x);
double tan(double x);
double atan(double x);

/// sines[i] = sin(x[i]) and cosines[i] = cos(x[i]), to the bit, for `count`
/// angles: SLEEF's vector builds of the same two functions, several angles
/// a call at the widest width simdPath() allows (a sixth of the scalar
/// calls' time at AVX). For the renderer's sample directions.
void sinCos(const double* x, double* sines, double* cosines, std::size_t count);

} // namespace softvdb::libm
