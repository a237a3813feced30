#pragma once
/// @file SceneWriter.h
/// @brief Writes a Scene as a YAML scene file that SceneReader reads back to
/// the same model (keys in flow style, one per line; frames as docs/scene-format.md shows).

#include "softvdb/scene/Scene.h"

#include <ostream>
#include <string>

namespace softvdb {

/// The scene as a scene file's text, which reads back to the same scene.
/// Throws InputError for what a scene file cannot hold: keys that move
/// along their own velocities (particles made from arrays), which would
/// otherwise come back still.
void writeSceneYaml(std::ostream& out, const Scene& scene, const std::string& description = "");

/// Atomic: a temporary file renamed into place. Throws IoError.
void writeScene(const std::string& path, const Scene& scene, const std::string& description = "");

} // namespace softvdb
