#include "softvdb/field/BallPoints.h"

#include "softvdb/core/Lanes.h"

namespace softvdb {

namespace {

/// The scalar test for points [from, count); the index is written at every
/// step and kept only by a hit, so the loop has no branch on the data.
inline std::size_t scalarHits(const double* c, double r2, std::size_t from, std::size_t count, const double* x,
                              const double* y, const double* z, std::uint32_t* hits, std::size_t found)
{
    for (std::size_t j = from; j < count; ++j) {
        const double dx = x[j] - c[0], dy = y[j] - c[1], dz = z[j] - c[2];
        hits[found] = std::uint32_t(j);
        found += dx * dx + dy * dy + dz * dz <= r2;
    }
    return found;
}

#if defined(__x86_64__)

template <typename D> inline std::size_t laneHits(const double* c, double r2, std::size_t count, const double* x,
                                                  const double* y, const double* z, std::uint32_t* hits)
{
    const D cx(c[0]), cy(c[1]), cz(c[2]);
    std::size_t found = 0, j = 0;
    for (; j + D::kWidth <= count; j += D::kWidth) {
        const D dx = D::load(x + j) - cx, dy = D::load(y + j) - cy, dz = D::load(z + j) - cz;
        const unsigned in = bits(dx * dx + dy * dy + dz * dz <= r2);
        for (int l = 0; l < D::kWidth; ++l) {
            hits[found] = std::uint32_t(j + std::size_t(l));
            found += (in >> l) & 1u;
        }
    }
    return scalarHits(c, r2, j, count, x, y, z, hits, found);
}

std::size_t hitsSse2(const double* c, double r2, std::size_t count, const double* x, const double* y, const double* z,
                     std::uint32_t* hits)
{
    return laneHits<lanes::D2>(c, r2, count, x, y, z, hits);
}

SOFTVDB_AVX_FUNCTION std::size_t hitsAvx(const double* c, double r2, std::size_t count, const double* x,
                                         const double* y, const double* z, std::uint32_t* hits)
{
    return laneHits<lanes::D4>(c, r2, count, x, y, z, hits);
}

SOFTVDB_AVX512_FUNCTION std::size_t hitsAvx512(const double* c, double r2, std::size_t count, const double* x,
                                               const double* y, const double* z, std::uint32_t* hits)
{
    return laneHits<lanes::D8>(c, r2, count, x, y, z, hits);
}

#endif

} // namespace

std::size_t pointsInBall(const double* centre, double radiusSquared, std::size_t count, const double* x,
                         const double* y, const double* z, std::uint32_t* hits, SimdPath path)
{
#if defined(__x86_64__)
    switch (path) {
    case SimdPath::Avx512: return hitsAvx512(centre, radiusSquared, count, x, y, z, hits);
    case SimdPath::Avx: return hitsAvx(centre, radiusSquared, count, x, y, z, hits);
    case SimdPath::Sse2: return hitsSse2(centre, radiusSquared, count, x, y, z, hits);
    case SimdPath::Scalar: break;
    }
#else
    (void)path;
#endif
    return scalarHits(centre, radiusSquared, 0, count, x, y, z, hits, 0);
}

} // namespace softvdb
