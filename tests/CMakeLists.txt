find_package(GTest REQUIRED)

# Tests render on lavapipe unless configured otherwise (-DVKSCAN_TEST_ICD= for
# the system's default Vulkan driver, e.g. a real GPU).
file(GLOB LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd*.json)
set(VKSCAN_TEST_ICD "${LAVAPIPE_ICD}" CACHE STRING "Vulkan ICD json the tests use (empty: loader default)")
# The tests' kernel variants are kept in the build folder, not the user's cache.
set(TEST_ENV "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}" "VKSCAN_CACHE_DIR=${CMAKE_BINARY_DIR}/kernel-cache")
if(VKSCAN_TEST_ICD)
  list(APPEND TEST_ENV "VK_DRIVER_FILES=${VKSCAN_TEST_ICD}" "VK_ICD_FILENAMES=${VKSCAN_TEST_ICD}")
endif()

set(BUNNY /usr/share/glmark2/models/bunny.obj)
add_executable(vkscan_tests test_raster.cpp test_viewing.cpp test_gpu.cpp test_peer.cpp test_cli.cpp
  test_lighting.cpp test_prototypes.cpp test_scene.cpp test_lines.cpp test_radiosity.cpp test_radiosity_closed_form.cpp test_shadows.cpp
  test_textures.cpp test_texture_files.cpp test_gltf.cpp test_bands.cpp
  test_tiles.cpp test_shaders.cpp test_texel_words.cpp test_scene_doc.cpp test_kernel_variants.cpp test_messy.cpp test_fuzz_corpus.cpp test_sequences.cpp test_animation.cpp test_view.cpp test_formats.cpp test_radiosity_export.cpp test_points_colors.cpp test_vertex_pass.cpp
  fuzz/targets.cpp)
target_link_libraries(vkscan_tests PRIVATE vkscan_cli GTest::gtest_main)
target_compile_definitions(vkscan_tests PRIVATE VKSCAN_EXE="$<TARGET_FILE:vkscan>" VKSCAN_BUNNY="${BUNNY}"
  VKSCAN_SCENES="${CMAKE_SOURCE_DIR}/scenes" VKSCAN_BUILD_DIR="${CMAKE_BINARY_DIR}" VKSCAN_DOCS="${CMAKE_SOURCE_DIR}/docs" VKSCAN_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
target_include_directories(vkscan_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(vkscan_tests vkscan)

# Labels, so that CI's legs pick tests by what they exercise (ctest -L / -LE):
#   slow     a 16384 x 16384 image and ten million triangles (about a minute each)
#   peer     against lavapipe's own graphics pipeline
#   kernels  the compute kernels against the CPU reference (CI runs them again
#            at lavapipe's 128-bit vectors)
#   unit     everything else
# Each test is discovered once: the filters do not overlap.
include(GoogleTest)
# The environment comes through `env` as the tests' launcher: a list given as
# the ENVIRONMENT property of gtest_discover_tests is split into separate
# arguments, which pair up as other properties and swallow the LABELS.
set_property(TARGET vkscan_tests PROPERTY CROSSCOMPILING_EMULATOR /usr/bin/env ${TEST_ENV})
set(SLOW_TESTS "BandsGpu.A16384SquareImageRendersInBands:BandsGpu.TenMillionTrianglesRenderInChunks")
set(KERNEL_TESTS "*Gpu*:*Textures*:*Shadows*:*Lines*")
foreach(group slow peer kernels unit)
  if(group STREQUAL "slow")
    set(filter "${SLOW_TESTS}")
  elseif(group STREQUAL "peer")
    set(filter "Peer.*")
  elseif(group STREQUAL "kernels")
    set(filter "${KERNEL_TESTS}-${SLOW_TESTS}:Peer.*")
  else()
    set(filter "*-${SLOW_TESTS}:Peer.*:${KERNEL_TESTS}")
  endif()
  gtest_discover_tests(vkscan_tests TEST_FILTER "${filter}" PROPERTIES LABELS ${group} DISCOVERY_TIMEOUT 60)
endforeach()

# The Python module's tests, by Debian's python3 and pytest.
if(VKSCAN_PYTHON)
  add_test(NAME python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES LABELS python ENVIRONMENT
    "${TEST_ENV};PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;VKSCAN_EXE=$<TARGET_FILE:vkscan>;VKSCAN_SCENES=${CMAKE_SOURCE_DIR}/scenes;VKSCAN_BUNNY=${BUNNY}")
endif()

# libFuzzer targets (configure with clang and -DVKSCAN_FUZZ=ON; .ci/run does).
option(VKSCAN_FUZZ "build the libFuzzer targets (clang only)" OFF)
if(VKSCAN_FUZZ)
  foreach(target obj scene gltf image assimp)
    add_executable(fuzz_${target} fuzz/fuzz_main.cpp fuzz/targets.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE FUZZ_TARGET=${target})
    target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE vkscan_core)
  endforeach()
endif()
