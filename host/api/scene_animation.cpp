// The library API's animations (include/vkscan/vkscan.h): a Scene's file
// brings them (the scene format's `animation`, a glTF file's), pose() moves
// the scene to a time of one (scene/animation.h).
#include <cmath>

#include "api/scene_impl.h"

namespace vkscan {
namespace {

const vks::Animation& animation(const vks::Scene& s, int index) {
  if (index < 0 || size_t(index) >= s.animations.size())
    throw std::invalid_argument("animation: no animation " + std::to_string(index) + " (the scene has " +
                                std::to_string(s.animations.size()) + ")");
  return s.animations[size_t(index)];
}

double fps_of(const vks::Animation& a, double fps) {
  if (!(fps >= 0) || !std::isfinite(fps)) throw std::invalid_argument("fps: must be a positive number");
  return fps > 0 ? fps : a.fps;
}

}  // namespace

Mat4 Scene::transform(int index) const {
  if (index < 0 || index >= object_count())
    throw std::invalid_argument("transform: no object " + std::to_string(index) + " (the scene has " +
                                std::to_string(object_count()) + ")");
  const glm::mat4& m = impl_->scene.meshes[size_t(index)].model;
  Mat4 out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[size_t(4 * r + c)] = m[c][r];
  return out;
}

std::vector<Scene::Animation> Scene::animations() const {
  std::vector<Animation> out;
  for (const vks::Animation& a : impl_->scene.animations) {
    const std::array<int, 2> range = vks::frame_range(a, a.fps);
    out.push_back({a.name, a.start, a.end, a.fps, range[0], range[1]});
  }
  return out;
}

int Scene::find_animation(const std::string& name, const std::string& flag) const {
  const std::vector<vks::Animation>& all = impl_->scene.animations;
  std::string list;
  for (size_t i = 0; i < all.size(); ++i) {
    if (all[i].name == name || std::to_string(i) == name) return int(i);
    list += std::string(i ? ", " : "") + std::to_string(i) + " '" + all[i].name + "'";
  }
  throw std::invalid_argument(flag + " " + name + ": " +
                              (all.empty() ? "the scene has no animation" : "the scene's animations are " + list));
}

std::array<int, 2> Scene::frame_range(int index, double fps) const {
  const vks::Animation& a = animation(impl_->scene, index);
  return vks::frame_range(a, fps_of(a, fps));
}

double Scene::frame_time(int index, int frame, double fps) const {
  const vks::Animation& a = animation(impl_->scene, index);
  return vks::frame_time(a, fps_of(a, fps), frame);
}

void Scene::pose(int index, double seconds) {
  if (!std::isfinite(seconds)) throw std::invalid_argument("seconds: must be finite");
  const vks::Animation& a = animation(impl_->scene, index);
  if (!impl_->rest) {
    impl_->rest = vks::rest_pose(impl_->scene);
    impl_->scene.framing = impl_->bounds;
  }
  vks::pose_scene(impl_->scene, *impl_->rest, a, seconds);
  impl_->loaded();
}

}  // namespace vkscan
