// The host half of the viewing pipeline against closed forms: the depth
// formula, the textbook's back-face test against screen-space winding, box
// culling, homogeneous clipping and the default camera.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <random>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/plan.h"
#include "frame/clip.h"
#include "reference/cpu_reference.h"
#include "util/parallel.h"
#include "app/render.h"
#include "support.h"

namespace vks {
namespace {

// A square of side 2*half facing the camera at view distance d (camera at the origin looking down -z).
Mesh facing_square(float d, float half) {
  Mesh m;
  m.positions = {{-half, -half, -d}, {half, -half, -d}, {half, half, -d}, {-half, half, -d}};
  add_polygon(m, {0, 1, 2, 3});
  return m;
}

// The host stages' parallel_for runs its blocks on a pool of threads kept
// between calls: every index exactly once, call after call (each call a new
// round for the workers), at sizes below, at and above a thread's minimum
// share; an exception in block 0 reaches the caller after the workers are
// done, and the other blocks run whole.
TEST(HostStages, ParallelForVisitsEveryIndexOnceCallAfterCall) {
  for (int round = 0; round < 20; ++round)
    for (size_t n : {size_t(0), size_t(1), size_t(4095), size_t(4096), size_t(8193), size_t(100003)}) {
      std::vector<int> visits(n, 0);
      vks::parallel_for(n, [&](size_t i) { ++visits[i]; });
      ASSERT_EQ(std::count(visits.begin(), visits.end(), 1), std::ptrdiff_t(n)) << n << " indices, round " << round;
    }
  std::vector<int> visits(100000, 0);
  EXPECT_THROW(vks::parallel_for(visits.size(),
                                 [&](size_t i) {
                                   if (i == 0) throw std::runtime_error("block 0");
                                   ++visits[i];
                                 }),
               std::runtime_error);
  const size_t threads = std::min<size_t>(vks::WorkerPool::get().workers() + 1, (visits.size() + 4095) / 4096);
  const size_t blocks = threads * vks::kBlocksPerThread;
  const size_t block = (visits.size() + blocks - 1) / blocks;  // block 0 stopped at its first index
  EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), std::ptrdiff_t(visits.size() - block))
      << "the other blocks ran whole";
  vks::parallel_for(visits.size(), [&](size_t i) { visits[i] = 2; });
  EXPECT_EQ(std::count(visits.begin(), visits.end(), 2), std::ptrdiff_t(visits.size())) << "the pool works after it";
  // parallel_blocks: blocks in order that tile [0, n), whichever thread claims each.
  for (size_t n : {size_t(5), size_t(8192), size_t(100003)}) {
    std::vector<std::pair<size_t, size_t>> range(vks::max_blocks(), {1, 0});
    const size_t used = vks::parallel_blocks(n, [&](size_t b, size_t begin, size_t end) { range[b] = {begin, end}; });
    ASSERT_LE(used, range.size());
    size_t next = 0;
    for (size_t b = 0; b < used; ++b) {
      EXPECT_EQ(range[b].first, next) << n << " indices, block " << b;
      EXPECT_LE(range[b].first, range[b].second);
      next = range[b].second;
    }
    EXPECT_EQ(next, n) << n << " indices";
  }
}

// Several threads calling at once (several Renderers on several threads)
// and a call from inside a block: one call has the pool, the others run
// their blocks on their own threads; every index once, no thread waiting on
// another's call. Each thread's cache-warming pass runs at least once.
TEST(HostStages, ParallelForCalledFromSeveralThreadsAndFromInsideABlock) {
  constexpr int kThreads = 4, kRounds = 50;
  std::atomic<int> wrong = 0, passes = 0;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&] {
      for (int round = 0; round < kRounds; ++round) {
        std::vector<int> visits(20000, 0);
        vks::parallel_for(visits.size(), [&](size_t i) {
          ++visits[i];
          if (i % 5000 == 0)
            vks::parallel_for(
                3, [&](size_t) {}, 1);  // nested: runs in place
        });
        wrong += int(visits.size()) - int(std::count(visits.begin(), visits.end(), 1));
        std::atomic<int> mine = 0;
        vks::WorkerPool::get().on_every_thread([&] { ++passes, ++mine; });
        wrong += mine == 0;  // the pass ran
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(passes, kThreads * kRounds);
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// The host stages' blocks go to whichever thread claims them first, so two
// builds of one frame split the work differently: the frame must not change.
// Big enough for many blocks in every pass, with vertex normals and without,
// clipped pieces (the camera inside the soup) merged in by id, reusing the
// previous build's buffers as a render loop does.
TEST(HostStages, TheFrameIsTheSameBuildAfterBuild) {
  Mesh ball = test::sphere(120, 240, 1.0f, {0.5f, 0, -1});
  compute_normals(ball, 180.0f);
  const std::vector<Mesh> meshes{ball, test::soup(40000, 3.0f, 7, 0.2f)};
  const FrameSettings s = test::settings(640, 480, {0, 0, 2}, {0, 0, -1});
  const Frame first = build_frame(meshes, s);
  ASSERT_GT(first.stats.pieces, 0u) << "the soup must cross the near plane";
  ASSERT_GT(first.tris.size(), 2 * 4096u) << "every pass in blocks";
  ASSERT_FALSE(first.tiles.empty());
  EXPECT_TRUE(std::is_sorted(first.tris.begin(), first.tris.end(), [](const RasterTri& a, const RasterTri& b) {
    return a.id < b.id;
  })) << "raster records in id order (a chunk of triangles is one run of them)";
  EXPECT_TRUE(first.jobs.empty()) << "a frame on the tile path makes no raster jobs";
  const FramePlan first_plan = reference_plan(first);
  const std::vector<RasterJob> first_jobs(first_plan.jobs.begin(), first_plan.jobs.end());
  ASSERT_FALSE(first_jobs.empty());
  EXPECT_TRUE(std::is_sorted(first_jobs.begin(), first_jobs.end(),
                             [](const RasterJob& a, const RasterJob& b) { return a.tri < b.tri; }));
  Frame f;
  for (int build = 0; build < 6; ++build) {
    f = build_frame(meshes, s, std::move(f));
    EXPECT_TRUE(same_bytes(f.vertices, first.vertices)) << "build " << build;
    EXPECT_TRUE(same_bytes(f.shade, first.shade)) << "build " << build;
    EXPECT_TRUE(same_bytes(f.tri_faces, first.tri_faces)) << "build " << build;
    EXPECT_TRUE(same_bytes(f.tris, first.tris)) << "build " << build;
    const FramePlan plan = reference_plan(f);
    EXPECT_TRUE(same_bytes(std::vector<RasterJob>(plan.jobs.begin(), plan.jobs.end()), first_jobs))
        << "build " << build;
    EXPECT_TRUE(same_bytes(f.tiles, first.tiles)) << "build " << build;
    EXPECT_TRUE(same_bytes(f.tile_tris, first.tile_tris)) << "build " << build;
    EXPECT_EQ(f.stats.culled_backface, first.stats.culled_backface);
    EXPECT_EQ(f.stats.culled_outside, first.stats.culled_outside);
  }
}

TEST(Viewing, ReversedDepthMatchesTheFormula) {
  const float n = 0.5f, f = 20.0f;
  for (Projection proj : {Projection::perspective, Projection::parallel}) {
    for (float d : {0.6f, 1.0f, 3.0f, 7.5f, 19.0f}) {
      FrameSettings s = test::settings(64, 48, {0, 0, 0}, {0, 0, -1});
      s.camera.near = n, s.camera.far = f;
      s.camera.projection = proj;
      s.camera.window = {4, 3};
      FrameImages im = render_cpu(build_frame({facing_square(d, 50)}, s));
      double expect = proj == Projection::perspective ? n * (f - d) / (d * (f - n)) : (f - d) / (f - n);
      for (uint64_t key : im.zbuf) {
        ASSERT_NE(key_id(key), 0u) << "the square fills the image";
        ASSERT_NEAR(key_depth(key), expect, 2e-7 + 1e-6 * expect) << "d = " << d;
      }
    }
  }
}

TEST(Viewing, NearIsOneFarIsZero) {
  Camera c;
  c.eye = {0, 0, 0}, c.target = {0, 0, -1}, c.near = 1, c.far = 10;
  for (Projection p : {Projection::perspective, Projection::parallel}) {
    c.projection = p;
    glm::dmat4 m = projection_matrix(c, 1.0) * view_matrix(c);
    glm::dvec4 near = m * glm::dvec4(0, 0, -1, 1), far = m * glm::dvec4(0, 0, -10, 1);
    EXPECT_NEAR(near.z / near.w, 1.0, 1e-12);
    EXPECT_NEAR(far.z / far.w, 0.0, 1e-12);
  }
}

TEST(Viewing, BackfaceTestAgreesWithScreenWinding) {
  // The textbook's NPC z-component test must call a face front exactly when its
  // projection is counter-clockwise on screen (y up), for both projections.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int agreed = 0;
  for (Projection proj : {Projection::perspective, Projection::parallel}) {
    Camera c;
    c.eye = {1, 2, 5}, c.target = {0, 0, 0}, c.near = 0.5f, c.far = 20, c.projection = proj;
    glm::dmat4 m = projection_matrix(c, 1.3) * view_matrix(c);
    glm::dvec4 eye_npc = glm::inverse(m) * glm::dvec4(0, 0, 1, 0);
    for (int i = 0; i < 20000; ++i) {
      glm::dvec3 p[3];
      glm::dvec2 s[3];
      for (int k = 0; k < 3; ++k) {
        p[k] = {u(rng), u(rng), u(rng)};
        glm::dvec4 q = m * glm::dvec4(p[k], 1);
        s[k] = glm::dvec2(q.x / q.w, q.y / q.w);
      }
      double area = (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[1].y - s[0].y) * (s[2].x - s[0].x);
      if (std::abs(area) < 1e-9) continue;
      ASSERT_EQ(backface_e(p[0], p[1], p[2], eye_npc) >= 0, area > 0);
      ++agreed;
    }
  }
  EXPECT_GT(agreed, 39000);
}

TEST(Viewing, BoxCullingSkipsOrTrustsWholeObjects) {
  FrameSettings s = test::settings(64, 48, {0, 0, 5});
  Mesh behind = test::sphere(8, 8, 1.0f, {0, 0, 9});  // behind the eye
  Mesh inside = test::sphere(8, 8, 0.5f, {0, 0, 0});
  Frame f = build_frame({behind, inside}, s);
  EXPECT_EQ(f.stats.culled_box, behind.triangles.size());
  EXPECT_EQ(f.stats.clipped, 0u);
  EXPECT_EQ(f.stats.culled_outside, 0u);
  EXPECT_EQ(f.stats.triangles_in, behind.triangles.size() + inside.triangles.size());
  EXPECT_EQ(f.stats.culled_backface + f.stats.rasterized, inside.triangles.size());
  EXPECT_EQ(f.shade.size(), f.stats.triangles_in) << "one shading record per id";
}

TEST(Viewing, ClippedPiecesLieInTheViewVolumeAndKeepTheirId) {
  // Triangles through the eye plane, beyond the far plane and far outside the
  // guard band: every piece vertex must satisfy the clip planes.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-30, 30), w(-2, 8);
  int pieces = 0;
  for (int i = 0; i < 5000; ++i) {
    glm::dvec4 v[3];
    for (auto& x : v) x = {u(rng), u(rng), w(rng), std::abs(w(rng)) + 0.01};
    auto poly = clip_triangle(v[0], v[1], v[2]);
    for (auto& p : poly) {
      EXPECT_GE(p.z, -1e-9 * p.w);
      EXPECT_LE(p.z, p.w * (1 + 1e-9));
      EXPECT_LE(std::abs(p.x), GUARD_BAND * p.w * (1 + 1e-9) + 1e-9);
      EXPECT_LE(std::abs(p.y), GUARD_BAND * p.w * (1 + 1e-9) + 1e-9);
    }
    pieces += poly.size() >= 3 ? int(poly.size()) - 2 : 0;
  }
  EXPECT_GT(pieces, 1000);

  // A floor running from behind the eye to beyond the far plane is clipped on
  // both; its pieces keep id 1 and their depths stay in [0, 1].
  Mesh floor;
  floor.positions = {{-50, -1, 50}, {50, -1, 50}, {0, -1, -200}};
  floor.triangles = {{0, 1, 2}};
  FrameSettings s = test::settings(80, 60, {0, 0, 0}, {0, 0, -1});
  Frame f = build_frame({floor}, s);
  EXPECT_EQ(f.stats.clipped, 1u);
  EXPECT_GE(f.stats.pieces, 2u);
  FrameImages im = render_cpu(f);
  uint64_t covered = 0;
  const double n = s.camera.near, far = s.camera.far;
  for (size_t p = 0; p < im.zbuf.size(); ++p) {
    uint64_t key = im.zbuf[p];
    if (!key) continue;
    ++covered;
    ASSERT_EQ(key_id(key), 1u);
    ASSERT_GE(key_depth(key), 0.0f);
    ASSERT_LE(key_depth(key), 1.0f);
    // Attributes of a piece come from the original triangle: the interpolated
    // position lies inside it, on the floor, at the distance the z-buffer says.
    glm::vec2 ndc = pixel_ndc(int(p % s.width), int(p / s.width), s.width, s.height);
    glm::vec3 b = perspective_barycentrics(f.shade[0], ndc);
    EXPECT_GE(std::min({b.x, b.y, b.z}), -1e-4f);
    const TriShade& t = f.shade[0];
    glm::vec3 pos = surface_point(f.vertices[t.v0], f.vertices[t.v1], f.vertices[t.v2], b).p;
    EXPECT_NEAR(pos.y, -1.0f, 1e-4f);
    double d = -pos.z;  // view distance: the camera looks down -z from the origin
    double d_zbuf = n * far / (double(key_depth(key)) * (far - n) + n);
    EXPECT_NEAR(d / d_zbuf, 1.0, 2e-3) << "pixel " << p;
  }
  EXPECT_GT(covered, 80u * 20u) << "the lower part of the image shows the floor";
}

TEST(Viewing, ModelMatrixPlacesObjectsInTheWorld) {
  // The same sphere moved behind the eye by its model matrix is culled by box;
  // moved sideways it is drawn where its world position projects.
  FrameSettings s = test::settings(64, 48, {0, 0, 5});
  Mesh behind = test::sphere(8, 8, 1.0f), right = test::sphere(8, 8, 0.5f);
  behind.model = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 9));
  right.model = glm::translate(glm::mat4(1.0f), glm::vec3(1.2f, 0, 0));
  Frame f = build_frame({behind, right}, s);
  EXPECT_EQ(f.stats.culled_box, behind.triangles.size());
  FrameImages im = render_cpu(f);
  uint64_t left_half = 0, right_half = 0;
  for (size_t p = 0; p < im.zbuf.size(); ++p)
    if (im.zbuf[p]) (int(p % 64) < 32 ? left_half : right_half)++;
  EXPECT_EQ(left_half, 0u);
  EXPECT_GT(right_half, 50u);
}

TEST(Viewing, DefaultCameraFramesTheBox) {
  Bounds b;
  b.add({-3, 0, 1}), b.add({5, 2, 4});
  for (auto [w, h] : {std::pair{800, 600}, std::pair{300, 900}}) {
    Camera c = resolve_camera({}, {}, b, double(w) / h);
    glm::dmat4 m = projection_matrix(c, double(w) / h) * view_matrix(c);
    for (int i = 0; i < 8; ++i) {
      glm::dvec4 q = m * glm::dvec4(i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z, 1);
      EXPECT_LT(std::abs(q.x / q.w), 1.0);
      EXPECT_LT(std::abs(q.y / q.w), 1.0);
      EXPECT_GT(q.z / q.w, 0.0);
      EXPECT_LT(q.z / q.w, 1.0);
    }
  }
}

TEST(Viewing, CameraValidation) {
  Camera c;
  EXPECT_NO_THROW(validate(c));
  auto bad = [](auto change) {
    Camera x;
    change(x);
    EXPECT_THROW(validate(x), std::invalid_argument);
  };
  bad([](Camera& x) { x.fovy = 0; });
  bad([](Camera& x) { x.fovy = 180; });
  bad([](Camera& x) { x.near = 5, x.far = 5; });
  bad([](Camera& x) { x.near = -1; });
  bad([](Camera& x) { x.eye = x.target; });
  bad([](Camera& x) { x.up = x.target - x.eye; });
  bad([](Camera& x) { x.eye.x = std::nanf(""); });
}

}  // namespace
}  // namespace vks
