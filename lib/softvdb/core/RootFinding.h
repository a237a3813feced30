#pragma once
/// @file RootFinding.h
/// @brief Refining a bracketed crossing of a level M of a function of one
/// variable: the Illinois variant of regula falsi, with bisection should a
/// kinked function make it crawl.

#include <algorithm>

namespace softvdb {

/// The crossing of F = M inside [lo, hi] with F(lo) < M ≤ F(hi), to `tolerance`
/// (in the units of the parameter): the upper end of the final bracket.
/// `field` has value(t). With `closeBrackets`, an estimate that falls within
/// half the tolerance of an end is not taken: the point the tolerance's
/// width from that end is, which closes the bracket at once when the
/// estimate is right (Illinois would move the far end in a few more steps).
template <typename Field> double refineCrossing(const Field& field, double lo, double fLo, double hi, double fHi,
                                                double magic, double tolerance, bool closeBrackets = false)
{
    double gLo = fLo - magic, gHi = fHi - magic; // gLo < 0 ≤ gHi
    int side = 0;
    for (int i = 0; hi - lo > tolerance && i < 200; ++i) {
        // Illinois converges superlinearly on a smooth field; should a kinked
        // one make it crawl, bisection takes over and ends it.
        double x = i >= 40 ? 0.5 * (lo + hi) : lo - gLo * (hi - lo) / (gHi - gLo);
        if (closeBrackets && i < 40) {
            if (hi - x < 0.5 * tolerance)
                x = hi - 0.99 * tolerance;
            else if (x - lo < 0.5 * tolerance)
                x = lo + 0.99 * tolerance;
        }
        if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
        if (!(x > lo && x < hi)) break; // no double between them
        const double g = field.value(x) - magic;
        if (g >= 0.0) {
            hi = x;
            gHi = g;
            if (side > 0) gLo *= 0.5; // the same end kept twice: Illinois
            side = 1;
        } else {
            lo = x;
            gLo = g;
            if (side < 0) gHi *= 0.5;
            side = -1;
        }
    }
    return hi;
}

} // namespace softvdb
