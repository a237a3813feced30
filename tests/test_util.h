#pragma once
// Helpers shared by the tests: scenes built in code and brute-force truth.

#include <softvdb/core/Error.h>
#include <softvdb/field/Key.h>

#include <openvdb/openvdb.h>
#include <tbb/global_control.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace softvdb::test {

/// Every shape and every kernel, from the library's own tables: a new shape
/// or kernel is covered by every test that loops over these.
inline std::vector<Shape> allShapes()
{
    std::vector<Shape> shapes;
    for (const ShapeTraits& t : shapeTable()) shapes.push_back(t.shape);
    return shapes;
}
inline std::vector<KernelType> allKernels()
{
    std::vector<KernelType> kernels;
    for (const KernelTraits& t : kernelTable()) kernels.push_back(t.type);
    return kernels;
}

inline Key lone(Shape shape, KernelType kernel, double n = 3.0)
{
    Key key;
    key.shape = shape;
    key.kernel = Kernel(kernel);
    key.n = n;
    key.axes = shape == Shape::Sphere ? Vec3d(10.0) : Vec3d(10.0, 10.0, 15.0);
    return key;
}

/// A path in the temporary folder, unique to a test file by its `suite` name.
inline std::string tempPath(const std::string& suite, const std::string& name)
{
    return (std::filesystem::temp_directory_path() / ("softvdb_" + suite + "_" + name)).string();
}

/// A file's bytes ("" when it cannot be read).
inline std::string readBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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

/// 24 keys of every shape and kernel, rotated, some negative, overlapping.
inline std::vector<Key> mixedScene()
{
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> position(-10.0, 10.0), size(2.0, 8.0), angle(-180.0, 180.0);
    const Shape shapes[] = {Shape::Sphere, Shape::Superellipsoid, Shape::Cylinder, Shape::Algebraic};
    const KernelType kernels[] = {KernelType::Quartic, KernelType::Wyvill, KernelType::Hermite, KernelType::Blinn};
    std::vector<Key> keys;
    for (int i = 0; i < 24; ++i) {
        Key key;
        key.shape = shapes[i % 4];
        key.kernel = Kernel(kernels[(i / 4) % 4]);
        key.n = 1.0 + i % 5;
        key.exponents = Vec3d(1.0 + i % 3, 2.0, 0.5 + i % 2);
        key.center = Vec3d(position(rng), position(rng), position(rng));
        key.axes = key.shape == Shape::Sphere ? Vec3d(size(rng)) : Vec3d(size(rng), size(rng), size(rng));
        key.worldFromLocal = rotationFromDegrees(Vec3d(angle(rng), angle(rng), angle(rng)));
        key.sign = i % 3 == 2 ? -1.0 : 1.0;
        key.weight = 0.5 + 0.1 * (i % 7);
        keys.push_back(key);
    }
    return keys;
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

/// The field a ParseError names when `parse()` throws one, or "(no error)".
template <typename Parse> std::string parseErrorField(Parse&& parse)
{
    try {
        parse();
    } catch (const ParseError& e) {
        return e.field();
    }
    return "(no error)";
}

/// Whether `write(path)` gives the same bytes at 1 thread and at 2; the two
/// files, named after `name` in the temporary folder, are removed.
template <typename Write> bool sameBytesAtOneAndTwoThreads(const std::string& name, Write&& write)
{
    const std::string one = tempPath("threads", "1_" + name), two = tempPath("threads", "2_" + name);
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        write(one);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        write(two);
    }
    const bool same = readBytes(one) == readBytes(two) && !readBytes(one).empty();
    std::filesystem::remove(one);
    std::filesystem::remove(two);
    return same;
}

} // namespace softvdb::test
