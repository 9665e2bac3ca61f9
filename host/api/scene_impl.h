// What a vkscan::Scene holds, for the API's own files.
#pragma once
#include <atomic>
#include <optional>

#include "frame/camera.h"
#include "scene/scene.h"
#include "vkscan/vkscan.h"

namespace vkscan {

struct Scene::Impl {
  vks::Scene scene;
  // The box of every object's vertices in world coordinates, kept with each
  // change: a frame needs it for its camera, and computing it transforms
  // every vertex. Kept per object too, so that moving one object transforms
  // only its own vertices.
  vks::Bounds bounds;
  std::vector<vks::Bounds> object_bounds;
  // The scene as first posed by an animation, which each pose starts from.
  std::optional<vks::RestPose> rest;
  // Which geometry the objects hold: a new number whenever an object comes
  // or goes (transforms aside), so that a renderer knows its shadow maps hold.
  uint64_t geometry = next_geometry();
  static uint64_t next_geometry() {
    static std::atomic<uint64_t> counter{0};
    return ++counter;
  }
  void loaded() {
    object_bounds.clear();
    for (const vks::Mesh& m : scene.meshes) object_bounds.push_back(vks::world_bounds(m));
    join();
  }
  void moved(size_t object) {
    object_bounds.resize(scene.meshes.size());
    object_bounds[object] = vks::world_bounds(scene.meshes[object]);
    join();
  }
  void join() {
    bounds = vks::Bounds{};
    for (const vks::Bounds& b : object_bounds) bounds.add(b);
  }
};

}  // namespace vkscan
