# The library, one folder per stage of the pipeline (docs/architecture.md).
# Static unless asked otherwise (-DSOFTVDB_SHARED=ON); position-independent
# either way, so it can go into a shared object such as a language binding.
if(SOFTVDB_SHARED)
  set(SOFTVDB_LIBRARY_TYPE SHARED)
else()
  set(SOFTVDB_LIBRARY_TYPE STATIC)
endif()
add_library(softvdb ${SOFTVDB_LIBRARY_TYPE}
  softvdb/core/AtomicFile.cpp
  softvdb/core/Error.cpp
  softvdb/core/FramePattern.cpp
  softvdb/core/Identifiers.cpp
  softvdb/core/InputFile.cpp
  softvdb/core/Memory.cpp
  softvdb/core/Libm.cpp
  softvdb/core/SharedFolder.cpp
  softvdb/core/Simd.cpp
  softvdb/core/Text.cpp
  softvdb/field/FieldSampler.cpp
  softvdb/field/Kernel.cpp
  softvdb/field/ParticleAnisotropy.cpp
  softvdb/field/ParticleField.cpp
  softvdb/field/Key.cpp
  softvdb/field/Shape.cpp
  softvdb/field/GaugeGradients.cpp
  softvdb/field/Powers.cpp
  softvdb/field/SphereGradients.cpp
  softvdb/field/BallPoints.cpp
  softvdb/field/NearTerms.cpp
  softvdb/field/RayLanes.cpp
  softvdb/scene/FrameMotion.cpp
  softvdb/scene/KeyFileReader.cpp
  softvdb/scene/Overrides.cpp
  softvdb/scene/RenderPass.cpp
  softvdb/scene/Scene.cpp
  softvdb/scene/SceneReader.cpp
  softvdb/scene/SceneWriter.cpp
  softvdb/grid/BandField.cpp
  softvdb/grid/Lattice.cpp
  softvdb/grid/LevelSet.cpp
  softvdb/grid/Mesh.cpp
  softvdb/grid/MeshStats.cpp
  softvdb/grid/Rasterize.cpp
  softvdb/grid/GaugeRows.cpp
  softvdb/grid/RoundRows.cpp
  softvdb/grid/SurfaceAttributes.cpp
  softvdb/grid/SurfaceCells.cpp
  softvdb/render/Camera.cpp
  softvdb/render/Cryptomatte.cpp
  softvdb/render/GuideMesh.cpp
  softvdb/render/RayScene.cpp
  softvdb/render/Render.cpp
  softvdb/render/Shading.cpp
  softvdb/render/SurfaceRegions.cpp
  softvdb/io/ExrIO.cpp
  softvdb/io/MeshIO.cpp
  softvdb/io/PlyBody.cpp
  softvdb/io/PlyHeader.cpp
  softvdb/io/ParticleIO.cpp
  softvdb/io/PlyParticles.cpp
  softvdb/io/VtkParticles.cpp
  softvdb/io/VdbPoints.cpp
  softvdb/io/VdbIO.cpp
  softvdb/anim/CrawlScene.cpp
  softvdb/anim/WormModel.cpp
  softvdb/anim/WormRig.cpp
  softvdb/pipeline/Exports.cpp
  softvdb/pipeline/Frames.cpp
  softvdb/pipeline/Job.cpp
  softvdb/pipeline/ParticleScene.cpp
  softvdb/pipeline/Sequence.cpp
  softvdb/pipeline/Summary.cpp
  softvdb/farm/Process.cpp
  softvdb/farm/SlurmFarm.cpp
  softvdb/farm/SlurmQueue.cpp
)
add_library(softvdb::softvdb ALIAS softvdb)

# The version header comes from project(VERSION ...).
set(SOFTVDB_GENERATED_INCLUDE "${CMAKE_CURRENT_BINARY_DIR}/include")
configure_file(softvdb/core/Version.h.in "${SOFTVDB_GENERATED_INCLUDE}/softvdb/core/Version.h" @ONLY)

target_include_directories(softvdb PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${SOFTVDB_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(softvdb PUBLIC cxx_std_17)
target_link_libraries(softvdb
  PUBLIC OpenVDB::openvdb TBB::tbb
  PRIVATE yaml-cpp fmt::fmt embree OpenEXR::OpenEXR OpenEXR::Iex xxhash murmurhash sleef)
target_compile_options(softvdb PRIVATE -Wall -Wextra)
# No fused multiply-adds: with them (a -march that has FMA) the scalar loops
# would round differently from the vector lanes (core/Lanes.h), and one
# build's outputs from another's.
target_compile_options(softvdb PRIVATE -ffp-contract=off)
set_target_properties(softvdb PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME softvdb)

# Public headers: every header but the internal YAML helpers.
install(DIRECTORY softvdb/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softvdb
  FILES_MATCHING PATTERN "*.h"
  PATTERN "YamlReader.h" EXCLUDE)
install(FILES "${SOFTVDB_GENERATED_INCLUDE}/softvdb/core/Version.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/softvdb/core)
install(TARGETS softvdb EXPORT softvdbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
