#pragma once
/// @file ParticleScene.h
/// @brief Scenes whose keys come from particle files (docs/particles.md): a
/// particle file (or a `#` pattern of them) given as the scene, and the
/// `particles:` sources of a scene file. The files are read when a frame
/// needs its keys, one frame at a time, so a sequence of a million
/// particles a frame never holds more than one frame's.

#include "softvdb/field/ParticleField.h"
#include "softvdb/scene/Scene.h"

#include <optional>
#include <string>
#include <vector>

namespace softvdb {

/// What the command line sets of every particle source.
struct ParticleOverrides
{
    std::optional<double> radius;         ///< --particle-radius, world units
    std::optional<double> supportRadii;   ///< --support-radius, in radii
    std::optional<ParticleVolume> volume; ///< --particle-volume
    /// --anisotropic: Yu & Turk's kernels, with a source's own parameters
    /// where its scene gives them, the defaults otherwise.
    bool anisotropic = false;
};

/// The scene of `path`: a particle file or a `#` pattern of them (as the
/// files that exist; a pattern that matches none is an InputError), or a
/// scene file read by readScene; `overrides` set every particle source's
/// settings. A scene made of particles alone has splashsurf's defaults:
/// magic 0.6 (its -t) and voxel size r/2 (its -c 0.5), r the particle
/// radius (the median of the file's radii where it has them).
Scene openScene(const std::string& path, const ParticleOverrides& overrides = {}, double maxMemoryBytes = 0.0);

/// The scene of YAML (or JSON) text as openScene makes a scene file's:
/// particle sources' files relative to the folder of `sourceName` (the
/// current folder when it names none), a `#` pattern's frames the files
/// that exist.
Scene openSceneText(const std::string& text, const std::string& sourceName);

/// Whether some of the scene's keys are still in particle files.
bool hasParticles(const Scene& scene);

/// Throws InputError naming the file when a particle file of one of the
/// frames does not exist: a sequence's hole is found before any work.
void checkParticleFiles(const Scene& scene, const std::vector<int>& frames);

/// The scene of one frame with its particles' keys, read from their files
/// (the frame's file of a `#` pattern), after the frame's own keys: a still
/// scene of that frame's keys. Throws ParseError or InputError naming the
/// file for a missing or bad one.
Scene withParticles(const Scene& scene, int frame);

} // namespace softvdb
