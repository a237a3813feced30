#pragma once
/// @file FieldSampler.h
/// @brief The exact field F(x) = Σ s_i w_i f_i(x) at arbitrary world points,
/// with its analytic gradient and the blended key colour. Keys are binned in a
/// uniform grid of cells so a query visits only the keys whose box can hold x.

#include "softvdb/field/KeyEvaluator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace softvdb {

/// The central-difference step for normals where the analytic gradient is
/// undefined: a tenth of a voxel, small next to the features a voxel can
/// resolve and large next to double rounding. World units.
inline double normalStep(double voxelSize) { return 0.1 * voxelSize; }

class FieldSampler
{
public:
    explicit FieldSampler(std::vector<Key> keys);

    /// A sampler over keys it does not copy: they must outlive it (a frame's
    /// keys in its scene, while a mesh is made). A million particles' keys
    /// are 300 MB.
    static FieldSampler borrowing(const std::vector<Key>& keys);

    const std::vector<Key>& keys() const { return *mKeys; }
    const std::vector<KeyEvaluator>& evaluators() const { return mEvaluators; }

    /// F(x), summed in key order (as the rasteriser does).
    double value(const Vec3d& world) const;

    /// ∇F(x) from the keys' analytic gradients; nothing where any key's is
    /// undefined at x (see Key::gradient).
    std::optional<Vec3d> gradient(const Vec3d& world) const;

    /// gradient(point(i)) for every i < count, handed to visit(i, ∇F) in
    /// parallel and in no set order: the same bits as one call per point.
    /// Faster where consecutive points lie near each other (a mesh's
    /// vertices): the points of a run are taken cell by cell, so each of a
    /// cell's keys is read once for all its points, and a ball test across
    /// them, free of branches, rejects most keys before the exact tests.
    void gradients(std::size_t count, const std::function<Vec3d(std::size_t)>& point,
                   const std::function<void(std::size_t, const std::optional<Vec3d>&)>& visit) const;

    /// Outward unit normal -∇F/|∇F|, from the analytic gradient, or from
    /// central differences of the exact field (step in world units) where that
    /// is undefined. Nothing where both vanish.
    std::optional<Vec3d> normal(const Vec3d& world, double step) const;
    /// The same from the gradient at x already taken (gradient(x)'s result).
    std::optional<Vec3d> normalFromGradient(const Vec3d& world, std::optional<Vec3d> gradient, double step) const;

    /// Key colours blended by each key's share |s_i w_i f_i|^p of the field at
    /// x, p the sharpness (1: in proportion to the field; large: the dominant
    /// key's colour); `fallback` where no key contributes.
    Vec3d color(const Vec3d& world, const Vec3d& fallback, double sharpness = 1.0) const;
    /// The same blend, or nothing where no key contributes.
    std::optional<Vec3d> blendedColor(const Vec3d& world, double sharpness = 1.0) const;

    /// Whether some key's term is non-zero at x (the first one found ends the search).
    bool contributes(const Vec3d& world) const;

    /// The colour every key has, when they all have the same one (the blend
    /// is then that colour wherever a key contributes); nothing otherwise.
    std::optional<Vec3d> sharedColor() const;

    /// The key with the largest share |s_i w_i f_i| of the field at x (the
    /// first of equal ones); -1 where no key contributes.
    int dominantKey(const Vec3d& world) const;

    /// The key a surface point belongs to, as a matte picks it: the one
    /// with the largest positive term s_i w_i f_i (the first of equal ones),
    /// so a carving key never owns a point of the surface it carves; where
    /// no term is positive, dominantKey.
    int owningKey(const Vec3d& world) const;

    /// The nearest point to x within `radius` (world units) where some key
    /// contributes: x itself when one does, else a point a hair inside the
    /// nearest key's support, found along the ray from its centre through x
    /// (the nearest point for a round key, and close to it just outside any
    /// support). Nothing when no support comes that near. For the attributes
    /// of mesh vertices that interpolation put where the field is 0 (a small
    /// magic puts the surface at the supports' edge).
    std::optional<Vec3d> nearestContributingPoint(const Vec3d& world, double radius) const;

    /// Calls visit(index) for every key whose world box contains x, in key order.
    template <typename Visit> void forEachKeyAt(const Vec3d& world, Visit&& visit) const
    {
        const std::int64_t cell = cellOf(world);
        if (cell < 0) return;
        for (std::uint32_t i = mCellStart[cell]; i < mCellStart[cell + 1]; ++i) {
            const std::uint32_t k = mCellKeys[i];
            if (mEvaluators[k].inBounds(world)) visit(k);
        }
    }

    /// Calls visit(index) once for every key whose world box meets the box
    /// [lo, hi], in key order: every key whose term can be non-zero in it.
    /// `scratch` holds the indices while the cells' lists merge; for short
    /// boxes (a ray's window of a few voxels), which meet one or two cells.
    template <typename Visit>
    void forEachKeyMeeting(const Vec3d& lo, const Vec3d& hi, std::vector<std::uint32_t>& scratch, Visit&& visit) const
    {
        if (mKeys->empty()) return;
        int from[3], to[3];
        for (int a = 0; a < 3; ++a) {
            const double l = (lo[a] - mOrigin[a]) * mInvCellSize, h = (hi[a] - mOrigin[a]) * mInvCellSize;
            if (!(h >= 0.0) || !(l <= double(mDims[a]))) return;
            from[a] = int(std::max(0.0, std::min(std::floor(l), double(mDims[a] - 1))));
            to[a] = int(std::max(0.0, std::min(std::floor(h), double(mDims[a] - 1))));
        }
        const auto meets = [&](std::uint32_t k) {
            const BBoxd& b = mEvaluators[k].bounds();
            return b.min()[0] <= hi[0] && b.max()[0] >= lo[0] && b.min()[1] <= hi[1] && b.max()[1] >= lo[1]
                && b.min()[2] <= hi[2] && b.max()[2] >= lo[2];
        };
        const auto cellIndex = [&](int x, int y, int z) { return (std::size_t(x) * mDims[1] + y) * mDims[2] + z; };
        if (from[0] == to[0] && from[1] == to[1] && from[2] == to[2]) {
            const std::size_t c = cellIndex(from[0], from[1], from[2]);
            for (std::uint32_t i = mCellStart[c]; i < mCellStart[c + 1]; ++i) {
                if (meets(mCellKeys[i])) visit(mCellKeys[i]);
            }
            return;
        }
        scratch.clear();
        for (int x = from[0]; x <= to[0]; ++x)
            for (int y = from[1]; y <= to[1]; ++y)
                for (int z = from[2]; z <= to[2]; ++z) {
                    const std::size_t c = cellIndex(x, y, z);
                    for (std::uint32_t i = mCellStart[c]; i < mCellStart[c + 1]; ++i) {
                        if (meets(mCellKeys[i])) scratch.push_back(mCellKeys[i]);
                    }
                }
        std::sort(scratch.begin(), scratch.end());
        scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
        for (const std::uint32_t k : scratch) visit(k);
    }

private:
    std::int64_t cellOf(const Vec3d& world) const;

    struct Borrowed
    {};
    FieldSampler(const std::vector<Key>& keys, Borrowed);
    void index();

    // The keys: its own (shared by copies, so their address survives a move
    // or a copy of the sampler), or a caller's.
    std::shared_ptr<const std::vector<Key>> mOwned;
    const std::vector<Key>* mKeys = nullptr;
    std::vector<KeyEvaluator> mEvaluators; // one per key, same order
    /// A world ball around each key's support (centre, radius²), +inf for
    /// keys without one (algebraic): outside it the key's term and gradient
    /// are exactly 0. Kept apart from the evaluators, four doubles a key, so
    /// a sweep over a cell's keys reads few cache lines.
    struct Reach
    {
        double x, y, z, radiusSquared;
    };
    std::vector<Reach> mReach;
    Vec3d mOrigin{0.0};
    double mInvCellSize = 1.0;
    int mDims[3] = {0, 0, 0};
    std::vector<std::uint32_t> mCellStart; // CSR: keys of cell c are mCellKeys[mCellStart[c] .. mCellStart[c+1])
    std::vector<std::uint32_t> mCellKeys;
};

} // namespace softvdb
