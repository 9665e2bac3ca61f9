// The minimal Vulkan graphics program that `bench/startup.py` times against
// `vkscan render`: one process that loads the same scene with vkscan's
// loaders, builds the same frame, creates a device and the benchmark
// baseline's graphics pipelines (vertex shader, Phong fragment shader,
// hardware culling, clipping and depth test; depth-only passes for the
// shadow maps, sampled textures), draws it once and writes a PNG.
// Usage: vkscan_baseline_render SCENE OUT.png [WIDTH HEIGHT]
#include <cstdio>
#include <exception>
#include <string>

#include "app/render.h"
#include "util/image_io.h"
#include "vk/gpu.h"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: %s SCENE OUT.png [WIDTH HEIGHT]\n", argv[0]);
    return 2;
  }
  try {
    vks::RenderOptions o;
    o.scene = argv[1];
    if (argc == 5) o.width = std::stoi(argv[3]), o.height = std::stoi(argv[4]);
    const vks::Scene scene = vks::load_scene(o.scene);
    vks::FrameSettings settings = vks::frame_settings(o, scene);
    // The shadow maps' records only: the baseline draws the maps itself.
    settings.keep_shadow_maps = true;
    vks::Gpu gpu({});
    const vks::Frame frame = vks::build_frame(scene.meshes, settings);
    vks::GraphicsBaseline baseline(gpu, frame, scene.meshes);
    vks::write_png(argv[2], frame.width, frame.height, baseline.image());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
