#include "softvdb/io/ParticleIO.h"

#include "softvdb/core/Error.h"

#include <algorithm>
#include <cctype>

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
} // namespace

bool isParticleFile(const std::string& path)
{
    const std::string ext = lowerExtension(path);
    return ext == ".ply" || ext == ".vtk" || ext == ".vdb";
}

Particles readParticles(const std::string& path)
{
    const std::string ext = lowerExtension(path);
    if (ext == ".ply") return readPlyParticles(path);
    if (ext == ".vtk") return readVtkParticles(path);
    if (ext == ".vdb") return readVdbPoints(path);
    throw ParseError(path, 0, 0, "", "is not a particle file (expected .ply, .vtk or .vdb)");
}

} // namespace softvdb
