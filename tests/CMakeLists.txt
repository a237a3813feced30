find_package(GTest REQUIRED)
include(GoogleTest)

set(SOFTVDB_TESTS
  libm_test
  lanes_libm_test
  kernel_test
  key_test
  field_sampler_test
  scene_reader_test
  rasterize_test
  mesh_test
  vdb_io_test
  scenes_test
  render_test
  guided_render_test
  surface_regions_test
  worm_test
  band_mesh_test
  level_set_test
  memory_estimate_test
  mesh_io_test
  surface_attributes_test
  render_passes_test
  frame_motion_test
  lights_test
  motion_blur_test
  particle_field_test
  particle_anisotropy_test
)
foreach(name IN LISTS SOFTVDB_TESTS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE softvdb GTest::gtest_main fmt::fmt)
  target_compile_definitions(${name} PRIVATE
    SOFTVDB_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
    SOFTVDB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# The lanes run here, in the test: the library's rounding (no fused multiply-add).
target_compile_options(lanes_libm_test PRIVATE -ffp-contract=off)
target_link_libraries(render_test PRIVATE OpenEXR::OpenEXR)
target_compile_definitions(guided_render_test PRIVATE SOFTVDB_BENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/bench/scenes")
target_link_libraries(render_passes_test PRIVATE OpenEXR::OpenEXR)

# The command line as a user runs it: exit codes, messages, outputs.
add_test(NAME cli_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:softvdb_cli> ${PROJECT_SOURCE_DIR}/scenes)

# The house format (.clang-format) on every C++ file.
add_test(NAME format_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format_test PROPERTIES SKIP_RETURN_CODE 77)

# The same output bytes whichever code paths glibc and the CPU take.
add_test(NAME cpu_paths_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cpu_paths_test.sh $<TARGET_FILE:softvdb_cli> ${PROJECT_SOURCE_DIR}/scenes
    ${PROJECT_SOURCE_DIR}/bench/scenes)
set_tests_properties(cpu_paths_test PROPERTIES TIMEOUT 600)

# The library's layering: includes run downward, adapters hold their libraries.
add_test(NAME include_order_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_order_test.sh ${PROJECT_SOURCE_DIR}/lib/softvdb)

# Installed and used by another CMake project through find_package.
add_test(NAME consumer_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(consumer_test PROPERTIES TIMEOUT 600)

# Outputs that survive crashes: fsync before rename, SIGKILL mid-sequence and
# the --skip-existing rerun.
add_test(NAME durability_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/durability_test.sh $<TARGET_FILE:softvdb_cli> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(durability_test PROPERTIES TIMEOUT 300)

# softvdb farm on a real single-node Slurm started by the test (skipped, with
# the reason, where it cannot start: not root, no slurm-wlm/munge).
add_test(NAME farm_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/farm_test.sh $<TARGET_FILE:softvdb_cli>)
set_tests_properties(farm_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
target_compile_definitions(memory_estimate_test PRIVATE SOFTVDB_CLI="$<TARGET_FILE:softvdb_cli>")
add_dependencies(memory_estimate_test softvdb_cli)

# The fuzz harnesses over their corpora (seeds and every finding), built
# with the ordinary compiler; tests/fuzz/ builds them for libFuzzer.
foreach(pair scene_reader:scene key_reader:key rig:rig)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 harness)
  list(GET parts 1 corpus)
  add_executable(fuzz_${harness}_corpus fuzz/${harness}_fuzz.cpp fuzz/corpus_main.cpp)
  target_link_libraries(fuzz_${harness}_corpus PRIVATE softvdb)
  add_test(NAME fuzz_corpus_${harness}
    COMMAND fuzz_${harness}_corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${corpus})
endforeach()

# A check named after each defect of the hardening probe.
add_test(NAME hardening_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hardening_test.sh $<TARGET_FILE:softvdb_cli> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(hardening_test PROPERTIES TIMEOUT 600)

# The particle readers against numpy's files and the real SPlisHSPlasH frames.
add_test(NAME particle_io_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/particle_io_test.sh $<TARGET_FILE:softvdb_cli> ${CMAKE_CURRENT_SOURCE_DIR}/data/particles)
set_tests_properties(particle_io_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Python module with pytest, and its example (skipped, with the reason,
# where the module is not built or pytest is missing).
if(SOFTVDB_PYTHON)
  add_test(NAME python_test
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  add_test(NAME python_example
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/particles_to_mesh.py ${CMAKE_CURRENT_BINARY_DIR}/water.ply)
  set_tests_properties(python_test python_example PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SOFTVDB_CLI=$<TARGET_FILE:softvdb_cli>;SOFTVDB_SCENES=${PROJECT_SOURCE_DIR}/scenes;SOFTVDB_PARTICLES=${CMAKE_CURRENT_SOURCE_DIR}/data/particles"
    TIMEOUT 600)
  # pip install . into a fresh venv: the pyproject's route to the same module.
  add_test(NAME pip_install_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:softvdb_cli>)
  set_tests_properties(pip_install_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# The client recipes (examples/blender/) run in Blender headless.
add_test(NAME blender_recipes_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender_recipes_test.sh $<TARGET_FILE:softvdb_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(blender_recipes_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The exports opened in Blender headless, as a DCC user takes them (skipped,
# with the reason, where Blender is not installed).
add_test(NAME blender_import_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender_import_test.sh $<TARGET_FILE:softvdb_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(blender_import_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# A clean checkout has no timings for ctest to order by: the long scripts
# start first, so that neither of ctest -j2's slots ends the run on one alone.
set_tests_properties(farm_test blender_recipes_test cpu_paths_test durability_test hardening_test particle_io_test
  PROPERTIES COST 100)
