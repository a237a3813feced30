#pragma once
// Helpers shared by the tests: scenes built in code and brute-force truth.

#include <softvdb/Key.h>

#include <openvdb/openvdb.h>

#include <cmath>
#include <vector>

namespace softvdb::test {

inline Key lone(Shape shape, KernelType kernel, double n = 3.0)
{
    Key key;
    key.shape = shape;
    key.kernel = Kernel(kernel);
    key.n = n;
    key.axes = shape == Shape::Sphere ? Vec3d(10.0) : Vec3d(10.0, 10.0, 15.0);
    return key;
}

/// The thesis's chapter-6 pair: superellipsoid n = 3 and a cylinder across it.
inline std::vector<Key> chapterSixPair(double cylinderSign)
{
    Key a = lone(Shape::Superellipsoid, KernelType::Quartic);
    Key b = lone(Shape::Cylinder, KernelType::Quartic);
    b.center = Vec3d(12.0, 0.0, 0.0);
    b.worldFromLocal = rotationFromDegrees(Vec3d(90.0, 0.0, 0.0));
    b.sign = cylinderSign;
    return {a, b};
}

/// F at a point by the plain sum over every key, in double.
inline double bruteForceField(const std::vector<Key>& keys, const Vec3d& world)
{
    double sum = 0.0;
    for (const Key& key : keys) sum += key.value(world);
    return sum;
}

/// The index box of voxel centres covering every key's world box.
inline openvdb::CoordBBox indexBoxOf(const std::vector<Key>& keys, double h)
{
    BBoxd bounds = keys.front().worldBounds();
    for (const Key& key : keys) bounds.expand(key.worldBounds());
    return openvdb::CoordBBox(
        openvdb::Coord(int(std::floor(bounds.min()[0] / h)) - 1, int(std::floor(bounds.min()[1] / h)) - 1,
                       int(std::floor(bounds.min()[2] / h)) - 1),
        openvdb::Coord(int(std::ceil(bounds.max()[0] / h)) + 1, int(std::ceil(bounds.max()[1] / h)) + 1,
                       int(std::ceil(bounds.max()[2] / h)) + 1));
}

} // namespace softvdb::test
