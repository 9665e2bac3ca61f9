find_package(GTest REQUIRED)

# Tests render on lavapipe unless configured otherwise (-DVKSCAN_TEST_ICD= for
# the system's default Vulkan driver, e.g. a real GPU).
file(GLOB LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd*.json)
set(VKSCAN_TEST_ICD "${LAVAPIPE_ICD}" CACHE STRING "Vulkan ICD json the tests use (empty: loader default)")
set(TEST_ENV "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}")
if(VKSCAN_TEST_ICD)
  list(APPEND TEST_ENV "VK_DRIVER_FILES=${VKSCAN_TEST_ICD}" "VK_ICD_FILENAMES=${VKSCAN_TEST_ICD}")
endif()

set(BUNNY /usr/share/glmark2/models/bunny.obj)
add_executable(vkscan_tests test_raster.cpp test_viewing.cpp test_gpu.cpp test_peer.cpp test_cli.cpp
  test_lighting.cpp test_prototypes.cpp test_scene.cpp test_lines.cpp test_radiosity.cpp test_shadows.cpp
  test_textures.cpp test_texture_files.cpp test_gltf.cpp
  test_shaders.cpp test_messy.cpp)
target_link_libraries(vkscan_tests PRIVATE vkscan_core GTest::gtest_main)
target_compile_definitions(vkscan_tests PRIVATE VKSCAN_EXE="$<TARGET_FILE:vkscan>" VKSCAN_BUNNY="${BUNNY}"
  VKSCAN_SCENES="${CMAKE_SOURCE_DIR}/scenes")
add_dependencies(vkscan_tests vkscan)

include(GoogleTest)
gtest_discover_tests(vkscan_tests PROPERTIES ENVIRONMENT "${TEST_ENV}" DISCOVERY_TIMEOUT 60)
