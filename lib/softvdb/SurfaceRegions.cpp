#include "softvdb/SurfaceRegions.h"

#include "softvdb/Rasterize.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace softvdb {

namespace {
constexpr int kLeafDim = int(openvdb::FloatTree::LeafNodeType::DIM);
} // namespace

SurfaceRegions findSurfaceRegions(const openvdb::FloatGrid& field, const std::vector<Key>& keys, double magic)
{
    const double h = field.voxelSize()[0];
    // (leaf, key) for every leaf that a key's box, widened by a voxel, reaches;
    // sorted, they group by leaf with the keys ascending.
    std::vector<std::pair<openvdb::Coord, std::uint32_t>> reach;
    for (std::uint32_t k = 0; k < keys.size(); ++k) {
        openvdb::CoordBBox box = keyIndexBounds(keys[k], h);
        box.expand(1);
        const auto first = [](int v) { return v & ~(kLeafDim - 1); };
        for (int x = first(box.min().x()); x <= box.max().x(); x += kLeafDim)
            for (int y = first(box.min().y()); y <= box.max().y(); y += kLeafDim)
                for (int z = first(box.min().z()); z <= box.max().z(); z += kLeafDim)
                    reach.emplace_back(openvdb::Coord(x, y, z), k);
    }
    std::sort(reach.begin(), reach.end());

    const auto boxOf = [&](const openvdb::Coord& o) {
        const Vec3d lo = Vec3d(o.x(), o.y(), o.z()) * h - Vec3d(0.5 * h);
        return BBoxd(lo, lo + Vec3d(kLeafDim * h));
    };
    // Each key's bound over the box alone; keys that cannot reach into the
    // box's support are dropped from its list (marked by an invalid index).
    constexpr std::uint32_t kDropped = ~std::uint32_t(0);
    std::vector<double> bounds(reach.size());
    tbb::parallel_for(std::size_t(0), reach.size(), [&](std::size_t i) {
        bounds[i] = keys[reach[i].second].gradientBound(boxOf(reach[i].first));
        if (bounds[i] == 0.0) reach[i].second = kDropped;
    });

    struct Leaf { openvdb::Coord origin; std::size_t begin, end; double bound; };
    std::vector<Leaf> leaves;
    for (std::size_t i = 0; i < reach.size();) {
        std::size_t j = i;
        double bound = 0.0;
        while (j < reach.size() && reach[j].first == reach[i].first) bound += bounds[j++];
        leaves.push_back({reach[i].first, i, j, bound});
        i = j;
    }

    std::vector<char> keep(leaves.size(), 0);
    const double radius = h * std::sqrt(3.0) / 2.0;
    tbb::parallel_for(std::size_t(0), leaves.size(), [&](std::size_t i) {
        const double margin = leaves[i].bound * radius;
        if (!std::isfinite(margin)) {
            keep[i] = 1;
            return;
        }
        double lo = 0.0, hi = 0.0;  // a missing leaf is all background 0
        if (const auto* leaf = field.tree().probeConstLeaf(leaves[i].origin)) {
            lo = hi = leaf->getValue(0);
            for (auto it = leaf->cbeginValueAll(); it; ++it) {
                lo = std::min(lo, double(*it));
                hi = std::max(hi, double(*it));
            }
        }
        keep[i] = lo - margin <= magic && magic <= hi + margin;
    });

    SurfaceRegions result;
    for (std::size_t i = 0; i < leaves.size(); ++i) {
        if (!keep[i]) continue;
        const std::uint32_t first = std::uint32_t(result.keys.size());
        for (std::size_t r = leaves[i].begin; r < leaves[i].end; ++r) {
            if (reach[r].second != kDropped) result.keys.push_back(reach[r].second);
        }
        result.regions.push_back({boxOf(leaves[i].origin), leaves[i].bound, first,
                                  std::uint32_t(result.keys.size() - first)});
    }
    return result;
}

bool clipRayToBox(const BBoxd& box, const Vec3d& origin, const Vec3d& direction, double tMin, double tMax,
                  double& t0, double& t1)
{
    t0 = tMin;
    t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        const double inv = 1.0 / direction[a];
        double near = (box.min()[a] - origin[a]) * inv;
        double far = (box.max()[a] - origin[a]) * inv;
        if (near > far) std::swap(near, far);
        if (std::isnan(near)) near = -INFINITY;  // origin on a face of a slab the ray runs along
        if (std::isnan(far)) far = INFINITY;
        t0 = std::max(t0, near);
        t1 = std::min(t1, far);
        if (t0 > t1) return false;
    }
    return true;
}

} // namespace softvdb
