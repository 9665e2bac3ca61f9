// The scene format's `animation` (docs/scene-format.md): a frame range, the
// frames per second and keyframed tracks of the camera, objects and lights.
#include <cmath>
#include <string>

#include "scene/json_reader.h"

namespace vks {
namespace {

inline constexpr Named<Interpolation> kInterpolationNames[] = {
    {"linear", Interpolation::linear}, {"step", Interpolation::step}, {"cubic", Interpolation::cubic}};
inline constexpr Named<TrackTarget> kCameraTracks[] = {{"eye", TrackTarget::camera_eye},
                                                       {"target", TrackTarget::camera_target},
                                                       {"up", TrackTarget::camera_up},
                                                       {"fovy", TrackTarget::camera_fovy}};
inline constexpr Named<TrackTarget> kObjectTracks[] = {{"translate", TrackTarget::object_translate},
                                                       {"rotate", TrackTarget::object_rotate},
                                                       {"scale", TrackTarget::object_scale}};
inline constexpr Named<TrackTarget> kLightTracks[] = {{"position", TrackTarget::light_position},
                                                      {"direction", TrackTarget::light_direction},
                                                      {"intensity", TrackTarget::light_intensity}};

// A rotation key: {"axis": [x, y, z], "degrees": d} or a quaternion [x, y, z, w].
glm::dvec4 read_rotation(Obj& key) {
  const json& v = key.at("value");
  const std::string where = key.sub("value");
  if (v.is_array()) {
    const std::vector<double> q = key.numbers(v, where, 4);
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(len > 1e-12)) key.fail(where, "a quaternion of length 0 is no rotation");
    return glm::dvec4(q[0], q[1], q[2], q[3]) / len;
  }
  Obj r(v, where, key.file, "rotate");
  const glm::vec3 axis = r.direction("axis");
  const double degrees = r.number("degrees");
  r.done();
  return axis_angle_quaternion(glm::dvec3(axis), degrees);
}

// A key's value as `width` numbers for the track's target.
void read_value(Obj& key, TrackTarget target, Keyframes& k) {
  const std::string where = key.sub("value");
  switch (target) {
    case TrackTarget::object_rotate: {
      glm::dvec4 q = read_rotation(key);
      // Each key on the side of the one before, so that the cubic takes the short way too.
      const size_t n = k.values.size();
      if (n >= 4 && q.x * k.values[n - 4] + q.y * k.values[n - 3] + q.z * k.values[n - 2] + q.w * k.values[n - 1] < 0)
        q = -q;
      k.values.insert(k.values.end(), {q.x, q.y, q.z, q.w});
      return;
    }
    case TrackTarget::camera_fovy: {
      const double fovy = key.number("value");
      if (!(fovy > 0 && fovy < 180)) key.fail(where, "fovy must lie in (0, 180) degrees");
      k.values.push_back(fovy);
      return;
    }
    case TrackTarget::object_scale: {
      const glm::vec3 s = key.at("value").is_number() ? glm::vec3(float(key.number("value"))) : key.vec3("value");
      if (s.x == 0 || s.y == 0 || s.z == 0) key.fail(where, "a scale of 0 flattens the object");
      k.values.insert(k.values.end(), {s.x, s.y, s.z});
      return;
    }
    case TrackTarget::light_intensity: {
      const glm::vec3 c = key.color("value", {});
      k.values.insert(k.values.end(), {c.x, c.y, c.z});
      return;
    }
    default: {
      const glm::vec3 v = target == TrackTarget::light_direction || target == TrackTarget::camera_up
                              ? key.direction("value")
                              : key.vec3("value");
      k.values.insert(k.values.end(), {v.x, v.y, v.z});
    }
  }
}

Keyframes read_keys(Obj& track, TrackTarget target) {
  Keyframes k;
  if (track.has("interpolation")) k.interpolation = track.choice("interpolation", kInterpolationNames);
  k.rotation = target == TrackTarget::object_rotate;
  k.width = k.rotation ? 4 : target == TrackTarget::camera_fovy ? 1 : 3;
  const json& keys = track.at("keys");
  if (!keys.is_array() || keys.empty()) track.fail(track.sub("keys"), "expected a list of keys");
  for (size_t i = 0; i < keys.size(); ++i) {
    Obj key(keys[i], track.sub("keys") + "/" + std::to_string(i), track.file, "key");
    const double t = key.number("time");
    if (!k.times.empty() && !(t > k.times.back()))
      key.fail(key.sub("time"), "key " + std::to_string(i) + " at " + std::to_string(t) + " s is not after key " +
                                    std::to_string(i - 1) + " at " + std::to_string(k.times.back()) +
                                    " s: keys go in time order");
    k.times.push_back(t);
    read_value(key, target, k);
    key.done();
  }
  return k;
}

// The object a track names: its index, or the `name` an object was given.
int object_index(Obj& track, const Scene& s) {
  const json& v = track.at("object");
  const std::string where = track.sub("object");
  if (v.is_string()) {
    for (size_t i = 0; i < s.meshes.size(); ++i)
      if (s.meshes[i].name == v.get<std::string>()) return int(i);
    track.fail(where, "no object is named '" + v.get<std::string>() + "'");
  }
  const int i = track.integer(v, where, 0);
  if (size_t(i) >= s.meshes.size())
    track.fail(where, "no object " + std::to_string(i) + " (the scene has " + std::to_string(s.meshes.size()) + ")");
  return i;
}

Track read_track(Obj o, const Scene& s) {
  const int kinds = int(o.has("camera")) + int(o.has("object")) + int(o.has("light"));
  if (kinds != 1) o.fail(o.path, "a track moves exactly one of camera, object, light");
  Track t;
  if (o.has("camera")) {
    t.target = o.choice("camera", kCameraTracks);
  } else if (o.has("object")) {
    t.index = object_index(o, s);
    t.target = o.choice("property", kObjectTracks);
  } else {
    t.index = o.integer(o.at("light"), o.sub("light"), 0);
    if (size_t(t.index) >= s.lights.size())
      o.fail(o.sub("light"),
             "no light " + std::to_string(t.index) + " (the scene has " + std::to_string(s.lights.size()) + ")");
    t.target = o.choice("property", kLightTracks);
    const uint type = s.lights[size_t(t.index)].type;
    const bool placed = type == LIGHT_POINT || type == LIGHT_SPOT,
               aimed = type == LIGHT_DIRECTIONAL || type == LIGHT_SPOT;
    if ((t.target == TrackTarget::light_position && !placed) || (t.target == TrackTarget::light_direction && !aimed))
      o.fail(o.sub("property"), "this light has no " + std::string(name_of(kLightTracks, t.target)));
  }
  t.keys = read_keys(o, t.target);
  o.done();
  return t;
}

}  // namespace

Animation read_animation(Obj o, const Scene& s) {
  Animation a;
  a.name = o.has("name") ? o.string("name") : "animation";
  a.fps = o.number("fps", 24, 0, 1000, true);
  const json& tracks = o.at("tracks");
  if (!tracks.is_array() || tracks.empty()) o.fail(o.sub("tracks"), "expected a list of tracks");
  for (size_t i = 0; i < tracks.size(); ++i) {
    a.tracks.push_back(read_track(Obj(tracks[i], o.sub("tracks") + "/" + std::to_string(i), o.file, "track"), s));
    a.end = std::max(a.end, a.tracks.back().keys.times.back());
  }
  if (o.has("frames")) {
    const json& f = o.at("frames");
    if (!f.is_array() || f.size() != 2) o.fail(o.sub("frames"), "expected [A, B]: frames A to B - 1");
    const int first = o.integer(f[0], o.sub("frames") + "/0", 0), end = o.integer(f[1], o.sub("frames") + "/1", 1);
    if (first >= end) o.fail(o.sub("frames"), "expected [A, B] with A < B (frames A to B - 1)");
    a.frames = std::array<int, 2>{first, end};
  }
  o.done();
  return a;
}

}  // namespace vks
