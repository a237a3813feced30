#pragma once
/// @file softvdb.h
/// @brief The public API of softvdb in one include: read a scene, take the
/// keys of a frame, build its summed field, and export a frame as a VDB, a
/// mesh or an EXR, directly or as frame jobs.
///
///     softvdb::Scene scene = softvdb::readScene("scene.yaml");
///     for (int frame : scene.frameNumbers()) {
///         const std::vector<softvdb::Key>& keys = scene.keysOfFrame(frame);
///         openvdb::FloatGrid::Ptr field = softvdb::buildFrameField(scene, frame);
///         softvdb::exportMesh(scene, frame, softvdb::expandFramePattern("out_####.obj", frame));
///     }
///
/// Everything reports errors as exceptions derived from softvdb::Error.

#include "softvdb/core/AtomicFile.h"
#include "softvdb/core/Conventions.h"
#include "softvdb/core/Error.h"
#include "softvdb/core/FramePattern.h"
#include "softvdb/core/Limits.h"
#include "softvdb/core/Math.h"
#include "softvdb/core/Memory.h"
#include "softvdb/core/Progress.h"
#include "softvdb/core/Ray.h"
#include "softvdb/core/Simd.h"
#include "softvdb/core/Text.h"
#include "softvdb/core/Version.h"

#include "softvdb/field/FieldSampler.h"
#include "softvdb/field/Kernel.h"
#include "softvdb/field/Key.h"
#include "softvdb/field/KeyEvaluator.h"
#include "softvdb/field/ParticleField.h"
#include "softvdb/field/Shape.h"

#include "softvdb/scene/KeyFileReader.h"
#include "softvdb/scene/Overrides.h"
#include "softvdb/scene/Scene.h"
#include "softvdb/scene/SceneReader.h"
#include "softvdb/scene/SceneWriter.h"

#include "softvdb/grid/Lattice.h"
#include "softvdb/grid/LevelSet.h"
#include "softvdb/grid/Mesh.h"
#include "softvdb/grid/MeshStats.h"
#include "softvdb/grid/Rasterize.h"

#include "softvdb/render/Camera.h"
#include "softvdb/render/Image.h"
#include "softvdb/render/Render.h"
#include "softvdb/render/SurfaceRegions.h"

#include "softvdb/io/ExrIO.h"
#include "softvdb/io/MeshIO.h"
#include "softvdb/io/ParticleIO.h"
#include "softvdb/io/VdbIO.h"

#include "softvdb/anim/CrawlScene.h"
#include "softvdb/anim/WormModel.h"
#include "softvdb/anim/WormRig.h"

#include "softvdb/pipeline/Exports.h"
#include "softvdb/pipeline/Frames.h"
#include "softvdb/pipeline/Job.h"
#include "softvdb/pipeline/ParticleScene.h"
#include "softvdb/pipeline/Sequence.h"
#include "softvdb/pipeline/Summary.h"

#include "softvdb/farm/Process.h"
#include "softvdb/farm/SlurmFarm.h"
