#include "softvdb/field/FieldSampler.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Libm.h"
#include "softvdb/core/Simd.h"
#include "softvdb/field/BallPoints.h"
#include "softvdb/field/GaugeGradients.h"
#include "softvdb/field/SphereGradients.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace softvdb {

namespace {
// About this many cells per key: fine enough that a query sees few keys,
// coarse enough that big keys do not fill millions of cells.
constexpr double kCellsPerKey = 8.0;
constexpr double kMaxCells = 4.0e6;
} // namespace

FieldSampler::FieldSampler(std::vector<Key> keys)
    : mOwned(std::make_shared<const std::vector<Key>>(std::move(keys)))
    , mKeys(mOwned.get())
{
    index();
}

FieldSampler::FieldSampler(const std::vector<Key>& keys, Borrowed)
    : mKeys(&keys)
{
    index();
}

FieldSampler FieldSampler::borrowing(const std::vector<Key>& keys) { return FieldSampler(keys, Borrowed{}); }

namespace {
/// A world ball around a key's support, in the sampler's Reach layout: the
/// support lies in the gauge ball |t_radial|² ≤ B (and |t_3| ≤ 1 for the
/// cylinder), so |x - p|² ≤ B·(largest radial axis)² (+ c²). A hair wider,
/// so rounding cannot reject a point inside.
double reachSquared(const Key& key)
{
    const Falloff falloff = key.falloff();
    const double ball = falloff.supportBallSquared();
    if (!std::isfinite(ball)) return INFINITY;
    double axis = 0.0;
    for (int i = 0; i < falloff.radialCount(); ++i) axis = std::max(axis, key.axes[i]);
    double r2 = ball * axis * axis;
    if (falloff.axialTerm()) r2 += key.axes[2] * key.axes[2];
    return r2 * (1.0 + 1e-6);
}

/// Adds a sphere key's Key::gradient at x to a sum, with its operations in
/// its order (so the same bits) but the kernel known at compile time: the
/// shape and kernel dispatch per call cost as much as the maths. False
/// where Key::gradient gives nothing (a gradient that is not finite).
template <typename Unit> SOFTVDB_ALWAYS_INLINE bool addSphereGradient(const Key& key, const Vec3d& world, Vec3d& sum)
{
    const Vec3d local = key.localFromWorld(world);
    const Vec3d t(local[0] / key.axes[0], local[1] / key.axes[1], local[2] / key.axes[2]);
    const double q = t.lengthSqr();
    if (q >= 1.0) return true; // a gradient of exactly 0: adding it changes nothing
    const Vec3d dT = t * (2.0 * Unit::derivativeInside(key.kernel.constants(), q));
    const Vec3d gradLocal(dT[0] / key.axes[0], dT[1] / key.axes[1], dT[2] / key.axes[2]);
    if (!isFinite(gradLocal)) return false;
    sum += key.worldFromLocal * gradLocal * (key.sign * key.weight);
    return true;
}
} // namespace

void FieldSampler::index()
{
    const std::vector<Key>& keys = *mKeys;
    // The evaluators and the balls are each key's own: built in parallel.
    mEvaluators.resize(keys.size());
    mReach.resize(keys.size());
    tbb::parallel_for(std::size_t(0), keys.size(), [&](std::size_t k) {
        mEvaluators[k] = KeyEvaluator(keys[k]);
        const Vec3d& c = keys[k].center;
        mReach[k] = Reach{c[0], c[1], c[2], reachSquared(keys[k])};
    });
    if (keys.empty()) {
        mCellStart.assign(1, 0);
        return;
    }
    BBoxd bounds = mEvaluators.front().bounds();
    for (const KeyEvaluator& key : mEvaluators) bounds.expand(key.bounds());
    if (!isFinite(bounds.min()) || !isFinite(bounds.max())) {
        throw InputError("the keys' boxes are not finite (a centre or a size out of range)");
    }
    const Vec3d extent = bounds.extents();
    const double volume = std::max(extent[0], 1e-9) * std::max(extent[1], 1e-9) * std::max(extent[2], 1e-9);
    const double cells = std::min(kMaxCells, kCellsPerKey * double(keys.size()));
    double cellSize = std::cbrt(volume / cells);
    // No axis may need more than a thousand cells (a very flat scene).
    cellSize = std::max(cellSize, std::max({extent[0], extent[1], extent[2]}) / 1000.0);
    cellSize = std::max(cellSize, 1e-9);
    mInvCellSize = 1.0 / cellSize;
    mOrigin = bounds.min();
    for (int a = 0; a < 3; ++a) mDims[a] = std::max(1, int(std::ceil(extent[a] * mInvCellSize)));

    // Two passes over the keys' cell ranges: count, then fill (CSR).
    const std::size_t cellCount = std::size_t(mDims[0]) * mDims[1] * mDims[2];
    std::vector<std::uint32_t> counts(cellCount + 1, 0);
    const auto forCells = [&](const KeyEvaluator& key, auto&& each) {
        const BBoxd& b = key.bounds();
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::clamp(int(std::floor((b.min()[a] - mOrigin[a]) * mInvCellSize)), 0, mDims[a] - 1);
            hi[a] = std::clamp(int(std::floor((b.max()[a] - mOrigin[a]) * mInvCellSize)), 0, mDims[a] - 1);
        }
        for (int x = lo[0]; x <= hi[0]; ++x)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int z = lo[2]; z <= hi[2]; ++z) each((std::size_t(x) * mDims[1] + y) * mDims[2] + z);
    };
    for (const KeyEvaluator& key : mEvaluators) forCells(key, [&](std::size_t c) { ++counts[c + 1]; });
    for (std::size_t c = 0; c < cellCount; ++c) counts[c + 1] += counts[c];
    mCellStart = counts;
    mCellKeys.resize(counts.back());
    for (std::uint32_t k = 0; k < keys.size(); ++k) {
        forCells(mEvaluators[k], [&](std::size_t c) { mCellKeys[counts[c]++] = k; });
    }
}

std::int64_t FieldSampler::cellOf(const Vec3d& world) const
{
    if (mKeys->empty()) return -1;
    int c[3];
    for (int a = 0; a < 3; ++a) {
        const double t = (world[a] - mOrigin[a]) * mInvCellSize;
        if (!(t >= 0.0)) return -1;
        c[a] = int(std::min(t, double(mDims[a])));
        if (c[a] == mDims[a]) {
            // The far faces of the bounds belong to the last cell.
            if (t > double(mDims[a])) return -1;
            c[a] = mDims[a] - 1;
        }
    }
    return (std::int64_t(c[0]) * mDims[1] + c[1]) * mDims[2] + c[2];
}

double FieldSampler::value(const Vec3d& world) const
{
    double sum = 0.0;
    forEachKeyAt(world, [&](std::uint32_t k) { sum += mEvaluators[k].value(world); });
    return sum;
}

std::optional<Vec3d> FieldSampler::gradient(const Vec3d& world) const
{
    Vec3d sum(0.0);
    bool defined = true;
    forEachKeyAt(world, [&](std::uint32_t k) {
        // Outside a round key's ball its gradient is exactly 0, and adding
        // ±0 leaves a sum that starts at +0 as it is: skipping is exact.
        if (!defined || mEvaluators[k].surelyOutsideBall(world)) return;
        const std::optional<Vec3d> g = (*mKeys)[k].gradient(world);
        if (g)
            sum += *g;
        else
            defined = false;
    });
    if (!defined) return std::nullopt;
    return sum;
}

void FieldSampler::gradients(std::size_t count, const std::function<Vec3d(std::size_t)>& point,
                             const std::function<void(std::size_t, const std::optional<Vec3d>&)>& visit) const
{
    // Runs of consecutive points, each sorted by cell: a mesh's vertices come
    // leaf by leaf, so a run's points fall in few cells.
    constexpr std::size_t kRun = 4096;
    const SimdPath path = simdPath();
    const std::size_t runs = (count + kRun - 1) / kRun;
    tbb::parallel_for(std::size_t(0), runs, [&](std::size_t run) {
        const std::size_t begin = run * kRun, end = std::min(count, begin + kRun);
        std::vector<Vec3d> at(end - begin);
        std::vector<std::uint64_t> byCell; // cell << 32 | index in the run
        byCell.reserve(at.size());
        for (std::size_t j = 0; j < at.size(); ++j) {
            at[j] = point(begin + j);
            const std::int64_t cell = cellOf(at[j]);
            if (cell < 0)
                visit(begin + j, Vec3d(0.0)); // no key's box holds it, as gradient() finds
            else
                byCell.push_back(std::uint64_t(cell) << 32 | j);
        }
        std::sort(byCell.begin(), byCell.end());

        std::vector<double> px, py, pz;
        std::vector<Vec3d> sum;
        std::vector<char> defined;
        std::vector<std::uint32_t> near;
        // A key's hits gathered for the lanes, with room for a last part-full vector.
        constexpr std::size_t kPad = 8;
        std::vector<double> hx, hy, hz, gx, gy, gz;
        for (std::size_t first = 0; first < byCell.size();) {
            const std::uint64_t cell = byCell[first] >> 32;
            std::size_t last = first;
            while (last < byCell.size() && byCell[last] >> 32 == cell) ++last;
            const std::size_t m = last - first;
            px.resize(m);
            py.resize(m);
            pz.resize(m);
            near.resize(m);
            for (std::vector<double>* v : {&hx, &hy, &hz, &gx, &gy, &gz}) v->resize(m + kPad);
            sum.assign(m, Vec3d(0.0));
            defined.assign(m, 1);
            for (std::size_t j = 0; j < m; ++j) {
                const Vec3d& p = at[byCell[first + j] & 0xffffffffu];
                px[j] = p[0];
                py[j] = p[1];
                pz[j] = p[2];
            }
            // The cell's keys in key order, so that each point's sum adds its
            // terms in the order gradient() does.
            for (std::uint32_t i = mCellStart[cell]; i < mCellStart[cell + 1]; ++i) {
                const std::uint32_t k = mCellKeys[i];
                const Reach& reach = mReach[k];
                const double centre[3] = {reach.x, reach.y, reach.z};
                std::size_t hits =
                    pointsInBall(centre, reach.radiusSquared, m, px.data(), py.data(), pz.data(), near.data(), path);
                // Outside the ball the key's gradient is exactly 0: skipped,
                // as gradient() skips it, exactly.
                const KeyEvaluator& evaluator = mEvaluators[k];
                const Key& key = (*mKeys)[k];
                // A sphere's points (every particle's) or a superellipsoid's
                // or cylinder's in vector lanes; those two take only the
                // points gradient() would ask.
                const bool sphereLanes = key.shape == Shape::Sphere && sphereGradientLanesRun(key.kernel.type(), path);
                if (sphereLanes || gaugeGradientLanesRun(key, path)) {
                    if (!sphereLanes) {
                        std::size_t asked = 0;
                        for (std::size_t h = 0; h < hits; ++h) {
                            const std::uint32_t j = near[h];
                            const Vec3d p(px[j], py[j], pz[j]);
                            if (evaluator.inBounds(p) && !evaluator.surelyOutsideBall(p)) near[asked++] = j;
                        }
                        hits = asked;
                    }
                    if (hits == 0) continue;
                    for (std::size_t h = 0; h < hits + kPad; ++h) {
                        const std::uint32_t j = near[h < hits ? h : 0];
                        hx[h] = px[j];
                        hy[h] = py[j];
                        hz[h] = pz[j];
                    }
                    const auto lanes = sphereLanes ? sphereGradients : gaugeGradients;
                    if (lanes(key, hits, hx.data(), hy.data(), hz.data(), gx.data(), gy.data(), gz.data(), path)) {
                        for (std::size_t h = 0; h < hits; ++h) sum[near[h]] += Vec3d(gx[h], gy[h], gz[h]);
                        continue;
                    }
                    // Some point has no finite gradient: the scalar calls below say which.
                }
                if (key.shape == Shape::Sphere) {
                    // The key's kernel picked once for all its points.
                    withKernel(key.kernel.type(), [&](auto unit) {
                        for (std::size_t h = 0; h < hits; ++h) {
                            const std::uint32_t j = near[h];
                            const Vec3d p(px[j], py[j], pz[j]);
                            if (!defined[j] || !evaluator.inBounds(p)) continue;
                            if (!addSphereGradient<decltype(unit)>(key, p, sum[j])) defined[j] = 0;
                        }
                    });
                    continue;
                }
                for (std::size_t h = 0; h < hits; ++h) {
                    const std::uint32_t j = near[h];
                    if (!defined[j]) continue;
                    const Vec3d p(px[j], py[j], pz[j]);
                    if (!evaluator.inBounds(p) || evaluator.surelyOutsideBall(p)) continue;
                    const std::optional<Vec3d> g = key.gradient(p);
                    if (g)
                        sum[j] += *g;
                    else
                        defined[j] = 0;
                }
            }
            for (std::size_t j = 0; j < m; ++j) {
                const std::size_t index = begin + (byCell[first + j] & 0xffffffffu);
                visit(index, defined[j] ? std::optional<Vec3d>(sum[j]) : std::nullopt);
            }
            first = last;
        }
    });
}

std::optional<Vec3d> FieldSampler::normal(const Vec3d& world, double step) const
{
    return normalFromGradient(world, gradient(world), step);
}

std::optional<Vec3d> FieldSampler::normalFromGradient(const Vec3d& world, std::optional<Vec3d> g, double step) const
{
    if (!g || !(g->lengthSqr() > 0.0)) {
        Vec3d d;
        for (int a = 0; a < 3; ++a) {
            Vec3d offset(0.0);
            offset[a] = step;
            d[a] = (value(world + offset) - value(world - offset)) / (2.0 * step);
        }
        g = d;
    }
    const double length = g->length();
    if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
    return -*g / length;
}

std::optional<Vec3d> FieldSampler::nearestContributingPoint(const Vec3d& world, double radius) const
{
    if (dominantKey(world) >= 0) return world;
    if (mKeys->empty() || !(radius > 0.0)) return std::nullopt;
    // The cells of the box around x, and the keys binned in them.
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::clamp(int(std::floor((world[a] - radius - mOrigin[a]) * mInvCellSize)), 0, mDims[a] - 1);
        hi[a] = std::clamp(int(std::floor((world[a] + radius - mOrigin[a]) * mInvCellSize)), 0, mDims[a] - 1);
    }
    std::vector<std::uint32_t> near;
    for (int x = lo[0]; x <= hi[0]; ++x)
        for (int y = lo[1]; y <= hi[1]; ++y)
            for (int z = lo[2]; z <= hi[2]; ++z) {
                const std::size_t c = (std::size_t(x) * mDims[1] + y) * mDims[2] + z;
                near.insert(near.end(), mCellKeys.begin() + mCellStart[c], mCellKeys.begin() + mCellStart[c + 1]);
            }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    std::optional<Vec3d> best;
    double bestDistance = radius;
    for (const std::uint32_t k : near) {
        const Key& key = (*mKeys)[k];
        const Vec3d local = key.localFromWorld(world);
        // The field is not 0 at the centre and, since the gauge grows with
        // every |t_i|, along the ray up to the support's edge: bisect for the
        // last point in, as the evaluator that blends the colours sees it.
        const auto pointAt = [&](double s) { return key.center + key.worldFromLocal * (local * s); };
        const auto inside = [&](double s) { return mEvaluators[k].value(pointAt(s)) != 0.0; };
        if (!inside(0.0)) continue;
        double in = 0.0, out = 1.0;
        for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (in + out);
            (inside(mid) ? in : out) = mid;
        }
        const Vec3d point = pointAt(in);
        const double distance = (point - world).length();
        if (distance <= bestDistance) {
            bestDistance = distance;
            best = point;
        }
    }
    return best;
}

bool FieldSampler::contributes(const Vec3d& world) const
{
    const std::int64_t cell = cellOf(world);
    if (cell < 0) return false;
    for (std::uint32_t i = mCellStart[cell]; i < mCellStart[cell + 1]; ++i) {
        const KeyEvaluator& key = mEvaluators[mCellKeys[i]];
        if (key.inBounds(world) && key.value(world) != 0.0) return true;
    }
    return false;
}

std::optional<Vec3d> FieldSampler::sharedColor() const
{
    if (mKeys->empty()) return std::nullopt;
    for (const Key& key : *mKeys) {
        if (key.color != mKeys->front().color) return std::nullopt;
    }
    return mKeys->front().color;
}

int FieldSampler::dominantKey(const Vec3d& world) const
{
    int best = -1;
    double largest = 0.0;
    forEachKeyAt(world, [&](std::uint32_t k) {
        const double share = std::abs(mEvaluators[k].value(world));
        if (share > largest) {
            largest = share;
            best = int(k);
        }
    });
    return best;
}

int FieldSampler::owningKey(const Vec3d& world) const
{
    int best = -1;
    double largest = 0.0;
    forEachKeyAt(world, [&](std::uint32_t k) {
        const double term = mEvaluators[k].value(world);
        if (term > largest) {
            largest = term;
            best = int(k);
        }
    });
    return best >= 0 ? best : dominantKey(world);
}

Vec3d FieldSampler::color(const Vec3d& world, const Vec3d& fallback, double sharpness) const
{
    return blendedColor(world, sharpness).value_or(fallback);
}

std::optional<Vec3d> FieldSampler::blendedColor(const Vec3d& world, double sharpness) const
{
    Vec3d sum(0.0);
    double total = 0.0;
    if (sharpness == 1.0) {
        forEachKeyAt(world, [&](std::uint32_t k) {
            const double share = std::abs(mEvaluators[k].value(world));
            sum += (*mKeys)[k].color * share;
            total += share;
        });
        if (total > 0.0) return sum / total;
        return std::nullopt;
    }
    // Shares relative to the largest so far, so that |term|^p cannot
    // overflow or underflow for a large p: a larger share rescales the sums.
    double largest = 0.0;
    forEachKeyAt(world, [&](std::uint32_t k) {
        const double share = std::abs(mEvaluators[k].value(world));
        if (!(share > 0.0)) return;
        if (share > largest) {
            const double scale = largest > 0.0 ? libm::pow(largest / share, sharpness) : 0.0;
            sum *= scale;
            total *= scale;
            largest = share;
        }
        const double relative = libm::pow(share / largest, sharpness);
        sum += (*mKeys)[k].color * relative;
        total += relative;
    });
    if (total > 0.0) return sum / total;
    return std::nullopt;
}

} // namespace softvdb
