#include "softvdb/io/MeshIO.h"

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Libm.h"
#include "softvdb/core/Text.h"
#include "softvdb/core/Version.h"
#include "softvdb/io/PlyBody.h"
#include "softvdb/io/PlyHeader.h"

#include <fmt/format.h>

#include <tbb/parallel_for.h>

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

struct FileCloser
{
    void operator()(std::FILE* f) const
    {
        if (f) std::fclose(f);
    }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Mesh files carry display colours: OBJ's `v x y z r g b` and PLY's uchar
// colours are read as sRGB by Blender, MeshLab and most viewers, while the
// keys' colours are linear. The sRGB transfer function, clamped to [0, 1].
float srgbEncoded(float linear)
{
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * float(libm::pow(double(c), 1.0 / 2.4)) - 0.055f;
}

unsigned char srgbByte(float linear) { return static_cast<unsigned char>(std::lround(srgbEncoded(linear) * 255.0f)); }

void writeAll(std::FILE* file, const void* data, std::size_t size, const std::string& path)
{
    if (size > 0 && std::fwrite(data, 1, size, file) != size) {
        throw IoError("cannot write " + path + ": " + std::strerror(errno));
    }
}

/// Writes items [0, count) in order, as encode(begin, end, bytes) appends
/// them to a block: blocks are encoded in parallel, a bounded batch of them
/// at a time, so a mesh of millions of vertices neither waits on one core
/// nor doubles in memory.
template <typename Encode>
void writeInBlocks(std::FILE* file, const std::string& path, std::size_t count, const Encode& encode)
{
    constexpr std::size_t kBlock = 1 << 14; // items a task encodes
    constexpr std::size_t kBatch = 32;      // blocks held at once
    std::vector<std::vector<char>> blocks(kBatch);
    for (std::size_t start = 0; start < count; start += kBlock * kBatch) {
        const std::size_t n = std::min(kBatch, (count - start + kBlock - 1) / kBlock);
        tbb::parallel_for(std::size_t(0), n, [&](std::size_t b) {
            const std::size_t begin = start + b * kBlock;
            blocks[b].clear();
            encode(begin, std::min(count, begin + kBlock), blocks[b]);
        });
        for (std::size_t b = 0; b < n; ++b) writeAll(file, blocks[b].data(), blocks[b].size(), path);
        // A batch is megabytes: on its way to disk while the next is encoded.
        if (start + kBlock * kBatch < count && std::fflush(file) == 0) AtomicFile::startWriteBack(::fileno(file));
    }
}

void appendBytes(std::vector<char>& out, const void* data, std::size_t size)
{
    const char* bytes = static_cast<const char*>(data);
    out.insert(out.end(), bytes, bytes + size);
}

/// The sRGB bytes of linear colours, remembering the last one: a particle
/// frame's vertices mostly share one colour, and the transfer function's pow
/// is the dearest part of writing a vertex.
class SrgbBytes
{
public:
    const unsigned char* operator()(const openvdb::Vec3s& linear)
    {
        if (!mHas || linear != mLinear) {
            for (int a = 0; a < 3; ++a) mBytes[a] = srgbByte(linear[a]);
            mLinear = linear;
            mHas = true;
        }
        return mBytes;
    }

private:
    bool mHas = false;
    openvdb::Vec3s mLinear;
    unsigned char mBytes[3] = {0, 0, 0};
};

void writeObj(std::FILE* file, const Mesh& mesh, const std::string& path)
{
    const std::string header =
        fmt::format("# softvdb {}: {} vertices, {} faces\n", kVersion, mesh.points.size(), mesh.faceCount());
    writeAll(file, header.data(), header.size(), path);
    // Shortest round-trip float formatting: exact and deterministic.
    const bool colored = mesh.hasColors();
    writeInBlocks(file, path, mesh.points.size(), [&](std::size_t begin, std::size_t end, std::vector<char>& out) {
        for (std::size_t i = begin; i < end; ++i) {
            const auto& p = mesh.points[i];
            if (colored) {
                const auto& c = mesh.colors[i];
                fmt::format_to(std::back_inserter(out), "v {} {} {} {:.4f} {:.4f} {:.4f}\n", p[0], p[1], p[2],
                               srgbEncoded(c[0]), srgbEncoded(c[1]), srgbEncoded(c[2]));
            } else {
                fmt::format_to(std::back_inserter(out), "v {} {} {}\n", p[0], p[1], p[2]);
            }
        }
    });
    writeInBlocks(file, path, mesh.normals.size(), [&](std::size_t begin, std::size_t end, std::vector<char>& out) {
        for (std::size_t i = begin; i < end; ++i) {
            const auto& n = mesh.normals[i];
            fmt::format_to(std::back_inserter(out), "vn {} {} {}\n", n[0], n[1], n[2]);
        }
    });
    writeInBlocks(file, path, mesh.triangles.size(), [&](std::size_t begin, std::size_t end, std::vector<char>& out) {
        for (std::size_t i = begin; i < end; ++i) {
            const auto& t = mesh.triangles[i];
            fmt::format_to(std::back_inserter(out), "f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
    });
    writeInBlocks(file, path, mesh.quads.size(), [&](std::size_t begin, std::size_t end, std::vector<char>& out) {
        for (std::size_t i = begin; i < end; ++i) {
            const auto& q = mesh.quads[i];
            fmt::format_to(std::back_inserter(out), "f {0}//{0} {1}//{1} {2}//{2} {3}//{3}\n", q[0] + 1, q[1] + 1,
                           q[2] + 1, q[3] + 1);
        }
    });
}

void writePly(std::FILE* file, const Mesh& mesh, const std::string& path)
{
    const bool colored = mesh.hasColors();
    const bool moving = mesh.hasVelocities();
    const std::string header =
        fmt::format("ply\nformat binary_little_endian 1.0\ncomment softvdb {}\nelement vertex {}\n"
                    "property float x\nproperty float y\nproperty float z\n"
                    "property float nx\nproperty float ny\nproperty float nz\n{}"
                    "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
                    kVersion, mesh.points.size(),
                    std::string(colored ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "")
                        + (moving ? "property float vx\nproperty float vy\nproperty float vz\n" : ""),
                    mesh.faceCount());
    writeAll(file, header.data(), header.size(), path);
    // x86-64 is little-endian, as the header says.
    static_assert(sizeof(openvdb::Vec3s) == 3 * sizeof(float) && sizeof(float) == 4, "PLY float is 4 bytes");
    writeInBlocks(file, path, mesh.points.size(), [&](std::size_t begin, std::size_t end, std::vector<char>& out) {
        SrgbBytes srgb;
        for (std::size_t i = begin; i < end; ++i) {
            appendBytes(out, mesh.points[i].asPointer(), 3 * sizeof(float));
            appendBytes(out, mesh.normals[i].asPointer(), 3 * sizeof(float));
            if (colored) appendBytes(out, srgb(mesh.colors[i]), 3);
            if (moving) appendBytes(out, mesh.velocities[i].asPointer(), 3 * sizeof(float));
        }
    });
    const auto faces = [&](const auto& polygons, unsigned char count) {
        writeInBlocks(file, path, polygons.size(), [&](std::size_t begin, std::size_t end, std::vector<char>& out) {
            for (std::size_t i = begin; i < end; ++i) {
                out.push_back(char(count));
                appendBytes(out, polygons[i].asPointer(), count * sizeof(std::uint32_t));
            }
        });
    };
    faces(mesh.triangles, 3);
    faces(mesh.quads, 4);
}

/// softvdb's OBJ: the counts its first line gives, and a last line ended.
bool objIsWhole(const RegularFile& file)
{
    char first[256] = {0};
    if (!file.readAt(first, std::min<std::uint64_t>(sizeof first - 1, file.size()), 0)) return false;
    unsigned long long vertices = 0, faces = 0;
    char version[64] = {0};
    if (std::sscanf(first, "# softvdb %63[^:]: %llu vertices, %llu faces\n", version, &vertices, &faces) != 3)
        return false;
    BlockReader in(file, 0);
    std::uint64_t v = 0, vn = 0, f = 0;
    int c0 = -1, c1 = -1, last = '\n';
    bool lineStart = true;
    for (int c; (c = in.next()) >= 0; last = c) {
        if (lineStart) {
            c0 = c;
            c1 = -1;
        } else if (c1 < 0) {
            c1 = c;
            if (c0 == 'v' && c == ' ') ++v;
            if (c0 == 'f' && c == ' ') ++f;
            if (c0 == 'v' && c == 'n') ++vn;
        }
        lineStart = c == '\n';
    }
    return last == '\n' && v == vertices && f == faces && (vn == 0 || vn == vertices);
}

} // namespace

bool meshFileIsWhole(const std::string& path)
{
    const RegularFile file(path, RegularFile::Symlinks::Refuse);
    if (!file.isOpen()) return false;
    try {
        if (meshFormatOf(path) == MeshFormat::Obj) return objIsWhole(file);
        const PlyHeader header = readPlyHeader(file, path);
        return measurePlyBody(file, header).whole();
    } catch (const Error&) {
        return false;
    }
}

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
        if (format == MeshFormat::Obj)
            writeObj(file.get(), mesh, path);
        else
            writePly(file.get(), mesh, path);
        if (std::fclose(file.release()) != 0) throw IoError("cannot write " + path + ": " + std::strerror(errno));
    }
    output.commit();
}

} // namespace softvdb
