// Animation: keyframed values sampled at a time, tracks that move the
// camera, objects, lights and glTF nodes, and the pose of a whole scene at a
// time. The scene format's `animation` (docs/scene-format.md) and a glTF
// file's animations both become an Animation; pose_scene() applies one.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "frame/camera.h"
#include "frame/frame.h"

namespace vks {

struct Scene;

// How values between two keys are found. cubic: the scene format's
// Catmull-Rom spline (a cubic Hermite whose tangent at a key is the
// difference quotient of its neighbours, one-sided at the ends);
// cubic_spline: glTF's CUBICSPLINE, the same Hermite basis with the file's
// own in- and out-tangents.
enum class Interpolation { step, linear, cubic, cubic_spline };

// One keyframed value: `width` numbers per key (3: a vector, 4: a rotation
// as the quaternion x, y, z, w, 1: a number). Rotations interpolate by slerp
// (linear) or are normalized after the cubic. Before the first key the value
// is the first key's, after the last the last key's.
struct Keyframes {
  Interpolation interpolation = Interpolation::linear;
  int width = 3;
  bool rotation = false;
  std::vector<double> times;   // seconds, strictly increasing
  std::vector<double> values;  // width per key; cubic_spline: in-tangent, value, out-tangent per key
};
std::vector<double> sample(const Keyframes& k, double t);

// What a track moves. Objects and lights are indices into the scene's lists;
// glTF nodes into the file's nodes (NodeRig).
enum class TrackTarget {
  camera_eye,
  camera_target,
  camera_up,
  camera_fovy,
  object_translate,
  object_rotate,
  object_scale,
  light_position,
  light_direction,
  light_intensity,
  node_translation,
  node_rotation,
  node_scale,
};

struct Track {
  TrackTarget target;
  int index = 0;  // the object, light or node (not for the camera)
  Keyframes keys;
};

// Frame k shows the time start + k / fps; the frames A to B - 1 make the
// animation (the scene file's `frames`, else 0 to the last frame whose time
// is within the keys' range).
struct Animation {
  std::string name;
  double start = 0, end = 0;  // seconds: the keys' range (a scene file's starts at 0)
  double fps = 24;
  std::optional<std::array<int, 2>> frames;  // given by the scene file
  std::vector<Track> tracks;
};
std::array<int, 2> frame_range(const Animation& a, double fps);
double frame_time(const Animation& a, double fps, int frame);

// A glTF file's node tree, for its animations: each node's rest transform
// and parent, and what hangs on which node.
struct NodeRig {
  struct Node {
    int parent = -1;
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
    std::optional<glm::mat4> matrix;  // a node given by a matrix (glTF: never animated)
  };
  struct Attached {
    int node;
    size_t index;  // the scene's object, light or named camera
  };
  std::vector<Node> nodes;  // parents before children
  std::vector<Attached> objects, lights, cameras;
  std::vector<Light> local_lights;        // per lights entry: at the node's origin, along its -z
  std::vector<CameraSpec> local_cameras;  // per cameras entry: in the node's space
};

// The scene as it was loaded, which every pose starts from.
struct RestPose {
  std::vector<glm::mat4> models;
  std::vector<Light> lights;
  CameraSpec camera;
  std::vector<CameraSpec> cameras;
};
RestPose rest_pose(const Scene& s);

// The scene at time t of `a`: object tracks apply their translate, rotate,
// scale (in that order outermost: T R S) after the object's own transform,
// light and camera tracks replace what they name, node tracks replace their
// node's rest translation, rotation or scale.
void pose_scene(Scene& s, const RestPose& rest, const Animation& a, double t);

// The unit quaternion of `degrees` about `axis` (x, y, z, w).
glm::dvec4 axis_angle_quaternion(glm::dvec3 axis, double degrees);

}  // namespace vks
