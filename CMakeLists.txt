cmake_minimum_required(VERSION 3.25)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries go into the Python module too
project(vkscan LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The CPU reference must round like the kernels, which use `precise`:
# no fused multiply-adds.
add_compile_options(-Wall -Wextra -Wshadow -Wno-missing-field-initializers -ffp-contract=off)
# Warnings are errors in CI's builds (CI=true), and wherever asked for.
if("$ENV{CI}" STREQUAL "true")
  set(VKSCAN_WERROR_DEFAULT ON)
else()
  set(VKSCAN_WERROR_DEFAULT OFF)
endif()
option(VKSCAN_WERROR "treat compiler warnings as errors" ${VKSCAN_WERROR_DEFAULT})
if(VKSCAN_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyexr REQUIRED)
find_package(glslang REQUIRED)
find_package(SPIRV-Tools-opt REQUIRED)
find_program(GLSLANG glslangValidator REQUIRED)

# Kernels: GLSL -> SPIR-V words (glslang's -x: a comma-separated list) that
# host/vk/spirv.cpp includes. The depfile makes a change to a shaders/shared/
# header rebuild the kernels that include it.
set(SHADERS raster.comp raster_lines.comp raster_points.comp light_corners.comp hemicube_sum.comp classify.comp shade.comp tiles.comp shadow_tiles.comp peer.vert peer.frag baseline.vert baseline_shadow.vert baseline.frag points_baseline.vert points_baseline.frag)
set(SPIRV_DIR ${CMAKE_BINARY_DIR}/spirv)
file(MAKE_DIRECTORY ${SPIRV_DIR})
set(SPIRV_INCS)
foreach(shader ${SHADERS})
  set(src ${CMAKE_SOURCE_DIR}/shaders/${shader})
  set(out ${SPIRV_DIR}/${shader}.inc)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG} -V --target-env vulkan1.2 -x -I${CMAKE_SOURCE_DIR}/shaders
            --quiet --depfile ${out}.d -o ${out} ${src}
    DEPENDS ${src}
    DEPFILE ${out}.d
    COMMENT "glslang ${shader}")
  list(APPEND SPIRV_INCS ${out})
endforeach()

# The renderer as a library: scenes, frames, kernels, the Vulkan backend, the
# CPU reference and radiosity. The command line (host/app) is built on top.
find_library(LIBDEFLATE deflate REQUIRED)
find_package(glfw3 REQUIRED)  # Debian's libglfw3-dev: `vkscan view`'s window
find_package(assimp REQUIRED)  # Debian's libassimp-dev: the mesh formats besides OBJ and glTF  # Debian's libdeflate-dev: the PNG writer's DEFLATE
add_library(vkscan_core STATIC
  host/util/image_io.cpp host/util/png.cpp
  host/scene/scene.cpp host/scene/scene_json.cpp host/scene/scene_keys.cpp host/scene/scene_objects.cpp host/scene/obj.cpp
  host/scene/animation.cpp host/scene/scene_animation.cpp
  host/scene/gltf.cpp host/scene/gltf_accessors.cpp host/scene/gltf_animation.cpp host/scene/assimp.cpp host/scene/assimp_checks.cpp host/scene/normals.cpp host/scene/prototypes.cpp host/scene/texture.cpp
  host/frame/frame.cpp host/frame/frame_stages.cpp host/frame/camera.cpp host/frame/clip.cpp host/frame/setup.cpp host/frame/tiles.cpp
  host/frame/bands.cpp host/frame/plan.cpp host/frame/wireframe.cpp host/frame/shadows.cpp host/frame/shade_constants.cpp
  host/frame/motion.cpp host/frame/points.cpp host/frame/vertex_pass.cpp
  host/radiosity/radiosity.cpp host/radiosity/hemicube.cpp host/radiosity/patches.cpp host/radiosity/closed_form.cpp
  host/reference/cpu_reference.cpp
  host/kernels/shader_compiler.cpp host/kernels/variants.cpp
  host/vk/buffer.cpp host/vk/check.cpp host/vk/context.cpp host/vk/devices.cpp host/vk/graphics_baseline.cpp host/vk/image.cpp host/vk/points_baseline.cpp
  host/vk/graphics_peer.cpp host/vk/gpu_renderer.cpp host/vk/gpu_hemicube.cpp host/vk/gpu_frame.cpp host/vk/kernel.cpp host/vk/present.cpp
  host/vk/raster_pipeline.cpp host/vk/spirv.cpp
  ${SPIRV_INCS})
target_include_directories(vkscan_core PUBLIC host ${CMAKE_SOURCE_DIR} PRIVATE ${SPIRV_DIR})
# glslang is built without RTTI: the file that subclasses its includer must be
# too (UBSan's vptr check would otherwise ask for typeinfo glslang never made).
set_source_files_properties(host/kernels/shader_compiler.cpp PROPERTIES COMPILE_OPTIONS "-fno-rtti")
target_compile_definitions(vkscan_core PRIVATE VKSCAN_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders")
target_link_libraries(vkscan_core PUBLIC Vulkan::Vulkan glm::glm tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF
                      tinyexr::tinyexr glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
                      SPIRV-Tools-opt
                      nlohmann_json::nlohmann_json Threads::Threads ${LIBDEFLATE} glfw assimp::assimp)

# The library API (include/vkscan/vkscan.h), and the frame settings every
# command shares with it.
add_library(vkscan_api STATIC host/api/scene.cpp host/api/scene_animation.cpp host/api/renderer.cpp host/api/frame_settings.cpp
  host/api/encode.cpp)
target_include_directories(vkscan_api PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(vkscan_api PUBLIC vkscan_core)

# The command line, on the API: its options, the render, radiosity, bench and diff commands.
add_library(vkscan_cli STATIC
  host/app/cli.cpp host/app/render.cpp host/app/watch.cpp host/app/bench.cpp host/app/diff.cpp
  host/app/radiosity_run.cpp host/app/aovs.cpp host/app/sequence.cpp host/app/frame_writer.cpp host/app/view.cpp host/app/radiosity_view.cpp host/app/radiosity_gltf.cpp)
target_link_libraries(vkscan_cli PUBLIC vkscan_api CLI11::CLI11)

add_executable(vkscan host/app/main.cpp)
target_link_libraries(vkscan PRIVATE vkscan_cli)
# The minimal graphics program bench/startup.sh times vkscan's processes against.
add_executable(vkscan_baseline_render bench/baseline_render.cpp)
target_link_libraries(vkscan_baseline_render PRIVATE vkscan_cli)

# The Python module, against Debian's /usr/bin/python3 (whose numpy, pytest
# and dask the tests use), written to build/python/vkscan/.
option(VKSCAN_PYTHON "build the Python module" ON)
if(VKSCAN_PYTHON)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_vkscan NO_EXTRAS python/module.cpp)
  target_link_libraries(_vkscan PRIVATE vkscan_api)
  set(VKSCAN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
  set_target_properties(_vkscan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VKSCAN_PYTHON_DIR}/vkscan)
  # The package's Python files, each copied when it changes (not only when
  # the extension relinks).
  file(GLOB VKSCAN_PY CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/vkscan/*.py)
  set(VKSCAN_PY_COPIES "")
  foreach(py ${VKSCAN_PY})
    get_filename_component(name ${py} NAME)
    set(copy ${VKSCAN_PYTHON_DIR}/vkscan/${name})
    add_custom_command(OUTPUT ${copy} COMMAND ${CMAKE_COMMAND} -E make_directory ${VKSCAN_PYTHON_DIR}/vkscan
                       COMMAND ${CMAKE_COMMAND} -E copy ${py} ${copy} DEPENDS ${py})
    list(APPEND VKSCAN_PY_COPIES ${copy})
  endforeach()
  add_custom_target(vkscan_python_files ALL DEPENDS ${VKSCAN_PY_COPIES})
  add_dependencies(_vkscan vkscan_python_files)
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('purelib', 'deb_system'))"
                  OUTPUT_VARIABLE VKSCAN_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  install(DIRECTORY ${VKSCAN_PYTHON_DIR}/vkscan DESTINATION ${VKSCAN_PYTHON_SITE})
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
