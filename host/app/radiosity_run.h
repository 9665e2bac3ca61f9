// `vkscan radiosity` (docs/rendering.md).
#pragma once
#include <string>

#include "frame/frame.h"
#include "scene/scene.h"

namespace vks {

struct RadiosityOptions {
  std::string scene, output = "out.png";
  int hemicube = 256;
  int hemicube_points = 1;  // k x k hemicubes averaged per patch row
  std::string solver = "shooting";
  std::string form_factors = "closed-form";  // "hemicube": the textbook's values, no closed form
  double max_patch_area = 0.05;
  double tolerance = 0.01;
  uint64_t max_shots = 0;    // 0: 100 x patches
  bool ambient = true;       // Cohen et al. 1988's ambient term in the displayed image
  std::string progress_dir;  // an image every `progress_every` shots
  int progress_every = 10;
  std::string export_patches;  // CSV, one row per patch
  std::string save;            // the solution as a scene file
  std::string save_gltf;       // the solution as glTF (COLOR_0, KHR_materials_unlit)
  bool gpu = true;
  int device = -1;
  bool validation = false;
  bool stage_times = false;  // --stage-times: a line of where the time went
  bool view = false;         // --view: the refinement live in a window, then the solution in `vkscan view`
  FrameSettings frame;       // camera, size, background of the displayed image
};

int run_radiosity(const RadiosityOptions& options, const Scene& scene);

}  // namespace vks
