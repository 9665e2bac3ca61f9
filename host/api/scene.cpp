// The library API's scenes and cameras (include/vkscan/vkscan.h): a Scene is
// a vks::Scene; a Camera is resolved into the frame's vks::Camera when a frame
// is rendered (host/api/renderer.cpp).
#include "api/scene_impl.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "frame/frame.h"

namespace vkscan {

namespace {

void check_finite(const std::string& what, std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) throw std::invalid_argument(what + ": must be finite");
}

glm::mat4 to_glm(const Mat4& m, const std::string& what) {
  glm::mat4 g;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(m[4 * r + c])) throw std::invalid_argument(what + ": must be finite");
      g[c][r] = float(m[4 * r + c]);  // glm is column-major
    }
  if (g[0][3] != 0 || g[1][3] != 0 || g[2][3] != 0 || g[3][3] != 1)
    throw std::invalid_argument(what + ": the last row must be (0, 0, 0, 1)");
  return g;
}

vks::Mesh& object(vks::Scene& s, int index, const std::string& what) {
  if (index < 0 || size_t(index) >= s.meshes.size())
    throw std::invalid_argument(what + ": no object " + std::to_string(index) + " (the scene has " +
                                std::to_string(s.meshes.size()) + ")");
  return s.meshes[size_t(index)];
}

// A material or light given as an argument: its errors are the argument's.
template <class Fn>
auto as_argument(Fn fn) {
  try {
    return fn();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

}  // namespace

Scene::Scene() : impl_(std::make_unique<Impl>()) { impl_->scene.headlight = true; }
Scene::~Scene() = default;
Scene::Scene(const Scene& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Scene& Scene::operator=(const Scene& o) {
  if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

Scene Scene::load(const std::string& path) {
  Scene s;
  try {
    s.impl_->scene = vks::load_scene(path);
    s.impl_->geometry = Impl::next_geometry();
    s.impl_->loaded();
  } catch (const std::exception& e) {
    // The loader's own message, as the CLI prints it, but as a missing file.
    if (!std::filesystem::exists(path)) throw FileNotFound(e.what());
    throw;
  }
  return s;
}

int Scene::add_mesh(const MeshArrays& a, const std::string& material_json, const Mat4* transform) {
  if (a.vertex_count == 0 || !a.positions) throw std::invalid_argument("vertices: no vertices");
  vks::Mesh m;
  m.name = "object " + std::to_string(impl_->scene.meshes.size());
  for (size_t i = 0; i < a.vertex_count; ++i) {
    const float* p = a.positions + 3 * i;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw std::invalid_argument("vertices: row " + std::to_string(i) + " is not finite");
    m.positions.push_back({p[0], p[1], p[2]});
  }
  for (size_t i = 0; i < a.face_count; ++i) {
    const uint32_t* f = a.faces + 3 * i;
    for (int k = 0; k < 3; ++k)
      if (f[k] >= a.vertex_count)
        throw std::invalid_argument("faces: row " + std::to_string(i) + " names vertex " + std::to_string(f[k]) +
                                    " of " + std::to_string(a.vertex_count));
    m.triangles.push_back({f[0], f[1], f[2]});
  }
  if (m.triangles.empty())  // a point cloud
    for (uint32_t i = 0; i < uint32_t(a.vertex_count); ++i) m.points.push_back(i);
  if (a.colors)
    for (size_t i = 0; i < a.vertex_count; ++i) {
      const glm::vec3 c(a.colors[3 * i], a.colors[3 * i + 1], a.colors[3 * i + 2]);
      if (!(c.x >= 0 && c.y >= 0 && c.z >= 0) || !std::isfinite(c.x + c.y + c.z))
        throw std::invalid_argument("colors: row " + std::to_string(i) + " is not three finite numbers >= 0");
      m.vertex_od.push_back(c);
    }
  if (a.normals) {
    for (size_t i = 0; i < a.vertex_count; ++i) {
      const glm::vec3 n(a.normals[3 * i], a.normals[3 * i + 1], a.normals[3 * i + 2]);
      if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) || glm::length(n) == 0.0f)
        throw std::invalid_argument("normals: row " + std::to_string(i) + " is not a finite, non-zero vector");
      m.normals.push_back(glm::normalize(n));
    }
  } else if (!m.triangles.empty()) {
    vks::compute_normals(m, 40.0f);  // as an OBJ file without normals gets them
  }
  if (a.uvs)
    for (size_t i = 0; i < m.positions.size(); ++i) m.uvs.push_back({a.uvs[2 * i], a.uvs[2 * i + 1]});
  if (!material_json.empty()) {
    impl_->scene.materials.push_back(
        as_argument([&] { return vks::material_from_json(material_json, "material", impl_->scene); }));
    m.material = uint32_t(impl_->scene.materials.size() - 1);
  }
  if (transform) m.model = to_glm(*transform, "transform");
  impl_->scene.meshes.push_back(std::move(m));
  impl_->geometry = Impl::next_geometry();
  impl_->moved(impl_->scene.meshes.size() - 1);
  return int(impl_->scene.meshes.size() - 1);
}

void Scene::set_transform(int index, const Mat4& transform) {
  object(impl_->scene, index, "set_transform").model = to_glm(transform, "transform");
  impl_->moved(size_t(index));
}

void Scene::remove(int index) {
  vks::Mesh& m = object(impl_->scene, index, "remove");
  m.triangles.clear(), m.tri_faces.clear(), m.tri_materials.clear(), m.lines.clear(), m.line_materials.clear();
  m.points.clear();
  m.face_count = 0;  // its vertices stay, and with them the scene's box
  impl_->geometry = Impl::next_geometry();
}

void Scene::add_light(const std::string& light_json) {
  impl_->scene.lights.push_back(as_argument([&] { return vks::light_from_json(light_json, "light"); }));
  impl_->scene.headlight = false;
}

int Scene::object_count() const { return int(impl_->scene.meshes.size()); }

std::array<int, 2> Scene::image_size() const { return {impl_->scene.width, impl_->scene.height}; }

std::vector<std::string> Scene::warnings() const { return vks::material_warnings(impl_->scene.materials); }

std::array<Vec3, 2> Scene::bounds() const {
  const vks::Bounds& b = impl_->bounds;
  return {Vec3{b.lo.x, b.lo.y, b.lo.z}, Vec3{b.hi.x, b.hi.y, b.hi.z}};
}

Camera Camera::look_at(Vec3 eye, Vec3 target, Vec3 up, double fovy, double near, double far) {
  check_finite("eye", {eye[0], eye[1], eye[2]});
  check_finite("target", {target[0], target[1], target[2]});
  check_finite("up", {up[0], up[1], up[2]});
  if (!(fovy > 0 && fovy < 180)) throw std::invalid_argument("fovy: must lie in (0, 180) degrees");
  Camera c;
  c.eye = eye, c.target = target, c.up = up, c.fovy = fovy, c.near = near, c.far = far;
  return c;
}

Camera Camera::scene_default(const std::string& name, const Parts& parts) {
  auto vec = [](const std::optional<Vec3>& v, const char* what) {
    if (v) check_finite(what, {(*v)[0], (*v)[1], (*v)[2]});
  };
  vec(parts.eye, "eye"), vec(parts.target, "target"), vec(parts.up, "up");
  for (auto [v, what] : {std::pair{parts.fovy, "fovy"}, {parts.near, "near"}, {parts.far, "far"}})
    if (v) check_finite(what, {*v});
  if (parts.window) check_finite("window", {(*parts.window)[0], (*parts.window)[1]});
  Camera c;
  c.from_scene = true;
  c.scene_camera = name;
  c.parts = parts;
  return c;
}

Camera Camera::from_intrinsics(double fx, double fy, double cx, double cy, const Mat4& pose, double near, double far,
                               Convention convention) {
  check_finite("fx, fy, cx, cy", {fx, fy, cx, cy});
  if (!(fx > 0) || !(fy > 0)) throw std::invalid_argument("fx, fy: must be positive");
  if (!(near > 0)) throw std::invalid_argument("near: must be > 0");
  if (!(far > near)) throw std::invalid_argument("far: must be greater than near");
  const glm::mat4 p = to_glm(pose, "pose");
  const glm::vec3 x(p[0]), y(p[1]), z(p[2]);
  const float tol = 1e-4f;
  if (std::abs(glm::length(x) - 1) > tol || std::abs(glm::length(y) - 1) > tol || std::abs(glm::length(z) - 1) > tol ||
      std::abs(glm::dot(x, y)) > tol || std::abs(glm::dot(y, z)) > tol || std::abs(glm::dot(x, z)) > tol ||
      glm::dot(glm::cross(x, y), z) < 0)
    throw std::invalid_argument("pose: its rotation must be orthonormal and right-handed");
  const bool cv = convention == Convention::opencv;
  const glm::vec3 forward = cv ? z : -z, camera_up = cv ? -y : y, eye(p[3]);
  Camera c;
  c.intrinsic = true;
  c.eye = {eye.x, eye.y, eye.z};
  c.target = {eye.x + forward.x, eye.y + forward.y, eye.z + forward.z};
  c.up = {camera_up.x, camera_up.y, camera_up.z};
  c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy, c.near = near, c.far = far;
  return c;
}

Aov aov_named(const std::string& name) {
  static const std::pair<const char*, Aov> names[] = {{"color", kColor},   {"linear", kLinear}, {"depth", kDepth},
                                                      {"z", kZ},           {"ids", kIds},       {"object", kObject},
                                                      {"normal", kNormal}, {"albedo", kAlbedo}, {"motion", kMotion}};
  for (auto& [n, a] : names)
    if (name == n) return a;
  throw std::invalid_argument("aovs: unknown AOV '" + name +
                              "' (color, linear, depth, z, ids, object, normal, albedo, motion)");
}

}  // namespace vkscan
