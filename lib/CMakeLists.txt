add_library(softvdb STATIC
  softvdb/AtomicFile.cpp
  softvdb/Camera.cpp
  softvdb/ExrIO.cpp
  softvdb/Error.cpp
  softvdb/FieldSampler.cpp
  softvdb/FramePattern.cpp
  softvdb/Kernel.cpp
  softvdb/Key.cpp
  softvdb/LevelSet.cpp
  softvdb/Mesh.cpp
  softvdb/MeshIO.cpp
  softvdb/Pipeline.cpp
  softvdb/Rasterize.cpp
  softvdb/RayScene.cpp
  softvdb/Render.cpp
  softvdb/Scene.cpp
  softvdb/SceneReader.cpp
  softvdb/SceneWriter.cpp
  softvdb/Shading.cpp
  softvdb/SurfaceRegions.cpp
  softvdb/VdbIO.cpp
  softvdb/Worm.cpp
)
target_include_directories(softvdb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(softvdb
  PUBLIC OpenVDB::openvdb TBB::tbb
  PRIVATE yaml-cpp fmt::fmt embree OpenEXR::OpenEXR)
target_compile_options(softvdb PRIVATE -Wall -Wextra)
