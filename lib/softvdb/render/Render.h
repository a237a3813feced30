#pragma once
/// @file Render.h
/// @brief Renders a frame of a scene: primary rays find the first crossing
/// of F = M (directly in the exact field, or on the extracted mesh), are
/// shaded, and are averaged over stratified samples into an Image.

#include "softvdb/core/Progress.h"
#include "softvdb/render/Camera.h"
#include "softvdb/render/Image.h"
#include "softvdb/scene/Scene.h"

#include <optional>
#include <vector>

namespace softvdb {

enum class SurfaceMode
{
    Direct,  ///< march the exact field inside Embree user geometry (no mesh)
    Mesh,    ///< trace the extracted mesh's triangles
};

struct RenderOptions
{
    SurfaceMode surface = SurfaceMode::Direct;
    std::optional<int> samples;                   ///< overrides render.samples
    std::optional<std::pair<int, int>> resolution; ///< overrides camera.resolution (width, height)
    std::optional<std::vector<RenderPass>> passes; ///< overrides render.passes
    std::optional<std::pair<double, double>> shutter; ///< overrides render.shutter (frames, relative)
};

struct RenderResult
{
    Image image;
    PinholeCamera camera;
    std::size_t primitives = 0;  ///< Embree primitives: regions or triangles
    int samplesPerPixel = 1;     ///< stratified grid, at least the samples asked for
    double coverage = 0.0;       ///< Σ alpha over the image, in pixels
};

/// "OPEN,CLOSE" (the command line's --shutter) as frames; throws InputError
/// for anything else, or close before open.
std::pair<double, double> parseShutter(const std::string& text);

/// The camera a render of a frame uses: the frame's own, the scene's, or,
/// when neither is given, one that frames where the surface can be over
/// every frame; resolution overridden if asked.
Camera renderCamera(const Scene& scene, int frame, const std::optional<std::pair<int, int>>& resolution);

/// Renders a frame. Throws InputError for a frame the scene lacks or samples
/// out of range, MemoryLimitError for work beyond run.maxMemoryBytes.
RenderResult renderFrame(const Scene& scene, int frame, const RenderOptions& options, const RunSettings& run = {});

} // namespace softvdb
