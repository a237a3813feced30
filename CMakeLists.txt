cmake_minimum_required(VERSION 3.20)
project(softvdb VERSION 0.1.0 LANGUAGES CXX)

# Release (-O3) by default: what users run and the benchmarks time.
# Profile with -DCMAKE_BUILD_TYPE=RelWithDebInfo (-O2 -g); Debug is opt-in.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Debian installs FindOpenVDB.cmake under the multiarch lib folder; find it
# rather than hard-coding the triplet.
file(GLOB _openvdb_module_dirs
  /usr/lib/*/cmake/OpenVDB /usr/lib/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${_openvdb_module_dirs})

find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)

option(SOFTVDB_BUILD_TESTS "Build the GoogleTest suite" ON)

add_subdirectory(lib)
add_subdirectory(apps)

if(SOFTVDB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
