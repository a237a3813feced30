// Reads a scene and writes the mesh of its first frame, through the
// installed library: softvdb_consumer SCENE OUT.obj|OUT.ply
#include <softvdb/softvdb.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s SCENE OUT.obj|OUT.ply\n", argv[0]);
        return 2;
    }
    try {
        const softvdb::Scene scene = softvdb::readScene(argv[1]);
        const int frame = scene.frameNumbers().front();
        std::printf("%s: %zu keys in frame %d, softvdb %s\n", argv[1], scene.keysOfFrame(frame).size(), frame,
                    softvdb::kVersion);
        const softvdb::MeshStats stats = softvdb::exportMesh(scene, frame, argv[2]);
        std::printf("wrote %s: %zu vertices, volume %g, %s\n", argv[2], stats.points, stats.signedVolume,
                    stats.closed() ? "closed" : "open");
        return stats.closed() && stats.signedVolume > 0.0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "softvdb_consumer: error: %s\n", e.what());
        return 1;
    }
}
