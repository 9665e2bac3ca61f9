// The readers a user's files reach, as fuzz targets: each takes any bytes,
// and must either load them or throw std::exception, never crash, hang or
// run out of memory. libFuzzer drives them in CI (fuzz_main.cpp, clang); the
// test suite replays the committed corpus through them (test_fuzz_corpus.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace vks::fuzz {

int obj(const uint8_t* data, size_t size);     // load_obj, then a frame of the mesh
int scene(const uint8_t* data, size_t size);   // load_scene_json, then a small frame
int gltf(const uint8_t* data, size_t size);    // load_gltf (.glb by its magic, else .gltf)
int image(const uint8_t* data, size_t size);   // PFM, EXR and stb_image (PNG, JPEG, ...) readers
int assimp(const uint8_t* data, size_t size);  // load_assimp on PLY, OFF or STL (by the first bytes)

// The corpus folder of a target, by name (obj, scene, gltf, image).
using Target = int (*)(const uint8_t*, size_t);
Target by_name(const std::string& name);

}  // namespace vks::fuzz
