// Vertex colors (each vertex's own Od) and point primitives, on the CPU
// reference and the kernels, against what they must show: the barycentric
// mix of the corners' colors, and points of a known pixel footprint hidden by
// depth like any surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "reference/cpu_reference.h"
#include "support.h"

namespace vks {
namespace {

// A parallel camera from +z over the 4 x 4 window: pixel (x, y) of a
// size x size image shows the point (2 ndc.x, 2 ndc.y, z).
FrameSettings parallel_view(int size) {
  FrameSettings s = test::settings(size, size, {0, 0, 5}, {0, 0, 0}, Cull::none);
  s.camera.projection = Projection::parallel;
  s.camera.window = {4, 4};
  s.background = glm::vec3(0.0f);
  // Ambient light alone with ka = 1: a pixel's linear color is its Od.
  s.lights = {Light{LIGHT_AMBIENT, 1.0f, 1.0f, 1.0f}};
  s.materials = {Material{1.0f, 0.0f, 0.0f, 0.3f, 0.3f, 0.3f, 1.0f, 1.0f, 1.0f, 1.0f}};
  s.materials[0].bump_scale = s.materials[0].proc_scale = s.materials[0].uv_scale_s = s.materials[0].uv_scale_t = 1;
  return s;
}

// The CPU reference's images, and the kernels' where a device exists, which
// must give the same 8-bit image and ids.
FrameImages render_both(const Frame& f) {
  FrameImages cpu = render_cpu(f, true);
  if (test::shared_gpu().gpu) {
    FrameImages gpu = GpuRenderer(*test::shared_gpu().gpu).render(f, true);
    EXPECT_EQ(gpu.rgba8, cpu.rgba8) << "the kernels and the CPU reference differ";
    EXPECT_EQ(gpu.zbuf, cpu.zbuf);
    EXPECT_EQ(gpu.covered, cpu.covered);
  }
  return cpu;
}

glm::vec3 channel_bytes(uint32_t rgba) { return {rgba & 255u, (rgba >> 8) & 255u, (rgba >> 16) & 255u}; }

class VertexColorsGpu : public ::testing::TestWithParam<Shading> {};

// Red, green and blue corners: at each pixel centre well inside, the
// barycentric mix (flat: the mean of the lit corners), to 1/255 in the 8-bit
// image, and the albedo AOV is the surface's Od there: the mix in every mode.
TEST_P(VertexColorsGpu, RgbCornersGiveTheBarycentricMix) {
  Mesh t;
  t.positions = {{-1.8f, -1.7f, 0}, {1.9f, -1.5f, 0}, {0.1f, 1.8f, 0}};
  t.triangles = {{0, 1, 2}};
  t.vertex_od = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  FrameSettings s = parallel_view(48);
  s.shading = GetParam();
  const FrameImages im = render_both(build_frame({t}, s));
  int checked = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const glm::vec2 ndc = pixel_ndc(x, y, 48, 48), q = ndc * 2.0f;
      const glm::vec2 a(t.positions[0]), b(t.positions[1]), c(t.positions[2]);
      const float det = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      const float w1 = ((q.x - a.x) * (c.y - a.y) - (q.y - a.y) * (c.x - a.x)) / det;
      const float w2 = ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / det;
      const float w0 = 1 - w1 - w2;
      if (std::min({w0, w1, w2}) < 0.01f) continue;  // well inside
      const glm::vec3 mix = GetParam() == Shading::flat ? glm::vec3(1.0f / 3.0f) : glm::vec3(w0, w1, w2);
      const size_t p = size_t(y) * 48 + x;
      const glm::vec3 got = channel_bytes(im.rgba8[p]);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(got[k], 255.0 * linear_to_srgb(mix[k]), 1.0) << "pixel " << x << "," << y << " channel " << k;
        EXPECT_NEAR((&im.aovs[p].ar)[k], glm::vec3(w0, w1, w2)[k], 1e-4) << "albedo at " << x << "," << y;
      }
      ++checked;
    }
  EXPECT_GT(checked, 500);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, VertexColorsGpu,
                         ::testing::Values(Shading::flat, Shading::gouraud, Shading::phong));

// Under a texture the vertex color multiplies the texel (GL_MODULATE): a
// white texel shows the vertex color, and the frame without vertex colors
// is the texture alone.
TEST(TexturedVertexColorsGpu, MultiplyTheMaterialsTexture) {
  auto textures = std::make_shared<TextureSet>();
  const glm::vec4 texel(0.5f, 0.25f, 1.0f, 1.0f);
  add_texture(*textures, 2, 2, std::vector<glm::vec4>(4, texel), TextureKind::color, TEX_ADDRESS_REPEAT, "flat");
  Mesh t;
  t.positions = {{-3, -3, 0}, {3, -3, 0}, {0, 3, 0}};
  t.triangles = {{0, 1, 2}};
  t.uvs = {{0, 0}, {1, 0}, {0.5f, 1}};
  FrameSettings s = parallel_view(16);
  s.textures = textures;
  s.materials[0].texture = 1;
  const FrameImages plain = render_both(build_frame({t}, s));
  t.vertex_od.assign(3, glm::vec3(0.5f, 1.0f, 0.25f));
  const FrameImages colored = render_both(build_frame({t}, s));
  const size_t centre = 8 * 16 + 8;
  const glm::vec3 want_plain(texel), want_colored = glm::vec3(texel) * glm::vec3(0.5f, 1.0f, 0.25f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(channel_bytes(plain.rgba8[centre])[k], 255.0 * linear_to_srgb(want_plain[k]), 1.0);
    EXPECT_NEAR(channel_bytes(colored.rgba8[centre])[k], 255.0 * linear_to_srgb(want_colored[k]), 1.0);
  }
}

// One point at the centre of pixel (8, 8) of a 17 x 17 image.
Mesh one_point(glm::vec3 color, float z = 0) {
  Mesh m;
  const float step = 4.0f / 17.0f;  // world units per pixel
  m.positions = {{(8.5f - 8.5f) * step, 0, z}};
  m.points = {0};
  m.vertex_od = {color};
  return m;
}

class PointsGpu : public ::testing::TestWithParam<int> {};

// The footprint of every size, square and disc: a size x size square, and
// the disc's pixels those whose centres lie within size / 2 of its centre.
TEST_P(PointsGpu, SquareAndDiscCoverTheirPixels) {
  const int size = GetParam();
  for (uint shape : {POINT_SQUARE, POINT_DISC}) {
    FrameSettings s = parallel_view(17);
    s.point_size = size, s.point_shape = shape;
    const Frame f = build_frame({one_point({1, 0.5f, 0.25f})}, s);
    ASSERT_EQ(f.points.size(), 1u);
    const FrameImages im = render_both(f);
    // The square's centre: pixel (8, 8)'s centre for an odd size; for an even
    // one the nearest pixel corner, of the four at a tie the one after it.
    const double cx = size % 2 ? 8.5 : 9.0, cy = cx;
    uint64_t want = 0;
    for (int y = 0; y < 17; ++y)
      for (int x = 0; x < 17; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy, half = size / 2.0;
        const bool in_square = std::abs(dx) < half && std::abs(dy) < half;
        const bool in = in_square && (shape == POINT_SQUARE || dx * dx + dy * dy < half * half);
        want += in;
        const uint32_t id = key_id(im.zbuf[size_t(y) * 17 + x]);
        EXPECT_EQ(id, in ? f.point_id_base : 0u) << "size " << size << " shape " << shape << " at " << x << "," << y;
        if (in) {
          EXPECT_EQ(im.rgba8[size_t(y) * 17 + x], pack_srgb8({1, 0.5f, 0.25f}));
        }
      }
    EXPECT_EQ(im.covered, want);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, PointsGpu, ::testing::Values(1, 2, 3, 4, 5, 8));

// Points take part in the z-buffer: a square in front hides them, one behind
// does not, and of two points on one pixel the nearer shows; their ids follow
// every triangle's, so the object AOV finds their mesh.
TEST(PointPrimitivesGpu, AreHiddenByDepthAmongSurfacesAndEachOther) {
  Mesh front;  // z = 1: in front of the points at z = 0
  front.positions = {{-3, 0.6f, 1}, {3, 0.6f, 1}, {3, 3, 1}, {-3, 3, 1}};
  add_polygon(front, {0, 1, 2, 3});
  Mesh cloud;
  // Column 8: one point hidden by the square (y = 1.2), one in front of the
  // back square (y = -1.2), and two on one pixel at y = 0 (the nearer red).
  cloud.positions = {{0, 1.2f, 0}, {0, -1.2f, 0}, {0, 0, -0.5f}, {0, 0, 0.5f}};
  cloud.vertex_od = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  cloud.points = {0, 1, 2, 3};
  Mesh back = front;  // z = -1, below: behind the points
  for (glm::vec3& p : back.positions) p = {p.x, -p.y, -1};
  FrameSettings s = parallel_view(17);
  s.point_size = 3;
  const std::vector<Mesh> meshes{front, cloud, back};
  const Frame f = build_frame(meshes, s);
  EXPECT_EQ(f.point_id_base, 1u + 4u);  // after both squares' two triangles each
  const FrameImages im = render_both(f);
  auto id_at = [&](glm::vec2 world) {
    const int x = int((world.x / 4 + 0.5f) * 17), y = int((0.5f - world.y / 4) * 17);
    return key_id(im.zbuf[size_t(y) * 17 + x]);
  };
  const std::vector<uint32_t> first = object_first_ids(meshes);
  EXPECT_EQ(object_of(first, id_at({0, 1.2f})), 1u) << "the point behind the front square is hidden";
  EXPECT_EQ(id_at({0, -1.2f}), f.point_id_base + 1) << "the point in front of the back square shows";
  EXPECT_EQ(object_of(first, id_at({0, -1.2f})), 2u);
  EXPECT_EQ(id_at({0, 0}), f.point_id_base + 3) << "the nearer of two points on one pixel";
  EXPECT_EQ(object_of(first, id_at({0, 1.8f})), 1u);
  EXPECT_EQ(object_of(first, id_at({1.5f, -1.8f})), 3u);
}

// Points outside the view volume are dropped whole; those inside keep their
// ids, so an id names the same point whatever the camera sees.
TEST(PointPrimitivesGpu, OutsideTheViewAreDroppedAndIdsStay) {
  Mesh cloud;
  cloud.positions = {{9, 0, 0}, {0, 0, 0}, {0, 0, 30}};
  cloud.points = {0, 1, 2};
  FrameSettings s = parallel_view(17);
  const Frame f = build_frame({cloud}, s);
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_EQ(f.points[0].id, f.point_id_base + 1);
  EXPECT_EQ(f.stats.points_in, 3u);
  const FrameImages im = render_both(f);
  EXPECT_EQ(im.covered, 1u);
  // Without vertex colors a point shows its material's Od, unlit.
  EXPECT_EQ(im.rgba8[8 * 17 + 8], pack_srgb8(glm::vec3(0.3f)));
}

}  // namespace
}  // namespace vks
