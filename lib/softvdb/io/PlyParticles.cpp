// PLY particles: the vertex element of a PLY file (ParticleIO.h).
#include "softvdb/core/Error.h"
#include "softvdb/core/InputFile.h"
#include "softvdb/core/Libm.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Text.h"
#include "softvdb/io/ParticleIO.h"
#include "softvdb/io/PlyBody.h"
#include "softvdb/io/PlyHeader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

namespace softvdb {

namespace {

double decode(const unsigned char* at, PlyType type, bool bigEndian)
{
    unsigned char b[8];
    const std::size_t size = plyTypeSize(type);
    for (std::size_t i = 0; i < size; ++i) b[i] = at[bigEndian ? size - 1 - i : i];
    switch (type) {
    case PlyType::Int8: return double(std::int8_t(b[0]));
    case PlyType::UInt8: return double(b[0]);
    case PlyType::Int16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
    }
    case PlyType::UInt16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
    }
    case PlyType::Int32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
    }
    case PlyType::UInt32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
    }
    case PlyType::Float32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
    }
    case PlyType::Float64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
    }
    }
    return 0.0;
}

/// sRGB-encoded 0–1 to linear, as the mesh writer encodes colours.
float srgbDecoded(double v)
{
    const double c = std::clamp(v, 0.0, 1.0);
    return float(c <= 0.04045 ? c / 12.92 : libm::pow((c + 0.055) / 1.055, 2.4));
}

/// Where each property of interest sits in a vertex row, or -1.
struct VertexLayout
{
    int x = -1, y = -1, z = -1, radius = -1, vx = -1, vy = -1, vz = -1, red = -1, green = -1, blue = -1, id = -1;
};

VertexLayout layoutOf(const PlyElement& vertex, const std::string& path)
{
    VertexLayout l;
    l.x = vertex.find("x");
    l.y = vertex.find("y");
    l.z = vertex.find("z");
    l.radius = vertex.find("radius") >= 0 ? vertex.find("radius") : vertex.find("pscale");
    l.vx = vertex.find("vx");
    l.vy = vertex.find("vy");
    l.vz = vertex.find("vz");
    l.red = vertex.find("red");
    l.green = vertex.find("green");
    l.blue = vertex.find("blue");
    l.id = vertex.find("id");
    for (const auto& [index, name] : {std::pair{l.x, "x"}, std::pair{l.y, "y"}, std::pair{l.z, "z"}}) {
        if (index < 0)
            throw ParseError(path, vertex.line, 0, "", std::string("element vertex has no property ") + name);
    }
    // Other list properties are skipped; one that is read must be a scalar.
    for (const int index : {l.x, l.y, l.z, l.radius, l.vx, l.vy, l.vz, l.red, l.green, l.blue, l.id}) {
        if (index >= 0 && vertex.properties[std::size_t(index)].isList) {
            throw ParseError(path, vertex.line, 0, "",
                             "property " + vertex.properties[std::size_t(index)].name
                                 + " of element vertex is a list; it must be a scalar");
        }
    }
    return l;
}

/// Whether an ASCII value is one its property's type can hold: an integer
/// type takes whole numbers in its range (a uchar colour of 300 or 2.5 is
/// a broken file, not a colour to clamp).
bool holds(PlyType type, double v)
{
    const auto whole = [&](double lo, double hi) { return v >= lo && v <= hi && std::floor(v) == v; };
    switch (type) {
    case PlyType::Int8: return whole(-128.0, 127.0);
    case PlyType::UInt8: return whole(0.0, 255.0);
    case PlyType::Int16: return whole(-32768.0, 32767.0);
    case PlyType::UInt16: return whole(0.0, 65535.0);
    case PlyType::Int32: return whole(-2147483648.0, 2147483647.0);
    case PlyType::UInt32: return whole(0.0, 4294967295.0);
    case PlyType::Float32: return !(std::abs(v) > double(std::numeric_limits<float>::max())); // NaN: refused later
    case PlyType::Float64: return true;
    }
    return false;
}

void store(Particles& out, const VertexLayout& l, const std::vector<PlyProperty>& props, std::size_t i,
           const std::vector<double>& row)
{
    out.positions[i] = Vec3d(row[l.x], row[l.y], row[l.z]);
    if (l.radius >= 0) out.radii[i] = float(row[l.radius]);
    if (l.vx >= 0) out.velocities[i] = Vec3f(float(row[l.vx]), float(row[l.vy]), float(row[l.vz]));
    if (l.red >= 0) {
        const bool bytes = props[l.red].type == PlyType::UInt8;
        const auto channel = [&](int p) {
            return bytes ? srgbDecoded(row[p] / 255.0) : float(std::clamp(row[p], 0.0, 1.0));
        };
        out.colors[i] = Vec3f(channel(l.red), channel(l.green), channel(l.blue));
    }
    if (l.id >= 0) out.ids[i] = std::int64_t(row[l.id]);
}

} // namespace

Particles readPlyParticles(const std::string& path)
{
    const RegularFile file(path, RegularFile::Symlinks::Follow);
    if (!file.isOpen()) throw ParseError(path, 0, 0, "", "cannot open the particle file (" + file.reason() + ")");
    if (file.size() == 0) throw ParseError(path, 0, 0, "", "is empty, not a PLY file");
    const PlyHeader header = readPlyHeader(file, path);
    const PlyElement* vertex = header.find("vertex");
    if (!vertex) throw ParseError(path, header.lines, 0, "", "has no element vertex");
    const VertexLayout layout = layoutOf(*vertex, path);

    Particles out;
    out.source = path;
    const std::uint64_t count = vertex->count;
    const bool binary = header.encoding != PlyEncoding::Ascii;
    const bool big = header.encoding == PlyEncoding::BinaryBigEndian;
    // Where the vertex rows start: after the elements before them, which
    // must be of fixed size to be skipped in a binary file.
    std::uint64_t offset = header.dataOffset;
    std::size_t asciiSkip = 0;
    // A count is refused before it is multiplied: rows of `bytes` each from
    // `offset` must end within the file (an ASCII row takes at least a byte).
    const auto fits = [&](const PlyElement& e, std::uint64_t bytes) {
        const std::uint64_t room = file.size() > offset ? file.size() - offset : 0;
        if (e.count > room / std::max<std::uint64_t>(bytes, 1)) {
            throw ParseError(path, e.line, 0, "",
                             "element " + e.name + " " + std::to_string(e.count)
                                 + " needs more bytes than the file holds: it is truncated or corrupt");
        }
    };
    for (const PlyElement& e : header.elements) {
        if (&e == vertex) break;
        if (binary) {
            if (e.fixedRowBytes() == 0 && !e.properties.empty()) {
                throw ParseError(path, e.line, 0, "",
                                 "element " + e.name + " before vertex has lists; it cannot be skipped");
            }
            fits(e, e.fixedRowBytes());
            offset += e.count * e.fixedRowBytes();
        } else {
            fits(e, 1);
            asciiSkip += std::size_t(e.count);
        }
    }
    const std::size_t rowBytes = vertex->fixedRowBytes();
    if (binary) fits(*vertex, rowBytes);
    // The elements after vertex are not read, but a file cut inside one is
    // a broken file all the same (a copy that stopped early): refused, not
    // half used. The vertex rows' own end is found as they are read.
    const PlyBodyExtent extent = measurePlyBody(file, header);
    if (extent.shortIn && *extent.shortIn > std::size_t(vertex - header.elements.data())) {
        const PlyElement& cut = header.elements[*extent.shortIn];
        throw ParseError(path, cut.line, 0, "",
                         "the file is truncated: it ends inside element " + cut.name + " (" + std::to_string(cut.count)
                             + " rows), after the vertices");
    }
    // An ASCII row is at least two bytes a property.
    if (!binary && double(count) * double(vertex->properties.size()) * 2.0 > double(file.size())) {
        throw ParseError(path, vertex->line, 0, "",
                         "element vertex " + std::to_string(count) + " is more than the file can hold");
    }
    const std::size_t n = std::size_t(count);
    out.positions.resize(n);
    if (layout.radius >= 0) out.radii.resize(n);
    if (layout.vx >= 0 && layout.vy >= 0 && layout.vz >= 0)
        out.velocities.resize(n);
    else if (layout.vx >= 0 || layout.vy >= 0 || layout.vz >= 0)
        throw ParseError(path, vertex->line, 0, "", "velocities need all of vx vy vz");
    VertexLayout l = layout;
    if (out.velocities.empty()) l.vx = -1;
    if (l.red >= 0 && l.green >= 0 && l.blue >= 0)
        out.colors.resize(n);
    else if (l.red >= 0 || l.green >= 0 || l.blue >= 0)
        throw ParseError(path, vertex->line, 0, "", "colours need all of red green blue");
    else
        l.red = -1;
    if (l.id >= 0) out.ids.resize(n);

    std::vector<double> row(vertex->properties.size());
    if (binary && rowBytes == 0) {
        // Rows of different lengths (a list property, skipped): read in turn.
        const std::uint64_t room = file.size() > offset ? file.size() - offset : 0;
        if (room > kMaxParticleFileBytes) {
            throw ParseError(path, vertex->line, 0, "",
                             "rows with list properties are read whole, and these are "
                             "more than "
                                 + std::to_string(kMaxParticleFileBytes >> 30) + " GiB");
        }
        std::vector<unsigned char> data(static_cast<std::size_t>(room));
        if (!file.readAt(data.data(), data.size(), offset)) throw ParseError(path, 0, 0, "", "cannot read the file");
        std::size_t at = 0;
        const auto take = [&](std::size_t bytes, std::size_t i) {
            if (bytes > data.size() - at) {
                throw ParseError(path, 0, 0, "",
                                 "cannot read particle " + std::to_string(i) + ": the file is truncated");
            }
            const unsigned char* here = data.data() + at;
            at += bytes;
            return here;
        };
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t p = 0; p < row.size(); ++p) {
                const PlyProperty& property = vertex->properties[p];
                if (!property.isList) {
                    row[p] = decode(take(plyTypeSize(property.type), i), property.type, big);
                    continue;
                }
                const double items = decode(take(plyTypeSize(property.countType), i), property.countType, big);
                if (!(items >= 0.0)) {
                    throw ParseError(path, 0, 0, property.name,
                                     "particle " + std::to_string(i) + ": a list of negative length");
                }
                if (items * double(plyTypeSize(property.type)) > double(data.size() - at)) take(data.size() + 1, i);
                take(std::size_t(items) * plyTypeSize(property.type), i);
                row[p] = 0.0;
            }
            store(out, l, vertex->properties, i, row);
        }
    } else if (binary) {
        constexpr std::size_t kBlockRows = 1 << 14;
        std::vector<unsigned char> block(kBlockRows * std::max<std::size_t>(rowBytes, 1));
        for (std::size_t first = 0; first < n; first += kBlockRows) {
            const std::size_t rows = std::min(kBlockRows, n - first);
            if (!file.readAt(block.data(), rows * rowBytes, offset + std::uint64_t(first) * rowBytes)) {
                throw ParseError(path, 0, 0, "",
                                 "cannot read particle " + std::to_string(first) + ": the file is truncated");
            }
            for (std::size_t r = 0; r < rows; ++r) {
                const unsigned char* at = block.data() + r * rowBytes;
                for (std::size_t p = 0; p < row.size(); ++p) {
                    row[p] = decode(at, vertex->properties[p].type, big);
                    at += plyTypeSize(vertex->properties[p].type);
                }
                store(out, l, vertex->properties, first + r, row);
            }
        }
    } else {
        std::string text(std::size_t(file.size() - header.dataOffset), '\0');
        if (!file.readAt(text.data(), text.size(), header.dataOffset))
            throw ParseError(path, 0, 0, "", "cannot read the file");
        std::istringstream in(text);
        std::string line;
        for (std::size_t skip = 0; skip < asciiSkip && std::getline(in, line);) {
            if (line.find_first_not_of(" \t\r") != std::string::npos) ++skip;
        }
        int lineNumber = header.lines + int(asciiSkip);
        for (std::size_t i = 0; i < n; ++i) {
            do {
                ++lineNumber;
                if (!std::getline(in, line)) {
                    throw ParseError(path, lineNumber, 0, "",
                                     "the file ends at particle " + std::to_string(i) + " of " + std::to_string(n));
                }
            } while (line.find_first_not_of(" \t\r") == std::string::npos);
            std::istringstream values(line);
            std::string token;
            for (std::size_t p = 0; p < row.size(); ++p) {
                if (vertex->properties[p].isList) {
                    // Its length, then as many items: skipped.
                    token.clear();
                    values >> token;
                    char* end = nullptr;
                    const double items = std::strtod(token.c_str(), &end);
                    if (end == token.c_str() || *end != '\0' || !(items >= 0.0) || std::floor(items) != items) {
                        throw ParseError(path, lineNumber, 0, vertex->properties[p].name,
                                         "particle " + std::to_string(i) + ": expected a list's length, got '"
                                             + escapeControl(token.substr(0, 40)) + "'");
                    }
                    for (double k = 0.0; k < items; k += 1.0) {
                        if (!(values >> token)) {
                            throw ParseError(path, lineNumber, 0, vertex->properties[p].name,
                                             "particle " + std::to_string(i) + ": the list ends early");
                        }
                    }
                    row[p] = 0.0;
                    continue;
                }
                // A whole token a value: "0.1f" is not 0.1 followed by a bad next field.
                char* end = nullptr;
                token.clear();
                if (values >> token) row[p] = std::strtod(token.c_str(), &end);
                if (!end || *end != '\0' || end == token.c_str()) {
                    throw ParseError(path, lineNumber, 0, vertex->properties[p].name,
                                     "particle " + std::to_string(i) + ": expected a number, got '"
                                         + escapeControl(token.substr(0, 40)) + "'");
                }
                if (!holds(vertex->properties[p].type, row[p])) {
                    std::ostringstream what;
                    what << "particle " << i << ": " << row[p] << " is not a value of its type";
                    throw ParseError(path, lineNumber, 0, vertex->properties[p].name, what.str());
                }
            }
            if (values >> token) {
                throw ParseError(path, lineNumber, 0, "",
                                 "particle " + std::to_string(i) + ": more values than the "
                                     + std::to_string(row.size()) + " properties of element vertex");
            }
            store(out, l, vertex->properties, i, row);
            if (!isFinite(out.positions[i])) {
                throw ParseError(path, lineNumber, 0, "", "particle " + std::to_string(i) + ": position is not finite");
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!isFinite(out.positions[i])) {
            throw ParseError(path, 0, 0, "", "particle " + std::to_string(i) + ": position is not finite");
        }
        if (!out.radii.empty() && !(out.radii[i] > 0.0f && std::isfinite(out.radii[i]))) {
            throw ParseError(path, 0, 0, "", "particle " + std::to_string(i) + ": radius must be finite and > 0");
        }
    }
    return out;
}

} // namespace softvdb
