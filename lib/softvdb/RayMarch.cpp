#include "softvdb/RayMarch.h"

#include <cmath>

namespace softvdb {

std::optional<double> firstCrossing(const FieldSampler& field, const Vec3d& origin, const Vec3d& direction,
                                    double t0, double t1, double gradientBound, const MarchSettings& settings)
{
    const double magic = settings.magic;
    double t = t0;
    double f = field.value(origin + direction * t);
    if (f >= magic) return t;
    const bool bounded = std::isfinite(gradientBound) && gradientBound > 0.0;
    while (t < t1) {
        const double step = bounded ? std::max((magic - f) / gradientBound, settings.minStep) : settings.minStep;
        const double next = std::min(t + step, t1);
        const double fNext = field.value(origin + direction * next);
        if (fNext >= magic) {
            // Bracketed: F(lo) < M ≤ F(hi).
            double lo = t, hi = next;
            while (hi - lo > settings.tolerance) {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi) break;
                (field.value(origin + direction * mid) >= magic ? hi : lo) = mid;
            }
            return hi;
        }
        t = next;
        f = fNext;
    }
    return std::nullopt;
}

} // namespace softvdb
