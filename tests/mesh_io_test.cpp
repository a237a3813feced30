// Mesh files as a reader sees them: the PLY and OBJ written by `mesh` are
// parsed back here with their own small readers, and their vertex colours
// checked against the blended key colours, sRGB-encoded.

#include "test_util.h"

#include <softvdb/io/MeshIO.h>
#include <softvdb/pipeline/Exports.h>
#include <softvdb/scene/Scene.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

using namespace softvdb;
using namespace softvdb::test;

namespace {

struct ReadVertex
{
    Vec3d position;
    Vec3d color; // sRGB-encoded, 0–1
};

/// The inverse of the sRGB transfer function, for comparing in linear terms.
double srgbDecoded(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

std::vector<ReadVertex> readObjVertices(const std::string& path)
{
    std::ifstream in(path);
    std::vector<ReadVertex> out;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("v ", 0) != 0) continue;
        std::istringstream fields(line.substr(2));
        ReadVertex v;
        fields >> v.position[0] >> v.position[1] >> v.position[2] >> v.color[0] >> v.color[1] >> v.color[2];
        EXPECT_TRUE(fields) << "not `v x y z r g b`: " << line;
        out.push_back(v);
    }
    return out;
}

/// Reads a binary PLY whose vertex element is x y z nx ny nz (float), red
/// green blue (uchar), and vx vy vz (float) where the header declares them.
std::vector<ReadVertex> readPlyVertices(const std::string& path, std::string* header,
                                        std::vector<Vec3d>* velocities = nullptr)
{
    const std::string bytes = readBytes(path);
    const std::size_t end = bytes.find("end_header\n");
    if (end == std::string::npos) return {};
    *header = bytes.substr(0, end);
    std::istringstream lines(*header);
    std::string line;
    std::size_t count = 0;
    while (std::getline(lines, line)) {
        if (line.rfind("element vertex ", 0) == 0) count = std::stoul(line.substr(15));
    }
    const char* p = bytes.data() + end + std::strlen("end_header\n");
    std::vector<ReadVertex> out(count);
    for (ReadVertex& v : out) {
        float f[6];
        std::memcpy(f, p, sizeof f);
        p += sizeof f;
        v.position = Vec3d(f[0], f[1], f[2]);
        for (int c = 0; c < 3; ++c) v.color[c] = static_cast<unsigned char>(p[c]) / 255.0;
        p += 3;
        if (header->find("property float vx\nproperty float vy\nproperty float vz\n") != std::string::npos) {
            float w[3];
            std::memcpy(w, p, sizeof w);
            p += sizeof w;
            if (velocities) velocities->push_back(Vec3d(w[0], w[1], w[2]));
        }
    }
    return out;
}

/// Two spheres of different colours, apart, and a third in between that
/// blends with both: every vertex's colour is the blend at it.
Scene colouredScene(double sharpness)
{
    Scene scene;
    scene.magic = 0.5;
    scene.voxelSize = 0.5;
    Key red = lone(Shape::Sphere, KernelType::Wyvill);
    red.axes = Vec3d(4.0);
    red.color = Vec3d(0.9, 0.05, 0.02);
    Key blue = red;
    blue.center = Vec3d(5.0, 0.0, 0.0);
    blue.color = Vec3d(0.02, 0.1, 0.8);
    Key far = red;
    far.center = Vec3d(0.0, 20.0, 0.0);
    far.color = Vec3d(0.2, 0.7, 0.1);
    scene.keys = {red, blue, far};
    scene.render.colorSharpness = sharpness;
    return scene;
}

void expectColoursAreTheBlend(const Scene& scene, const std::vector<ReadVertex>& vertices, double tolerance)
{
    ASSERT_GT(vertices.size(), 100u);
    const FieldSampler sampler(scene.keys);
    double worst = 0.0;
    std::size_t farVertices = 0;
    for (const ReadVertex& v : vertices) {
        const Vec3d expected = sampler.color(v.position, Vec3d(0.8), scene.render.colorSharpness);
        for (int c = 0; c < 3; ++c) {
            const double encoded =
                expected[c] <= 0.0031308 ? 12.92 * expected[c] : 1.055 * std::pow(expected[c], 1.0 / 2.4) - 0.055;
            worst = std::max(worst, std::abs(encoded - v.color[c]));
        }
        // The lone key far away has its own colour exactly, in linear terms.
        if (v.position[1] > 10.0) {
            ++farVertices;
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(srgbDecoded(v.color[c]), scene.keys[2].color[c], 4e-3);
        }
    }
    EXPECT_GT(farVertices, 50u);
    EXPECT_LE(worst, tolerance);
}

} // namespace

TEST(MeshIo, PlyVerticesCarryTheBlendedKeyColour)
{
    for (double sharpness : {1.0, 16.0}) {
        const Scene scene = colouredScene(sharpness);
        const std::string path = tempPath("mesh_io", "colours.ply");
        exportMesh(scene, 0, path);
        std::string header;
        const std::vector<ReadVertex> vertices = readPlyVertices(path, &header);
        EXPECT_NE(header.find("property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"),
                  std::string::npos)
            << header;
        // One byte: half a step of 1/255.
        expectColoursAreTheBlend(scene, vertices, 0.5 / 255.0 + 1e-6);
        std::filesystem::remove(path);
    }
}

TEST(MeshIo, ObjVerticesCarryTheBlendedKeyColour)
{
    const Scene scene = colouredScene(4.0);
    const std::string path = tempPath("mesh_io", "colours.obj");
    exportMesh(scene, 0, path);
    expectColoursAreTheBlend(scene, readObjVertices(path), 0.5e-4 + 1e-6);
    std::filesystem::remove(path);
}

TEST(MeshIo, AMeshWithoutColoursWritesNone)
{
    Mesh mesh;
    mesh.points = {openvdb::Vec3s(0, 0, 0), openvdb::Vec3s(1, 0, 0), openvdb::Vec3s(0, 1, 0)};
    mesh.normals.assign(3, openvdb::Vec3s(0, 0, 1));
    mesh.triangles = {openvdb::Vec3I(0, 1, 2)};
    const std::string ply = tempPath("mesh_io", "plain.ply");
    const std::string obj = tempPath("mesh_io", "plain.obj");
    writeMesh(ply, mesh);
    writeMesh(obj, mesh);
    const std::string plyBytes = readBytes(ply);
    EXPECT_EQ(plyBytes.find("red"), std::string::npos);
    const std::size_t end = plyBytes.find("end_header\n") + std::strlen("end_header\n");
    EXPECT_EQ(plyBytes.size() - end, 3 * 6 * sizeof(float) + (1 + 3 * sizeof(std::uint32_t)));
    EXPECT_NE(readBytes(obj).find("\nv 1 0 0\n"), std::string::npos);
    std::filesystem::remove(ply);
    std::filesystem::remove(obj);
}

TEST(MeshIo, AnEmptyFrameKeepsItsSequencesLayout)
{
    // A scene whose surface vanishes (a magic above every key's peak) still
    // writes the colour properties its other frames have.
    Scene scene;
    Key key;
    key.shape = Shape::Sphere;
    key.axes = Vec3d(2.0);
    scene.keys = {key};
    scene.magic = 5.0;
    scene.voxelSize = 0.25;
    const std::string ply = tempPath("mesh_io", "empty.ply");
    exportMesh(scene, 0, ply);
    const std::string bytes = readBytes(ply);
    EXPECT_NE(bytes.find("element vertex 0\n"), std::string::npos) << bytes;
    EXPECT_NE(bytes.find("property uchar red\nproperty uchar green\nproperty uchar blue\n"), std::string::npos)
        << bytes;
    EXPECT_TRUE(meshFileIsWhole(ply));
    std::filesystem::remove(ply);
}

TEST(MeshIo, PlyVerticesOfAnAnimatedSceneCarryTheirVelocity)
{
    // A sphere rising 0.5 a frame at 30 frames a second: every vertex 15 up.
    Scene scene;
    scene.voxelSize = 0.5;
    scene.frameRate = 30.0;
    for (int f = 0; f < 3; ++f) {
        Key key = lone(Shape::Sphere, KernelType::Wyvill);
        key.id = "ball";
        key.center = Vec3d(0.0, 0.5 * f, 0.0);
        scene.frames.push_back(Frame{f, {key}});
    }
    const std::string path = tempPath("mesh_io", "moving.ply");
    for (int frame : {0, 2}) { // the last frame looks back: the same velocity
        exportMesh(scene, frame, path);
        std::string header;
        std::vector<Vec3d> velocities;
        const std::vector<ReadVertex> vertices = readPlyVertices(path, &header, &velocities);
        ASSERT_EQ(velocities.size(), vertices.size()) << header;
        ASSERT_GT(velocities.size(), 100u);
        for (const Vec3d& v : velocities) ASSERT_LT((v - Vec3d(0.0, 15.0, 0.0)).length(), 1e-5) << v;
    }
    // A still scene's PLY has none.
    Scene still;
    still.voxelSize = 0.5;
    still.keys = scene.frames[0].keys;
    exportMesh(still, 0, path);
    std::string header;
    readPlyVertices(path, &header);
    EXPECT_EQ(header.find("vx"), std::string::npos);
    std::filesystem::remove(path);
}

TEST(MeshIo, IdenticalFilesAtOneAndTwoThreads)
{
    Scene scene;
    scene.voxelSize = 0.25;
    for (int f = 0; f < 2; ++f) {
        Scene still = colouredScene(4.0);
        for (Key& key : still.keys) key.center[0] += 0.3 * f;
        scene.frames.push_back(Frame{f, still.keys});
    }
    scene.render.colorSharpness = 4.0;
    for (const char* name : {"t.ply", "t.obj"}) {
        EXPECT_TRUE(sameBytesAtOneAndTwoThreads(name, [&](const std::string& path) { exportMesh(scene, 0, path); }))
            << name;
    }
}
