cmake_minimum_required(VERSION 3.25)
project(vkscan LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# The CPU reference must round like the kernels, which use `precise`:
# no fused multiply-adds.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off)

find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyexr REQUIRED)
find_package(glslang REQUIRED)
find_program(GLSLANG glslangValidator REQUIRED)

# Kernels: GLSL -> SPIR-V words (glslang's -x: a comma-separated list) that
# host/vk/spirv.cpp includes. The depfile makes a change to a shaders/shared/
# header rebuild the kernels that include it.
set(SHADERS raster.comp raster_lines.comp light_corners.comp hemicube_sum.comp classify.comp shade.comp tiles.comp peer.vert peer.frag baseline.vert baseline.frag)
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

add_library(vkscan_core STATIC
  host/bands.cpp host/bench.cpp host/camera.cpp host/clip.cpp host/cli.cpp host/cpu_reference.cpp host/diff.cpp host/frame.cpp
  host/aovs.cpp host/gltf.cpp host/image_io.cpp host/shader_compiler.cpp host/watch.cpp host/texture.cpp host/normals.cpp host/obj.cpp host/prototypes.cpp host/render.cpp host/tiles.cpp
  host/hemicube.cpp host/patches.cpp host/radiosity.cpp host/radiosity_run.cpp host/scene.cpp
  host/scene_json.cpp host/scene_objects.cpp host/setup.cpp host/shade_constants.cpp host/shadows.cpp host/wireframe.cpp
  host/vk/buffer.cpp host/vk/check.cpp host/vk/context.cpp host/vk/devices.cpp host/vk/graphics_baseline.cpp host/vk/graphics_peer.cpp
  host/vk/gpu_renderer.cpp host/vk/gpu_frame.cpp host/vk/kernel.cpp host/vk/raster_pipeline.cpp host/vk/spirv.cpp
  ${SPIRV_INCS})
target_include_directories(vkscan_core PUBLIC host PRIVATE ${SPIRV_DIR})
# glslang is built without RTTI: the file that subclasses its includer must be
# too (UBSan's vptr check would otherwise ask for typeinfo glslang never made).
set_source_files_properties(host/shader_compiler.cpp PROPERTIES COMPILE_OPTIONS "-fno-rtti")
target_compile_definitions(vkscan_core PRIVATE VKSCAN_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders")
target_link_libraries(vkscan_core PUBLIC Vulkan::Vulkan glm::glm tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF tinyexr::tinyexr
                      glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
                      CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)

add_executable(vkscan host/main.cpp)
target_link_libraries(vkscan PRIVATE vkscan_core)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
