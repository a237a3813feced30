#include "softvdb/grid/MeshStats.h"

#include "softvdb/core/Text.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>

namespace softvdb {

namespace {

/// The faces' edges as a CSR table by lower vertex: bucket `lo` holds, for
/// every face edge {lo, hi}, the word hi·2 + (1 if the face runs lo → hi).
/// Two linear passes with atomic counters; each bucket is then sorted on its
/// own, so the table does not depend on the thread count.
struct EdgeTable
{
    std::vector<std::uint32_t> start; // bucket lo is words[start[lo], start[lo + 1])
    std::vector<std::uint64_t> words;

    explicit EdgeTable(const Mesh& mesh)
    {
        const std::size_t points = mesh.points.size();
        std::unique_ptr<std::atomic<std::uint32_t>[]> counts(new std::atomic<std::uint32_t>[points + 1]);
        for (std::size_t i = 0; i <= points; ++i) counts[i].store(0, std::memory_order_relaxed);
        const auto forEachEdge = [&](auto&& visit) {
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size()),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t f = r.begin(); f != r.end(); ++f) {
                                      const auto& t = mesh.triangles[f];
                                      for (int e = 0; e < 3; ++e) visit(t[e], t[(e + 1) % 3]);
                                  }
                              });
            tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.quads.size()),
                              [&](const tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t f = r.begin(); f != r.end(); ++f) {
                                      const auto& q = mesh.quads[f];
                                      for (int e = 0; e < 4; ++e) visit(q[e], q[(e + 1) % 4]);
                                  }
                              });
        };
        forEachEdge(
            [&](std::uint32_t a, std::uint32_t b) { counts[std::min(a, b)].fetch_add(1, std::memory_order_relaxed); });
        start.resize(points + 1);
        std::uint32_t sum = 0;
        for (std::size_t i = 0; i < points; ++i) {
            start[i] = sum;
            sum += counts[i].load(std::memory_order_relaxed);
            counts[i].store(start[i], std::memory_order_relaxed); // now the fill cursor
        }
        start[points] = sum;
        words.resize(sum);
        forEachEdge([&](std::uint32_t a, std::uint32_t b) {
            const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
            words[counts[lo].fetch_add(1, std::memory_order_relaxed)] = std::uint64_t(hi) * 2 + (a < b ? 1 : 0);
        });
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t p = r.begin(); p != r.end(); ++p) std::sort(&words[start[p]], &words[start[p + 1]]);
        });
    }
};

struct EdgeCounts
{
    std::size_t edges = 0, boundary = 0, nonManifold = 0, misoriented = 0;
};

struct Measures
{
    double volume = 0.0, area = 0.0;
};

Measures triangleMeasures(const Vec3d& pa, const Vec3d& pb, const Vec3d& pc)
{
    return {pa.dot(pb.cross(pc)) / 6.0, 0.5 * (pb - pa).cross(pc - pa).length()};
}

} // namespace

std::string MeshStats::closure() const
{
    if (closed()) return "closed";
    std::string what;
    const auto add = [&](const std::string& part) { what += (what.empty() ? "" : ", ") + part; };
    if (boundaryEdges) add(plural(boundaryEdges, "boundary edge"));
    if (nonManifoldEdges) add(plural(nonManifoldEdges, "edge") + " of more than two faces");
    if (misorientedEdges) add(plural(misorientedEdges, "edge") + " between faces wound against each other");
    return std::string(boundaryEdges ? "open" : "not manifold") + " (" + what + ")";
}

MeshStats measureMesh(const Mesh& mesh)
{
    MeshStats stats;
    stats.points = mesh.points.size();
    stats.triangles = mesh.triangles.size();
    stats.quads = mesh.quads.size();
    if (!mesh.points.empty()) {
        stats.bounds = BBoxd(Vec3d(mesh.points[0]), Vec3d(mesh.points[0]));
        for (const auto& p : mesh.points) stats.bounds.expand(Vec3d(p));
    }

    // Closure: per undirected edge, how many faces use it and how many run
    // each way; two faces that agree in orientation traverse it once each way.
    const EdgeTable table(mesh);
    const EdgeCounts counts = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, mesh.points.size()), EdgeCounts(),
        [&](const tbb::blocked_range<std::size_t>& r, EdgeCounts c) {
            for (std::size_t p = r.begin(); p != r.end(); ++p) {
                for (std::uint32_t i = table.start[p]; i < table.start[p + 1];) {
                    std::uint32_t j = i;
                    int forward = 0;
                    while (j < table.start[p + 1] && table.words[j] / 2 == table.words[i] / 2)
                        forward += int(table.words[j++] & 1);
                    const int faces = int(j - i);
                    ++c.edges;
                    if (faces == 1)
                        ++c.boundary;
                    else if (faces > 2)
                        ++c.nonManifold;
                    else if (forward != 1)
                        ++c.misoriented;
                    i = j;
                }
            }
            return c;
        },
        [](EdgeCounts a, const EdgeCounts& b) {
            a.edges += b.edges;
            a.boundary += b.boundary;
            a.nonManifold += b.nonManifold;
            a.misoriented += b.misoriented;
            return a;
        });
    stats.edges = counts.edges;
    stats.boundaryEdges = counts.boundary;
    stats.nonManifoldEdges = counts.nonManifold;
    stats.misorientedEdges = counts.misoriented;

    // Volume and area, summed in a split that does not depend on the thread
    // count, so the printed figures are the same on any machine.
    const auto measure = [&](const tbb::blocked_range<std::size_t>& r, Measures m) {
        for (std::size_t f = r.begin(); f != r.end(); ++f) {
            Measures t;
            if (f < mesh.triangles.size()) {
                const auto& tri = mesh.triangles[f];
                t = triangleMeasures(Vec3d(mesh.points[tri[0]]), Vec3d(mesh.points[tri[1]]),
                                     Vec3d(mesh.points[tri[2]]));
            } else {
                const auto& q = mesh.quads[f - mesh.triangles.size()];
                const Vec3d p0(mesh.points[q[0]]), p1(mesh.points[q[1]]), p2(mesh.points[q[2]]), p3(mesh.points[q[3]]);
                const Measures a = triangleMeasures(p0, p1, p2), b = triangleMeasures(p0, p2, p3);
                t = {a.volume + b.volume, a.area + b.area};
            }
            m.volume += t.volume;
            m.area += t.area;
        }
        return m;
    };
    const Measures total = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, mesh.triangles.size() + mesh.quads.size(), 4096), Measures(), measure,
        [](Measures a, const Measures& b) {
            return Measures{a.volume + b.volume, a.area + b.area};
        });
    stats.signedVolume = total.volume;
    stats.area = total.area;
    return stats;
}

} // namespace softvdb
