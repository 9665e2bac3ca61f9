// What a vkscan::Scene holds, for the API's own files.
#pragma once
#include "scene/scene.h"
#include "vkscan/vkscan.h"

namespace vkscan {

struct Scene::Impl {
  vks::Scene scene;
  // The box of every object's vertices in world coordinates, kept with each
  // change: a frame needs it for its camera, and computing it transforms
  // every vertex.
  vks::Bounds bounds = vks::world_bounds({});
  void changed() { bounds = vks::world_bounds(scene.meshes); }
};

}  // namespace vkscan
