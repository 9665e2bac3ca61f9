// The Python module's native part (vkscan._vkscan): the C++ API with NumPy
// arrays in and out. python/vkscan/__init__.py wraps it (dicts for
// materials and lights, tuples of AOV names).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <malloc.h>

#include <memory>
#include <string>
#include <vector>

#include "util/image_io.h"
#include "vkscan/vkscan.h"

namespace py = pybind11;

namespace {

// A vector's memory handed to NumPy without a copy: the array owns it.
template <class T, class Alloc>
py::array_t<T> owned(std::vector<T, Alloc>&& v, std::vector<py::ssize_t> shape) {
  using Vector = std::vector<T, Alloc>;
  auto* held = new Vector(std::move(v));
  py::capsule free_when_done(held, [](void* p) { delete static_cast<Vector*>(p); });
  return py::array_t<T>(shape, held->data(), free_when_done);
}

// The RGBA8 image as (H, W, 3) uint8 without a copy: a view that skips each
// pixel's fourth byte, keeping the renderer's buffer alive (it goes back to
// the renderer when NumPy frees the array).
py::array rgb_view(const vkscan::Pixels<uint32_t>& rgba, py::ssize_t h, py::ssize_t w) {
  auto* held = new std::shared_ptr<const uint32_t>(rgba.shared());
  py::capsule free_when_done(held, [](void* p) { delete static_cast<std::shared_ptr<const uint32_t>*>(p); });
  const auto* bytes = reinterpret_cast<const uint8_t*>(rgba.data());
  return py::array_t<uint8_t>({h, w, py::ssize_t(3)}, {4 * w, py::ssize_t(4), py::ssize_t(1)}, bytes, free_when_done);
}

// `a` as a C-contiguous (rows, cols) array of T, refused with `name` unless it
// has that shape and a kind of number NumPy can convert exactly enough.
template <class T>
py::array_t<T, py::array::c_style> rows_of(const py::object& a, const char* name, py::ssize_t cols, const char* kinds) {
  py::array arr = py::array::ensure(a);
  if (!arr) throw py::value_error(std::string(name) + ": expected an array");
  const char kind = arr.dtype().kind();
  if (std::string(kinds).find(kind) == std::string::npos)
    throw py::value_error(std::string(name) + ": expected " + (std::string(kinds) == "iu" ? "integers" : "numbers") +
                          ", got dtype " + std::string(py::str(arr.dtype())));
  if (arr.ndim() != 2 || arr.shape(1) != cols)
    throw py::value_error(std::string(name) + ": expected shape (N, " + std::to_string(cols) + ")");
  if (std::string(kinds) == "iu" && arr.size() > 0) {
    py::object low = arr.attr("min")();
    if (low.cast<long long>() < 0) throw py::value_error(std::string(name) + ": negative index");
  }
  return py::array_t<T, py::array::c_style>::ensure(arr);
}

vkscan::Mat4 mat4_of(const py::object& m, const char* name) {
  auto a = rows_of<double>(m, name, 4, "fiu");
  if (a.shape(0) != 4) throw py::value_error(std::string(name) + ": expected shape (4, 4)");
  vkscan::Mat4 out;
  for (int i = 0; i < 16; ++i) out[i] = a.data()[i];
  return out;
}

vkscan::Vec3 vec3_of(const py::object& v, const char* name) {
  std::vector<double> d;
  try {
    d = v.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(name) + ": expected three numbers");
  }
  if (d.size() != 3) throw py::value_error(std::string(name) + ": expected three numbers");
  return {d[0], d[1], d[2]};
}

int add_mesh(vkscan::Scene& s, const py::object& vertices, const py::object& faces, const py::object& normals,
             const py::object& uvs, const py::object& colors, const std::string& material,
             const py::object& transform) {
  auto v = rows_of<float>(vertices, "vertices", 3, "fiu");
  vkscan::MeshArrays m;
  m.positions = v.data(), m.vertex_count = size_t(v.shape(0));
  py::array_t<uint32_t, py::array::c_style> f;
  if (!faces.is_none()) {  // none: a point cloud
    f = rows_of<uint32_t>(faces, "faces", 3, "iu");
    m.faces = f.data(), m.face_count = size_t(f.shape(0));
  }
  py::array_t<float, py::array::c_style> n, t, c;
  if (!normals.is_none()) {
    n = rows_of<float>(normals, "normals", 3, "fiu");
    if (n.shape(0) != v.shape(0)) throw py::value_error("normals: expected one per vertex");
    m.normals = n.data();
  }
  if (!uvs.is_none()) {
    t = rows_of<float>(uvs, "uvs", 2, "fiu");
    if (t.shape(0) != v.shape(0)) throw py::value_error("uvs: expected one per vertex");
    m.uvs = t.data();
  }
  if (!colors.is_none()) {
    c = rows_of<float>(colors, "colors", 3, "fiu");
    if (c.shape(0) != v.shape(0)) throw py::value_error("colors: expected one per vertex");
    m.colors = c.data();
  }
  vkscan::Mat4 model;
  if (!transform.is_none()) model = mat4_of(transform, "transform");
  return s.add_mesh(m, material, transform.is_none() ? nullptr : &model);
}

// render()'s keyword settings: None leaves the scene's.
vkscan::Settings settings_of(const py::dict& kw) {
  vkscan::Settings s;
  auto text = [&](const char* key, std::optional<std::string>& to) {
    if (kw.contains(key) && !kw[key].is_none()) {
      if (!py::isinstance<py::str>(kw[key])) throw py::value_error(std::string(key) + ": expected a name");
      to = kw[key].cast<std::string>();
    }
  };
  text("shading", s.shading), text("cull", s.cull), text("wireframe", s.wireframe), text("tonemap", s.tonemap);
  text("texture_filter", s.texture_filter), text("point_shape", s.point_shape);
  auto given = [&](const char* key) { return kw.contains(key) && !kw[key].is_none(); };
  try {
    if (given("exposure")) s.exposure = kw["exposure"].cast<double>();
    if (given("shadows")) s.shadows = kw["shadows"].cast<bool>();
    if (given("line_width")) s.line_width = kw["line_width"].cast<int>();
    if (given("point_size")) s.point_size = kw["point_size"].cast<int>();
  } catch (const py::cast_error&) {
    throw py::value_error("exposure, shadows, line_width, point_size: expected a number, a bool and integers");
  }
  if (given("line_color")) s.line_color = vec3_of(kw["line_color"], "line_color");
  return s;
}

py::dict render(vkscan::Renderer& r, const vkscan::Scene& s, const vkscan::Camera& c,
                const std::vector<std::string>& names, const py::dict& settings, const py::object& previous_camera,
                const py::object& previous_transforms) {
  unsigned aovs = 0;
  for (const std::string& n : names) aovs |= n == "shadow" ? unsigned(vkscan::kShadow) : vkscan::aov_named(n);
  if (aovs == 0) throw py::value_error("aovs: name at least one");
  const vkscan::Settings frame_settings = settings_of(settings);
  std::optional<vkscan::Previous> previous;
  if (!previous_camera.is_none() || !previous_transforms.is_none()) {
    previous.emplace();
    previous->camera = c;
    if (!previous_camera.is_none()) {
      if (!py::isinstance<vkscan::Camera>(previous_camera))
        throw py::value_error("previous_camera: expected a vkscan.Camera");
      previous->camera = previous_camera.cast<vkscan::Camera>();
    }
    if (!previous_transforms.is_none())
      for (const py::handle& t : previous_transforms)
        previous->transforms.push_back(mat4_of(py::reinterpret_borrow<py::object>(t), "previous_transforms"));
  }
  vkscan::Images im;
  {
    py::gil_scoped_release free_python;
    im = r.render(s, c, aovs, frame_settings, previous ? &*previous : nullptr);
  }
  const py::ssize_t h = im.height, w = im.width;
  py::dict out;
  for (const std::string& n : names) {
    if (out.contains(n)) continue;
    if (n == "color") out[n.c_str()] = rgb_view(im.color, h, w);
    if (n == "linear") out[n.c_str()] = owned(std::move(im.linear), {h, w, 3});
    if (n == "normal") out[n.c_str()] = owned(std::move(im.normal), {h, w, 3});
    if (n == "albedo") out[n.c_str()] = owned(std::move(im.albedo), {h, w, 3});
    if (n == "depth") out[n.c_str()] = owned(std::move(im.depth), {h, w});
    if (n == "z") out[n.c_str()] = owned(std::move(im.z), {h, w});
    if (n == "ids") out[n.c_str()] = owned(std::move(im.ids), {h, w});
    if (n == "object") out[n.c_str()] = owned(std::move(im.object), {h, w});
    if (n == "motion") out[n.c_str()] = owned(std::move(im.motion), {h, w, 2});
    if (n == "shadow") {  // one array per light, None for a light without shadows
      py::list maps;
      for (vkscan::ShadowMaps& m : im.shadow_maps)
        maps.append(m.depth.empty() ? py::object(py::none()) : owned(std::move(m.depth), {m.height, m.width}));
      out["shadow"] = maps;
    }
  }
  return out;
}

// vkscan.encode_png: an (H, W, 3) uint8 array, any strides (the color AOV is
// a view of the renderer's RGBA buffer), to the PNG `vkscan render` writes.
py::bytes encode_png(const py::object& rgb) {
  if (!py::isinstance<py::array_t<uint8_t>>(rgb))
    throw py::value_error("rgb: expected a uint8 array of shape (H, W, 3)");
  const auto a = py::reinterpret_borrow<py::array>(rgb);
  if (a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) < 1 || a.shape(1) < 1)
    throw py::value_error("rgb: expected a uint8 array of shape (H, W, 3), H and W at least 1");
  py::array pixels = a.strides(2) == 1 ? a : py::array(py::array_t<uint8_t, py::array::c_style>::ensure(a));
  const auto* data = static_cast<const uint8_t*>(pixels.data());
  std::vector<unsigned char> png;
  {
    py::gil_scoped_release free_python;
    png = vkscan::encode_png(int(pixels.shape(1)), int(pixels.shape(0)), data, pixels.strides(1), pixels.strides(0));
  }
  return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
}

// vkscan.batch's .npz entries: (CRC-32, raw DEFLATE at the PNG writer's
// level) of a buffer, by libdeflate, several times as fast as zlib.
py::tuple deflate_raw(const py::object& data) {
  Py_buffer view;
  if (PyObject_GetBuffer(data.ptr(), &view, PyBUF_SIMPLE) != 0) {
    PyErr_Clear();
    throw py::value_error("data: expected a contiguous bytes-like object");
  }
  std::unique_ptr<Py_buffer, void (*)(Py_buffer*)> release(&view, PyBuffer_Release);
  std::vector<unsigned char> out;
  uint32_t crc = 0;
  {
    py::gil_scoped_release free_python;
    out = vks::deflate_raw(view.buf, size_t(view.len), crc);
  }
  return py::make_tuple(crc, py::bytes(reinterpret_cast<const char*>(out.data()), out.size()));
}

}  // namespace

PYBIND11_MODULE(_vkscan, m) {
  m.doc() = "vkscan's renderer: scenes, cameras and AOVs as NumPy arrays";
  // As vkscan's main() does: a frame allocates and frees the same large
  // buffers (read-backs, AOV arrays) every time; glibc would map each afresh
  // and the page faults cost more than the frame (a 1080p depth frame 150 ms
  // instead of 20). Freed memory under 32 MiB now stays with the process.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  py::register_exception<vkscan::FileNotFound>(m, "FileNotFound", PyExc_FileNotFoundError);
  m.def("encode_png", &encode_png, py::arg("rgb"),
        "The PNG bytes `vkscan render` writes for these (H, W, 3) uint8 pixels (the color AOV).");
  m.def("_deflate_raw", &deflate_raw, py::arg("data"));

  py::class_<vkscan::Camera>(m, "Camera")
      .def_static(
          "look_at",
          [](const py::object& eye, const py::object& target, const py::object& up, double fovy,
             std::optional<double> near, std::optional<double> far) {
            return vkscan::Camera::look_at(vec3_of(eye, "eye"), vec3_of(target, "target"), vec3_of(up, "up"), fovy,
                                           near.value_or(0), far.value_or(0));
          },
          py::arg("eye"), py::arg("target"), py::arg("up") = py::make_tuple(0, 1, 0), py::arg("fovy") = 45.0,
          py::arg("near") = py::none(), py::arg("far") = py::none())
      .def_static(
          "default", [](const std::string& name) { return vkscan::Camera::scene_default(name); }, py::arg("name") = "")
      .def_static(
          "from_intrinsics",
          [](double fx, double fy, double cx, double cy, const py::object& pose, double near, double far,
             const std::string& convention) {
            if (convention != "opencv" && convention != "opengl")
              throw py::value_error("convention: 'opencv' or 'opengl', not '" + convention + "'");
            return vkscan::Camera::from_intrinsics(
                fx, fy, cx, cy, mat4_of(pose, "pose"), near, far,
                convention == "opencv" ? vkscan::Convention::opencv : vkscan::Convention::opengl);
          },
          py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("pose"), py::arg("near"), py::arg("far"),
          py::arg("convention") = "opencv");

  py::class_<vkscan::Scene>(m, "Scene")
      .def(py::init<>())
      .def_static("load", &vkscan::Scene::load, py::arg("path"))
      .def("_add_mesh", &add_mesh, py::arg("vertices"), py::arg("faces"), py::arg("normals"), py::arg("uvs"),
           py::arg("colors"), py::arg("material"), py::arg("transform"))
      .def(
          "set_transform",
          [](vkscan::Scene& s, int i, const py::object& t) { s.set_transform(i, mat4_of(t, "matrix")); },
          py::arg("index"), py::arg("matrix"))
      .def("remove", &vkscan::Scene::remove, py::arg("index"))
      .def("_add_light", &vkscan::Scene::add_light)
      .def_property_readonly("object_count", &vkscan::Scene::object_count)
      .def_property_readonly("bounds", &vkscan::Scene::bounds)
      .def(
          "transform",
          [](const vkscan::Scene& s, int i) {
            const vkscan::Mat4 t = s.transform(i);
            py::array_t<double> out({4, 4});
            std::copy(t.begin(), t.end(), out.mutable_data());
            return out;
          },
          py::arg("index"))
      .def_property_readonly(
          "animations",
          [](const vkscan::Scene& s) {
            py::list out;
            for (const vkscan::Scene::Animation& a : s.animations())
              out.append(py::dict(py::arg("name") = a.name, py::arg("start") = a.start, py::arg("end") = a.end,
                                  py::arg("fps") = a.fps, py::arg("frames") = py::make_tuple(a.first, a.end_frame)));
            return out;
          })
      .def(
          "_animation",
          [](const vkscan::Scene& s, const py::object& which) {
            if (py::isinstance<py::int_>(which)) return which.cast<int>();
            return s.find_animation(py::str(which).cast<std::string>());
          },
          py::arg("animation"))
      .def("_frame_range", &vkscan::Scene::frame_range, py::arg("animation"), py::arg("fps"))
      .def("_frame_time", &vkscan::Scene::frame_time, py::arg("animation"), py::arg("frame"), py::arg("fps"))
      .def("_pose", &vkscan::Scene::pose, py::arg("animation"), py::arg("seconds"));

  py::class_<vkscan::Renderer>(m, "Renderer")
      .def(py::init([](int w, int h, const py::object& device) {
             vkscan::RendererOptions o;
             if (py::isinstance<py::str>(device)) {
               if (device.cast<std::string>() != "cpu")
                 throw py::value_error("device: an index of `vkscan devices`, \"cpu\" or None");
               o.cpu = true;
             } else if (!device.is_none()) {
               if (!py::isinstance<py::int_>(device))
                 throw py::value_error("device: an index of `vkscan devices`, \"cpu\" or None");
               o.device = device.cast<int>();
             }
             py::gil_scoped_release free_python;
             return std::make_unique<vkscan::Renderer>(w, h, o);
           }),
           py::arg("width"), py::arg("height"), py::arg("device") = py::none())
      .def_property_readonly("width", &vkscan::Renderer::width)
      .def_property_readonly("height", &vkscan::Renderer::height)
      .def_property_readonly("device_name", &vkscan::Renderer::device_name)
      .def_property_readonly("pipelines_created", &vkscan::Renderer::pipelines_created)
      .def("_render", &render, py::arg("scene"), py::arg("camera"), py::arg("aovs"), py::arg("settings"),
           py::arg("previous_camera"), py::arg("previous_transforms"));
}
