#include "softvdb/io/ParticleIO.h"

#include "softvdb/core/Error.h"
#include "softvdb/core/Text.h"

namespace softvdb {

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
