// Wireframe and hidden-line display: the line rule on its own (every step one
// pixel, the pixel holding the exact point, half-open ends), edges drawn once
// without fan diagonals, the textbook's visibility rule, hidden-line removal on a
// cube and a sphere, and the GPU drawing exactly the reference's pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "reference/cpu_reference.h"
#include "scene/prototypes.h"
#include "support.h"

namespace vks {
namespace {

using Pixel = std::pair<int, int>;

std::vector<Pixel> pixels_of(const LineSeg& s) {
  int first, steps;
  line_range(s, first, steps);
  std::vector<Pixel> out;
  for (int i = 0; i < steps; ++i) {
    int x, y;
    float z;
    line_pixel(s, first, i, x, y, z);
    out.push_back({x, y});
  }
  return out;
}

LineSeg seg(double x0, double y0, double x1, double y1) {  // in pixels
  LineSeg s{};
  s.x0 = int(std::lround(x0 * 256)), s.y0 = int(std::lround(y0 * 256));
  s.x1 = int(std::lround(x1 * 256)), s.y1 = int(std::lround(y1 * 256));
  return s;
}

// Checks the line rule: one pixel per pixel centre crossed on the major axis in
// [start, end), each pixel once, each holding the line's exact point at that
// centre, consecutive pixels 8-connected.
void check_line(const LineSeg& s) {
  auto px = pixels_of(s);
  const double x0 = s.x0 / 256.0, y0 = s.y0 / 256.0, x1 = s.x1 / 256.0, y1 = s.y1 / 256.0;
  const bool xm = std::abs(x1 - x0) >= std::abs(y1 - y0);
  const double a0 = xm ? x0 : y0, a1 = xm ? x1 : y1;
  int expected = 0;
  for (int c = -100; c < 200; ++c)
    expected += (a1 > a0 && c + 0.5 >= a0 && c + 0.5 < a1) || (a1 < a0 && c + 0.5 <= a0 && c + 0.5 > a1);
  ASSERT_EQ(int(px.size()), expected) << x0 << "," << y0 << " -> " << x1 << "," << y1;
  std::set<Pixel> seen(px.begin(), px.end());
  EXPECT_EQ(seen.size(), px.size()) << "a pixel drawn twice";
  for (size_t i = 0; i < px.size(); ++i) {
    auto [x, y] = px[i];
    double c = (xm ? x : y) + 0.5, t = (c - a0) / (a1 - a0);
    double bx = x0 + t * (x1 - x0), by = y0 + t * (y1 - y0);
    EXPECT_TRUE(xm ? (by >= y && by <= y + 1) : (bx >= x && bx <= x + 1)) << "pixel " << x << "," << y;
    if (i) {
      EXPECT_LE(std::max(std::abs(x - px[i - 1].first), std::abs(y - px[i - 1].second)), 1);
    }
  }
}

TEST(LineRule, Cases) {
  check_line(seg(1.2, 5.5, 30.7, 5.5));    // horizontal
  check_line(seg(7.5, 40.1, 7.5, 2.3));    // vertical, upwards
  check_line(seg(2.0, 2.0, 30.0, 30.0));   // diagonal
  check_line(seg(30.0, 2.0, 2.0, 30.0));   // anti-diagonal
  check_line(seg(10.3, 1.1, 13.9, 38.6));  // steep
  check_line(seg(4.6, 4.6, 4.9, 4.8));     // sub-pixel: crosses no centre, no pixel
  check_line(seg(4.4, 4.6, 4.7, 4.8));     // sub-pixel across a centre: one pixel
  EXPECT_EQ(pixels_of(seg(4.4, 4.6, 4.7, 4.8)).size(), 1u);
  EXPECT_TRUE(pixels_of(seg(9.25, 3.5, 9.25, 3.5)).empty()) << "zero length draws nothing";
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-20, 80);
  for (int i = 0; i < 3000; ++i) check_line(seg(u(rng), u(rng), u(rng), u(rng)));
}

TEST(LineRule, ClosedPolygonsHaveNoGaps) {
  // The edges of a polygon, each half open, meet without gaps: the inside
  // cannot reach the border 4-connectedly. A pixel may be drawn twice only at
  // a corner where the major axis changes.
  const int w = 64;
  for (int k : {3, 5, 8, 13}) {
    std::vector<glm::dvec2> v;
    for (int i = 0; i < k; ++i)
      v.push_back({32 + 25 * std::cos(0.3 + 6.2831853 * i / k), 32 + 25 * std::sin(0.3 + 6.2831853 * i / k)});
    std::vector<int> img(w * w, 0);
    for (int i = 0; i < k; ++i)
      for (auto [x, y] : pixels_of(seg(v[i].x, v[i].y, v[(i + 1) % k].x, v[(i + 1) % k].y))) img[y * w + x]++;
    for (int p = 0; p < w * w; ++p) {
      if (img[p] <= 1) continue;
      double near = 1e9;
      for (auto& c : v) near = std::min(near, glm::length(glm::dvec2(p % w + 0.5, p / w + 0.5) - c));
      EXPECT_LT(near, 1.5) << "a pixel drawn twice away from the corners of a " << k << "-gon";
    }
    std::vector<Pixel> stack{{32, 32}};
    std::vector<bool> seen(w * w, false);
    while (!stack.empty()) {
      auto [x, y] = stack.back();
      stack.pop_back();
      if (x < 0 || y < 0 || x >= w || y >= w) FAIL() << "the inside of a " << k << "-gon leaks out";
      if (seen[y * w + x] || img[y * w + x]) continue;
      seen[y * w + x] = true;
      stack.insert(stack.end(), {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}});
    }
  }
}

FrameSettings wire(Wireframe mode, Cull cull, glm::vec3 eye, int size = 200) {
  FrameSettings s = test::settings(size, size, eye, {0, 0, 0}, cull);
  s.wireframe = mode;
  return s;
}

TEST(Wireframe, EachPolygonEdgeOnceWithoutDiagonals) {
  Prototype cube;
  cube.kind = PrototypeKind::cube;
  Frame f = build_frame({make_prototype(cube)}, wire(Wireframe::lines, Cull::none, {2, 3, 4}));
  EXPECT_EQ(f.stats.edges, 12u) << "faces with their own vertices still share edges";
  Prototype plane;
  plane.kind = PrototypeKind::plane;
  plane.segments = {5, 3};
  f = build_frame({make_prototype(plane)}, wire(Wireframe::lines, Cull::none, {0, 4, 1}));
  EXPECT_EQ(f.stats.edges, 5u * 4 + 3u * 6) << "grid lines only";
  Mesh pentagon;
  pentagon.positions = {{0, 1, 0}, {-1, 0.3f, 0}, {-0.6f, -1, 0}, {0.6f, -1, 0}, {1, 0.3f, 0}};
  add_polygon(pentagon, {0, 1, 2, 3, 4});
  f = build_frame({pentagon}, wire(Wireframe::lines, Cull::none, {0, 0, 3}));
  EXPECT_EQ(f.stats.edges, 5u);
}

TEST(Wireframe, AnEdgeIsDrawnIfOneOfItsVerticesIsVisible) {
  // A triangle facing away from the eye at z = 0, eye on +z.
  Mesh t;
  t.positions = {{-1, -1, 0}, {0, 1, 0}, {1, -1, 0}};
  t.triangles = {{0, 1, 2}};
  FrameSettings s = wire(Wireframe::lines, Cull::back, {0, 0, 4});
  EXPECT_EQ(build_frame({t}, s).stats.edges, 0u) << "face normals: its only face is a back face";
  t.normals = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
  EXPECT_EQ(build_frame({t}, s).stats.edges, 0u) << "no vertex visible";
  t.normals[1] = glm::normalize(glm::vec3(0, 0.3f, 1));
  Frame f = build_frame({t}, s);
  EXPECT_EQ(f.stats.edges, 2u) << "the two edges at the visible vertex";
  s.cull = Cull::none;
  EXPECT_EQ(build_frame({t}, s).stats.edges, 3u) << "without back-face removal all edges";
}

// Fraction of sample points along the projected segment p-q whose pixel (or,
// with reach 1, an 8-neighbour: the line's pixel in a column holds the point at
// the column's centre) is a line pixel.
double drawn_fraction(const std::vector<uint32_t>& lines, int w, glm::dvec2 p, glm::dvec2 q, int reach) {
  int hit = 0, n = 0;
  for (double t = 0.1; t <= 0.9; t += 0.01, ++n) {
    glm::dvec2 c = p + (q - p) * t;
    bool any = false;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        int x = int(std::floor(c.x)) + dx, y = int(std::floor(c.y)) + dy;
        any |= x >= 0 && y >= 0 && x < w && y < w && lines[size_t(y) * w + x];
      }
    hit += any;
  }
  return double(hit) / n;
}

TEST(HiddenLine, CubeFromACornerShowsNineEdges) {
  Prototype p;
  p.kind = PrototypeKind::cube;
  Mesh cube = make_prototype(p);  // [-1, 1]^3
  for (Cull cull : {Cull::none, Cull::back}) {
    FrameSettings s = wire(Wireframe::hidden, cull, {3.1f, 2.9f, 3.3f}, 240);
    FrameImages im = render_cpu(build_frame({cube}, s));
    glm::dmat4 m = projection_matrix(s.camera, 1.0) * view_matrix(s.camera);
    auto screen = [&](glm::dvec3 v) {
      glm::dvec4 c = m * glm::dvec4(v, 1);
      return glm::dvec2((c.x / c.w + 1) * 120, (1 - c.y / c.w) * 120);
    };
    int visible = 0, hidden = 0;
    for (int a = 0; a < 8; ++a)
      for (int b = a + 1; b < 8; ++b) {
        int diff = a ^ b;
        if (diff != 1 && diff != 2 && diff != 4) continue;  // the 12 edges of the cube
        glm::dvec3 va(a & 1 ? 1 : -1, a & 2 ? 1 : -1, a & 4 ? 1 : -1),
            vb(b & 1 ? 1 : -1, b & 2 ? 1 : -1, b & 4 ? 1 : -1);
        bool back = a == 0 || b == 0;  // the three edges at the far corner (-1, -1, -1)
        double f = drawn_fraction(im.lines, 240, screen(va), screen(vb), back ? 0 : 1);
        if (back) {
          EXPECT_LT(f, 0.05) << "hidden edge " << a << "-" << b;
        } else {
          EXPECT_GT(f, 0.99) << "visible edge " << a << "-" << b;
        }
        (f > 0.5 ? visible : hidden)++;
      }
    EXPECT_EQ(visible, 9);
    EXPECT_EQ(hidden, 3);
  }
}

TEST(HiddenLine, TheBackHalfOfASphereIsGone) {
  Prototype proto;
  proto.kind = PrototypeKind::sphere;
  proto.segments = {24, 12};
  Mesh ball = make_prototype(proto);
  const glm::vec3 eye(0.4f, 1.1f, 3.0f);
  // The front and back halves (by face plane) as separate meshes.
  Mesh front = ball, back = ball;
  front.triangles.clear(), front.tri_faces.clear(), back.triangles.clear(), back.tri_faces.clear();
  for (size_t t = 0; t < ball.triangles.size(); ++t) {
    glm::uvec3 tri = ball.triangles[t];
    glm::vec3 a = ball.positions[tri.x], b = ball.positions[tri.y], c = ball.positions[tri.z];
    Mesh& half = glm::dot(glm::cross(b - a, c - a), eye - a) >= 0 ? front : back;
    half.triangles.push_back(tri), half.tri_faces.push_back(ball.tri_faces[t]);
  }
  front.face_count = back.face_count = ball.face_count;
  FrameImages h = render_cpu(build_frame({ball}, wire(Wireframe::hidden, Cull::none, eye)));
  FrameImages f = render_cpu(build_frame({front}, wire(Wireframe::lines, Cull::none, eye)));
  FrameImages b = render_cpu(build_frame({back}, wire(Wireframe::lines, Cull::none, eye)));
  auto near_front = [&](size_t p) {
    int x = int(p % 200), y = int(p / 200);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < 200 && y + dy < 200 && f.lines[size_t(y + dy) * 200 + x + dx])
          return true;
    return false;
  };
  size_t front_pixels = 0, front_drawn = 0, back_only = 0, back_drawn = 0;
  for (size_t p = 0; p < h.lines.size(); ++p) {
    front_pixels += f.lines[p], front_drawn += f.lines[p] && h.lines[p];
    if (b.lines[p] && !near_front(p)) ++back_only, back_drawn += h.lines[p];
  }
  EXPECT_GT(back_only, 2000u);
  EXPECT_EQ(back_drawn, 0u) << "pixels of back edges away from the front ones";
  EXPECT_GT(double(front_drawn) / front_pixels, 0.97) << "the front half stays";
}

class LinesGpu : public test::GpuTest {};

TEST_F(LinesGpu, SamePixelsAsTheReference) {
  Prototype p;
  p.kind = PrototypeKind::torus;
  Mesh torus = make_prototype(p);
  deform(torus, {{DeformKind::twist, 60}});
  Mesh soup = test::soup(300, 4.0f, 21, 3.0f);  // crosses every clip plane
  GpuRenderer renderer(*gpu);
  for (Wireframe mode : {Wireframe::lines, Wireframe::hidden, Wireframe::overlay})
    for (Cull cull : {Cull::back, Cull::none})
      for (int width : {1, 3}) {
        FrameSettings s = wire(mode, cull, {0.5f, 2.5f, 2.2f}, 256);
        s.line_width = width;
        Frame f = build_frame({torus, soup}, s);
        FrameImages g = renderer.render(f), r = render_cpu(f);
        EXPECT_TRUE(g.lines == r.lines) << "mode " << int(mode) << " cull " << int(cull) << " width " << width;
        EXPECT_GT(std::count(r.lines.begin(), r.lines.end(), 1u), 200);
      }
}

}  // namespace
}  // namespace vks
