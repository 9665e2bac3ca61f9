// A glTF file's animations as vkscan animations: each channel a track of its
// node's translation, rotation or scale, its sampler's keys as the file has
// them (LINEAR, STEP, CUBICSPLINE). Morph-target weights are not played.
#include "scene/gltf_animation.h"

#include <algorithm>
#include <cstdio>

namespace vks {
namespace {

Keyframes read_sampler(const GltfAccessors& r, const tinygltf::AnimationSampler& s, int width, const std::string& at) {
  Keyframes k;
  k.width = width;
  k.rotation = width == 4;
  if (s.interpolation == "LINEAR")
    k.interpolation = Interpolation::linear;
  else if (s.interpolation == "STEP")
    k.interpolation = Interpolation::step;
  else if (s.interpolation == "CUBICSPLINE")
    k.interpolation = Interpolation::cubic_spline;
  else
    r.fail(at + "/interpolation", "unknown interpolation '" + s.interpolation + "'");
  const std::vector<float> times = r.floats(s.input, 1, at + "/input");
  if (times.empty()) r.fail(at + "/input", "a sampler needs at least one key");
  for (size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1]))
      r.fail(at + "/input", "key " + std::to_string(i) + " at " + std::to_string(times[i]) +
                                " s is not after the key before: keys go in time order");
  k.times.assign(times.begin(), times.end());
  const std::vector<float> values = r.floats(s.output, width, at + "/output");
  const size_t per_key = size_t(width) * (k.interpolation == Interpolation::cubic_spline ? 3 : 1);
  if (values.size() != per_key * times.size())
    r.fail(at + "/output", std::to_string(values.size() / size_t(width)) + " values for " +
                               std::to_string(times.size()) + " keys (" +
                               (k.interpolation == Interpolation::cubic_spline ? "three" : "one") + " per key)");
  k.values.assign(values.begin(), values.end());
  if (k.rotation && k.interpolation != Interpolation::cubic_spline)
    for (size_t i = 0; i < times.size(); ++i) {
      const double* q = k.values.data() + 4 * i;
      if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 1e-12))
        r.fail(at + "/output", "key " + std::to_string(i) + ": a quaternion of length 0 is no rotation");
    }
  return k;
}

}  // namespace

std::vector<Animation> gltf_animations(const GltfAccessors& r, const std::vector<int>& rig_node) {
  std::vector<Animation> out;
  for (size_t a = 0; a < r.m.animations.size(); ++a) {
    const tinygltf::Animation& g = r.m.animations[a];
    const std::string at = "/animations/" + std::to_string(a);
    Animation anim;
    anim.name = g.name.empty() ? std::to_string(a) : g.name;
    anim.start = 1e300, anim.end = -1e300;
    for (size_t c = 0; c < g.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = g.channels[c];
      const std::string cat = at + "/channels/" + std::to_string(c);
      if (ch.sampler < 0 || size_t(ch.sampler) >= g.samplers.size()) r.fail(cat + "/sampler", "no such sampler");
      if (ch.target_node < 0 || size_t(ch.target_node) >= r.m.nodes.size())
        r.fail(cat + "/target/node", "no such node");
      Track t;
      int width = 3;
      if (ch.target_path == "translation")
        t.target = TrackTarget::node_translation;
      else if (ch.target_path == "rotation")
        t.target = TrackTarget::node_rotation, width = 4;
      else if (ch.target_path == "scale")
        t.target = TrackTarget::node_scale;
      else if (ch.target_path == "weights")
        continue;  // morph targets: vkscan draws the base mesh
      else
        r.fail(cat + "/target/path", "unknown path '" + ch.target_path + "'");
      if (r.m.nodes[size_t(ch.target_node)].matrix.size() == 16)
        r.fail(cat + "/target/node", "an animated node must not be given by a matrix");
      const std::string sat = at + "/samplers/" + std::to_string(ch.sampler);
      t.keys = read_sampler(r, g.samplers[size_t(ch.sampler)], width, sat);
      anim.start = std::min(anim.start, t.keys.times.front());
      anim.end = std::max(anim.end, t.keys.times.back());
      t.index = rig_node[size_t(ch.target_node)];
      if (t.index >= 0) anim.tracks.push_back(std::move(t));  // a node outside the scene moves nothing seen
    }
    if (anim.start > anim.end) anim.start = anim.end = 0;  // no channel vkscan plays
    out.push_back(std::move(anim));
  }
  return out;
}

}  // namespace vks
