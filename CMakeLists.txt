cmake_minimum_required(VERSION 3.20)
project(softvdb VERSION 0.1.0 LANGUAGES CXX)

# As the top-level project softvdb picks its own defaults; as a subproject
# (add_subdirectory, FetchContent) it leaves the build type and tests to
# the parent.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SOFTVDB_TOP_LEVEL ON)
else()
  set(SOFTVDB_TOP_LEVEL OFF)
endif()

if(SOFTVDB_TOP_LEVEL)
  # Release (-O3) by default: what users run and the benchmarks time.
  # Profile with -DCMAKE_BUILD_TYPE=RelWithDebInfo (-O2 -g); Debug is opt-in.
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  # A switch over an enum must name every case: a new shape, kernel or pass
  # the dispatch forgets is a build error, not a silent default.
  add_compile_options(-Werror=switch -Werror=return-type)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    # Paths hashed relative to the source folder (and, for -g builds, not
    # the build folder's name), so that a clone elsewhere, a CI checkout or
    # pip's build of the Python module from a copy of the tree reuses what
    # another build compiled.
    set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${CCACHE_PROGRAM})
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Debian installs FindOpenVDB.cmake under the multiarch lib folder; find it
# rather than hard-coding the triplet.
file(GLOB SOFTVDB_OPENVDB_MODULE_DIRS
  /usr/lib/*/cmake/OpenVDB /usr/lib/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${SOFTVDB_OPENVDB_MODULE_DIRS})

find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)

option(SOFTVDB_BUILD_TESTS "Build the GoogleTest suite" ${SOFTVDB_TOP_LEVEL})
option(SOFTVDB_SHARED "Build libsoftvdb as a shared library (default: static)" OFF)

add_subdirectory(lib)
add_subdirectory(apps)

# The Python module, where pybind11 and the Python headers are found:
# Debian's /usr/bin/python3 (with python3-dev and pybind11-dev) by default.
if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
set(_softvdb_python_default OFF)
if(SOFTVDB_TOP_LEVEL AND pybind11_FOUND AND Python_Development.Module_FOUND)
  set(_softvdb_python_default ON)
endif()
option(SOFTVDB_PYTHON "Build the Python module softvdb (pybind11)" ${_softvdb_python_default})
if(SOFTVDB_PYTHON)
  add_subdirectory(python)
endif()

# find_package(softvdb CONFIG) for other CMake projects: the softvdb::softvdb
# target, its headers and its dependencies.
set(SOFTVDB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/softvdb)
install(EXPORT softvdbTargets NAMESPACE softvdb:: DESTINATION ${SOFTVDB_CMAKE_DIR})
configure_package_config_file(cmake/softvdbConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/softvdbConfig.cmake INSTALL_DESTINATION ${SOFTVDB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/softvdbConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/softvdbConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/softvdbConfigVersion.cmake
  DESTINATION ${SOFTVDB_CMAKE_DIR})

if(SOFTVDB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
