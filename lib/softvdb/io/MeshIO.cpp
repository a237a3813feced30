#include "softvdb/io/MeshIO.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/Version.h"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace softvdb {

namespace {

std::string lowerExtension(const std::string& path)
{
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

struct FileCloser { void operator()(std::FILE* f) const { if (f) std::fclose(f); } };
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Mesh files carry display colours: OBJ's `v x y z r g b` and PLY's uchar
// colours are read as sRGB by Blender, MeshLab and most viewers, while the
// keys' colours are linear. The sRGB transfer function, clamped to [0, 1].
float srgbEncoded(float linear)
{
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

unsigned char srgbByte(float linear) { return static_cast<unsigned char>(std::lround(srgbEncoded(linear) * 255.0f)); }

void writeAll(std::FILE* file, const void* data, std::size_t size, const std::string& path)
{
    if (size > 0 && std::fwrite(data, 1, size, file) != size) {
        throw IoError("cannot write " + path + ": " + std::strerror(errno));
    }
}

void writeObj(std::FILE* file, const Mesh& mesh, const std::string& path)
{
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "# softvdb {}: {} vertices, {} faces\n", kVersion, mesh.points.size(),
                   mesh.faceCount());
    const auto flush = [&] {
        writeAll(file, out.data(), out.size(), path);
        out.clear();
    };
    // Shortest round-trip float formatting: exact and deterministic.
    const bool colored = !mesh.colors.empty();
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const auto& p = mesh.points[i];
        if (colored) {
            const auto& c = mesh.colors[i];
            fmt::format_to(std::back_inserter(out), "v {} {} {} {:.4f} {:.4f} {:.4f}\n", p[0], p[1], p[2],
                           srgbEncoded(c[0]), srgbEncoded(c[1]), srgbEncoded(c[2]));
        } else {
            fmt::format_to(std::back_inserter(out), "v {} {} {}\n", p[0], p[1], p[2]);
        }
        if (out.size() > (1 << 20)) flush();
    }
    for (const auto& n : mesh.normals) {
        fmt::format_to(std::back_inserter(out), "vn {} {} {}\n", n[0], n[1], n[2]);
        if (out.size() > (1 << 20)) flush();
    }
    for (const auto& t : mesh.triangles) {
        fmt::format_to(std::back_inserter(out), "f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        if (out.size() > (1 << 20)) flush();
    }
    for (const auto& q : mesh.quads) {
        fmt::format_to(std::back_inserter(out), "f {0}//{0} {1}//{1} {2}//{2} {3}//{3}\n", q[0] + 1, q[1] + 1,
                       q[2] + 1, q[3] + 1);
        if (out.size() > (1 << 20)) flush();
    }
    flush();
}

void writePly(std::FILE* file, const Mesh& mesh, const std::string& path)
{
    const bool colored = !mesh.colors.empty();
    const bool moving = !mesh.velocities.empty();
    const std::string header = fmt::format(
        "ply\nformat binary_little_endian 1.0\ncomment softvdb {}\nelement vertex {}\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n{}"
        "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        kVersion, mesh.points.size(),
        std::string(colored ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "")
            + (moving ? "property float vx\nproperty float vy\nproperty float vz\n" : ""),
        mesh.faceCount());
    writeAll(file, header.data(), header.size(), path);
    static_assert(sizeof(float) == 4, "PLY float is 4 bytes");
    // x86-64 is little-endian, as the header says. Written in blocks, so the
    // file's buffers stay small next to the mesh.
    constexpr std::size_t kBlock = 1 << 16;
    const std::size_t vertexBytes = 6 * sizeof(float) + (colored ? 3 : 0) + (moving ? 3 * sizeof(float) : 0);
    std::vector<char> vertices;
    vertices.reserve(std::min(mesh.points.size(), kBlock) * vertexBytes);
    const auto putFloat = [&](float v) {
        const char* bytes = reinterpret_cast<const char*>(&v);
        vertices.insert(vertices.end(), bytes, bytes + sizeof v);
    };
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        for (int a = 0; a < 3; ++a) putFloat(mesh.points[i][a]);
        for (int a = 0; a < 3; ++a) putFloat(mesh.normals[i][a]);
        if (colored) {
            for (int a = 0; a < 3; ++a) vertices.push_back(char(srgbByte(mesh.colors[i][a])));
        }
        if (moving) {
            for (int a = 0; a < 3; ++a) putFloat(mesh.velocities[i][a]);
        }
        if (vertices.size() >= kBlock * vertexBytes || i + 1 == mesh.points.size()) {
            writeAll(file, vertices.data(), vertices.size(), path);
            vertices.clear();
        }
    }
    std::vector<char> faces;
    faces.reserve(kBlock * 17);
    const auto put = [&](const std::uint32_t* indices, unsigned char count) {
        faces.push_back(char(count));
        const char* bytes = reinterpret_cast<const char*>(indices);
        faces.insert(faces.end(), bytes, bytes + count * sizeof(std::uint32_t));
        if (faces.size() >= kBlock * 16) {
            writeAll(file, faces.data(), faces.size(), path);
            faces.clear();
        }
    };
    for (const auto& t : mesh.triangles) put(t.asPointer(), 3);
    for (const auto& q : mesh.quads) put(q.asPointer(), 4);
    writeAll(file, faces.data(), faces.size(), path);
}

} // namespace

MeshFormat meshFormatOf(const std::string& path)
{
    const std::string ext = lowerExtension(path);
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".ply") return MeshFormat::Ply;
    throw InputError("cannot tell the mesh format of '" + path + "': use a name ending in .obj or .ply");
}

void writeMesh(const std::string& path, const Mesh& mesh)
{
    const MeshFormat format = meshFormatOf(path);
    AtomicFile output(path);
    {
        const int fd = ::dup(output.fd());
        FilePtr file(fd >= 0 ? ::fdopen(fd, "wb") : nullptr);
        if (!file) {
            const int e = errno;
            if (fd >= 0) ::close(fd);
            throw IoError("cannot write " + path + ": " + std::strerror(e));
        }
        if (format == MeshFormat::Obj) writeObj(file.get(), mesh, path);
        else writePly(file.get(), mesh, path);
        if (std::fclose(file.release()) != 0) throw IoError("cannot write " + path + ": " + std::strerror(errno));
    }
    output.commit();
}

} // namespace softvdb
