#include "scene/animation.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/scene.h"

namespace vks {
namespace {

// Spherical linear interpolation of unit quaternions along the shorter arc
// (q and -q are the same rotation); nearly equal ones by the normalized lerp,
// where slerp's 1 / sin(theta) would lose its digits.
void slerp(const double* q0, const double* q1, double s, double* out) {
  double dot = 0;
  for (int i = 0; i < 4; ++i) dot += q0[i] * q1[i];
  const double sign = dot < 0 ? -1.0 : 1.0;
  dot *= sign;
  double a = 1 - s, b = s;
  if (dot < 0.9995) {
    const double theta = std::acos(dot), sin_theta = std::sin(theta);
    a = std::sin((1 - s) * theta) / sin_theta, b = std::sin(s * theta) / sin_theta;
  }
  double len = 0;
  for (int i = 0; i < 4; ++i) out[i] = a * q0[i] + b * sign * q1[i], len += out[i] * out[i];
  for (int i = 0; i < 4; ++i) out[i] /= std::sqrt(len);
}

// The Catmull-Rom tangent (per second) of component c at key i.
double catmull_rom_tangent(const Keyframes& k, size_t i, int c) {
  const size_t n = k.times.size(), w = size_t(k.width);
  const size_t lo = i == 0 ? 0 : i - 1, hi = std::min(i + 1, n - 1);
  if (lo == hi) return 0.0;
  return (k.values[hi * w + c] - k.values[lo * w + c]) / (k.times[hi] - k.times[lo]);
}

glm::vec3 vec3(const std::vector<double>& v) { return glm::vec3(float(v[0]), float(v[1]), float(v[2])); }
glm::quat quat(const std::vector<double>& v) { return glm::quat(float(v[3]), float(v[0]), float(v[1]), float(v[2])); }

// An object's animated translate, rotate and scale.
struct ObjectMotion {
  bool moved = false;
  glm::vec3 translate{0.0f}, scale{1.0f};
  glm::quat rotate{1.0f, 0.0f, 0.0f, 0.0f};
};

glm::mat4 trs(glm::vec3 t, glm::quat r, glm::vec3 s) {
  return glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(r) * glm::scale(glm::mat4(1.0f), s);
}

// Every node's world matrix, parents before children.
std::vector<glm::mat4> node_worlds(const std::vector<NodeRig::Node>& nodes) {
  std::vector<glm::mat4> world(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const NodeRig::Node& n = nodes[i];
    const glm::mat4 local = n.matrix ? *n.matrix : trs(n.translation, n.rotation, n.scale);
    world[i] = n.parent < 0 ? local : world[size_t(n.parent)] * local;
  }
  return world;
}

// What hangs on the nodes, placed by their world matrices as the loader places them.
void place_on_nodes(Scene& s, const std::vector<glm::mat4>& world) {
  const NodeRig& rig = s.rig;
  for (const NodeRig::Attached& a : rig.objects) s.meshes[a.index].model = world[size_t(a.node)];
  for (size_t i = 0; i < rig.lights.size(); ++i) {
    const glm::mat4& w = world[size_t(rig.lights[i].node)];
    Light l = rig.local_lights[i];
    const glm::vec3 p(w * glm::vec4(0, 0, 0, 1)), d = glm::normalize(glm::vec3(w * glm::vec4(0, 0, -1, 0)));
    l.px = p.x, l.py = p.y, l.pz = p.z, l.dx = d.x, l.dy = d.y, l.dz = d.z;
    s.lights[rig.lights[i].index] = l;
  }
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const glm::mat4& w = world[size_t(rig.cameras[i].node)];
    CameraSpec c = rig.local_cameras[i];
    c.eye = glm::vec3(w * glm::vec4(0, 0, 0, 1));
    c.target = *c.eye + glm::normalize(glm::vec3(w * glm::vec4(0, 0, -1, 0)));
    c.up = glm::normalize(glm::vec3(w * glm::vec4(0, 1, 0, 0)));
    s.cameras[rig.cameras[i].index].spec = c;
  }
}

void apply_light_track(Light& l, TrackTarget target, const std::vector<double>& v) {
  if (target == TrackTarget::light_position) l.px = float(v[0]), l.py = float(v[1]), l.pz = float(v[2]);
  if (target == TrackTarget::light_intensity) l.r = float(v[0]), l.g = float(v[1]), l.b = float(v[2]);
  if (target == TrackTarget::light_direction && glm::length(vec3(v)) > 0) {
    // Between two unit keys the lerp is shorter (and between opposite ones 0 halfway: the light keeps its own).
    const glm::vec3 d = glm::normalize(vec3(v));
    l.dx = d.x, l.dy = d.y, l.dz = d.z;
  }
}

}  // namespace

std::vector<double> sample(const Keyframes& k, double t) {
  const size_t n = k.times.size(), w = size_t(k.width);
  const bool spline = k.interpolation == Interpolation::cubic_spline;
  const size_t stride = spline ? 3 * w : w, at = spline ? w : 0;
  auto value = [&](size_t i) { return k.values.data() + i * stride + at; };
  std::vector<double> out(w);
  if (t <= k.times.front() || n == 1) return std::vector<double>(value(0), value(0) + w);
  if (t >= k.times.back()) return std::vector<double>(value(n - 1), value(n - 1) + w);
  const size_t i = size_t(std::upper_bound(k.times.begin(), k.times.end(), t) - k.times.begin()) - 1;
  const double dt = k.times[i + 1] - k.times[i], s = (t - k.times[i]) / dt;
  const double* v0 = value(i);
  const double* v1 = value(i + 1);
  switch (k.interpolation) {
    case Interpolation::step: return std::vector<double>(v0, v0 + w);
    case Interpolation::linear:
      if (k.rotation) {
        slerp(v0, v1, s, out.data());
      } else {
        for (size_t c = 0; c < w; ++c) out[c] = v0[c] + s * (v1[c] - v0[c]);
      }
      return out;
    case Interpolation::cubic:
    case Interpolation::cubic_spline: {
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      double len = 0;
      for (size_t c = 0; c < w; ++c) {
        // Tangents per second, scaled by the interval to the Hermite basis's unit.
        const double m0 = spline ? k.values[i * stride + 2 * w + c] : catmull_rom_tangent(k, i, int(c));
        const double m1 = spline ? k.values[(i + 1) * stride + c] : catmull_rom_tangent(k, i + 1, int(c));
        out[c] = h00 * v0[c] + h10 * dt * m0 + h01 * v1[c] + h11 * dt * m1;
        len += out[c] * out[c];
      }
      if (k.rotation)
        for (double& c : out) c /= std::sqrt(len);
      return out;
    }
  }
  return out;
}

std::array<int, 2> frame_range(const Animation& a, double fps) {
  if (a.frames) return *a.frames;
  // At most 2^24 frames (as a scene file's range), whatever the keys' times.
  const double last = std::floor(std::min((a.end - a.start) * fps + 1e-9, double(1 << 24) - 1));
  return {0, int(last) + 1};
}

double frame_time(const Animation& a, double fps, int frame) { return a.start + double(frame) / fps; }

glm::dvec4 axis_angle_quaternion(glm::dvec3 axis, double degrees) {
  const double half = glm::radians(degrees) * 0.5;
  const glm::dvec3 u = glm::normalize(axis) * std::sin(half);
  return {u.x, u.y, u.z, std::cos(half)};
}

RestPose rest_pose(const Scene& s) {
  RestPose r;
  for (const Mesh& m : s.meshes) r.models.push_back(m.model);
  r.lights = s.lights;
  r.camera = s.camera;
  for (const NamedCamera& c : s.cameras) r.cameras.push_back(c.spec);
  return r;
}

void pose_scene(Scene& s, const RestPose& rest, const Animation& a, double t) {
  for (size_t i = 0; i < rest.models.size() && i < s.meshes.size(); ++i) s.meshes[i].model = rest.models[i];
  for (size_t i = 0; i < rest.lights.size() && i < s.lights.size(); ++i) s.lights[i] = rest.lights[i];
  s.camera = rest.camera;
  for (size_t i = 0; i < rest.cameras.size() && i < s.cameras.size(); ++i) s.cameras[i].spec = rest.cameras[i];
  std::vector<ObjectMotion> objects(s.meshes.size());
  std::vector<NodeRig::Node> nodes = s.rig.nodes;
  for (const Track& track : a.tracks) {
    const std::vector<double> v = sample(track.keys, t);
    const size_t i = size_t(track.index);
    switch (track.target) {
      case TrackTarget::camera_eye: s.camera.eye = vec3(v); break;
      case TrackTarget::camera_target: s.camera.target = vec3(v); break;
      case TrackTarget::camera_up: s.camera.up = vec3(v); break;
      case TrackTarget::camera_fovy: s.camera.fovy = float(v[0]); break;
      case TrackTarget::object_translate: objects[i].translate = vec3(v), objects[i].moved = true; break;
      case TrackTarget::object_rotate: objects[i].rotate = quat(v), objects[i].moved = true; break;
      case TrackTarget::object_scale: objects[i].scale = vec3(v), objects[i].moved = true; break;
      case TrackTarget::light_position:
      case TrackTarget::light_direction:
      case TrackTarget::light_intensity: apply_light_track(s.lights[i], track.target, v); break;
      case TrackTarget::node_translation: nodes[i].translation = vec3(v); break;
      case TrackTarget::node_rotation: nodes[i].rotation = quat(v); break;
      case TrackTarget::node_scale: nodes[i].scale = vec3(v); break;
    }
  }
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].moved)
      s.meshes[i].model = trs(objects[i].translate, objects[i].rotate, objects[i].scale) * s.meshes[i].model;
  if (!nodes.empty()) place_on_nodes(s, node_worlds(nodes));
}

}  // namespace vks
