# libFuzzer harnesses for the readers, built with clang on their own:
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz && tests/fuzz/run.sh build-fuzz 60
# They compile only the sources the readers and the larva model need (no
# OpenVDB tools), instrumented for libFuzzer, ASan and UBSan. The main build
# runs the same harnesses over the corpus with the ordinary compiler
# (tests/CMakeLists.txt, fuzz_corpus_*).
cmake_minimum_required(VERSION 3.20)
project(softvdb_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

file(GLOB _openvdb_module_dirs /usr/lib/*/cmake/OpenVDB /usr/lib/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${_openvdb_module_dirs})
find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)

set(LIB ${CMAKE_CURRENT_SOURCE_DIR}/../../lib)
add_library(softvdb_readers STATIC
  ${LIB}/softvdb/core/AtomicFile.cpp
  ${LIB}/softvdb/core/Error.cpp
  ${LIB}/softvdb/core/FramePattern.cpp
  ${LIB}/softvdb/core/Identifiers.cpp
  ${LIB}/softvdb/core/InputFile.cpp
  ${LIB}/softvdb/core/Libm.cpp
  ${LIB}/softvdb/core/Memory.cpp
  ${LIB}/softvdb/core/SharedFolder.cpp
  ${LIB}/softvdb/core/Simd.cpp
  ${LIB}/softvdb/core/Text.cpp
  ${LIB}/softvdb/field/FieldSampler.cpp
  ${LIB}/softvdb/field/GaugeGradients.cpp
  ${LIB}/softvdb/field/Kernel.cpp
  ${LIB}/softvdb/field/Powers.cpp
  ${LIB}/softvdb/field/Key.cpp
  ${LIB}/softvdb/field/Shape.cpp
  ${LIB}/softvdb/field/SphereGradients.cpp
  ${LIB}/softvdb/field/BallPoints.cpp
  ${LIB}/softvdb/field/NearTerms.cpp
  ${LIB}/softvdb/scene/KeyFileReader.cpp
  ${LIB}/softvdb/scene/RenderPass.cpp
  ${LIB}/softvdb/scene/Scene.cpp
  ${LIB}/softvdb/scene/SceneReader.cpp
  ${LIB}/softvdb/scene/SceneWriter.cpp
  ${LIB}/softvdb/anim/WormModel.cpp
  ${LIB}/softvdb/anim/WormRig.cpp
)
set(SANITIZE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_compile_options(softvdb_readers PUBLIC ${SANITIZE} -ffp-contract=off)
target_include_directories(softvdb_readers PUBLIC ${LIB})
target_link_libraries(softvdb_readers PUBLIC OpenVDB::openvdb TBB::tbb yaml-cpp fmt::fmt xxhash sleef)
target_link_options(softvdb_readers PUBLIC -fsanitize=address,undefined)

foreach(harness scene_reader key_reader rig)
  add_executable(${harness}_fuzz ${harness}_fuzz.cpp)
  target_link_libraries(${harness}_fuzz PRIVATE softvdb_readers)
  target_link_options(${harness}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
