// `vkscan bench` (docs/performance.md): after a warm-up, K frames of the compute path
// (clear, raster, shade; buffers uploaded once, no readback inside the
// timed frame), then the same frames through the baseline in the same process
// on the same device; medians and extremes, the ratio, per-stage GPU times
// from timestamp queries, host stage times and device bytes per pixel.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "reference/cpu_reference.h"
#include "util/clock.h"
#include "util/image_io.h"
#include "vk/gpu.h"

namespace vks {
namespace {

struct Stats {
  double median = 0, min = 0, max = 0;
};

Stats stats_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Stats s;
  if (v.empty()) return s;
  s.min = v.front(), s.max = v.back();
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return s;
}

// Times `frames` calls of frame(); on a terminal a progress line on stderr
// (what, frame k of K, the last time), nothing when stderr is a pipe or file.
template <class F>
std::vector<double> time_frames(const char* what, int frames, F&& frame) {
  static const bool tty = ::isatty(2);
  std::vector<double> ms;
  for (int i = 0; i < frames; ++i) {
    auto t = Clock::now();
    frame();
    ms.push_back(ms_since(t));
    if (tty) std::fprintf(stderr, "\r%-9s frame %d / %d  %.1f ms   ", what, i + 1, frames, ms.back());
  }
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  return ms;
}

nlohmann::ordered_json to_json(const Stats& s) { return {{"median", s.median}, {"min", s.min}, {"max", s.max}}; }

}  // namespace

namespace {

// What one bench run measured.
struct BenchResult {
  std::map<std::string, std::vector<double>> host, stages;  // per host stage and GPU stage
  std::vector<double> host_total, compute, baseline;
  std::vector<double> png;  // encoding the frame's image as a PNG, as a sequence writes each frame
  double match = -1;        // fraction of pixels within 1/255 of the baseline's image
  double match_8 = -1;      // within 8/255: where texture filtering differs (docs/performance.md)
  double bytes_per_pixel = 0;
};

// Host stages: after the same warm-up as the device frames, the frame built
// K times (they run once per frame in a real loop), its buffers reused.
Frame time_host_stages(const Scene& scene, const FrameSettings& settings, int frames, BenchResult& r) {
  Frame frame;
  for (int i = 0; i < 2 + std::max(1, frames); ++i) {
    auto t = Clock::now();
    frame = build_frame(scene.meshes, settings, std::move(frame));
    if (i < 2) continue;
    r.host_total.push_back(ms_since(t));
    for (auto& st : frame.stats.host) r.host[st.name].push_back(st.ms);
  }
  return frame;
}

// The fraction of pixels whose channels all lie within `steps`/255 of each other.
double image_match(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b, int steps) {
  size_t same = 0;
  for (size_t p = 0; p < a.size(); ++p) {
    int worst = 0;
    for (int k = 0; k < 24; k += 8) worst = std::max(worst, std::abs(int((a[p] >> k) & 255) - int((b[p] >> k) & 255)));
    same += worst <= steps;
  }
  return double(same) / double(a.size());
}

// What the frame has that the graphics baseline does not draw, in words ("" if nothing).
std::string baseline_misses(const Frame& f) {
  std::vector<std::string> missing;
  const uint32_t maps = map_features(f);
  if (maps & SHADE_FEATURE_BUMP) missing.push_back("bump maps");
  if (maps & SHADE_FEATURE_ANISO) missing.push_back("anisotropic filtering (it filters trilinearly)");
  if (f.vertex_od) missing.push_back("vertex colors");
  if (has_corners(f)) missing.push_back("flat or Gouraud shading (it shades Phong)");
  if (f.wireframe != Wireframe::off) missing.push_back("lines");
  std::string text;
  for (size_t i = 0; i < missing.size(); ++i) text += (i ? ", " : "") + missing[i];
  return text;
}

void time_baseline(const Command& c, Gpu& gpu, const Scene& scene, const Frame& frame, const FrameImages& ours,
                   BenchResult& r) {
  const int frames = c.bench_frames;
  if (c.bench_baseline == "graphics" && frame.shade.empty() && !frame.point_colors.empty()) {  // a point cloud
    if (frame.point_shape != POINT_SQUARE)
      std::fprintf(stderr, "vkscan: warning: the graphics baseline draws square points\n");
    PointsBaseline g(gpu, frame, scene.meshes);
    for (int i = 0; i < 2; ++i) g.run();
    r.baseline = time_frames("graphics", frames, [&] { g.run(); });
    const std::vector<uint32_t> theirs = g.image();
    r.match = image_match(theirs, ours.rgba8, 1), r.match_8 = image_match(theirs, ours.rgba8, 8);
  } else if (c.bench_baseline == "graphics") {
    if (!frame.point_colors.empty())
      std::fprintf(stderr, "vkscan: warning: the graphics baseline draws no points beside triangles\n");
    const std::string missing = baseline_misses(frame);
    if (!missing.empty())
      std::fprintf(stderr,
                   "vkscan: warning: the graphics baseline draws no %s: its image differs from the "
                   "compute path's (or use --baseline none)\n",
                   missing.c_str());
    GraphicsBaseline g(gpu, frame, scene.meshes);
    for (int i = 0; i < 2; ++i) g.run();
    r.baseline = time_frames("graphics", frames, [&] { g.run(); });
    const std::vector<uint32_t> theirs = g.image();
    r.match = image_match(theirs, ours.rgba8, 1), r.match_8 = image_match(theirs, ours.rgba8, 8);
  } else if (c.bench_baseline == "cpu") {
    r.baseline = time_frames("cpu", std::min(frames, 3), [&] { render_cpu(frame); });
  }
}

void print_json(const Command& c, const FrameSettings& settings, const Frame& frame, Gpu& gpu, const BenchResult& r) {
  const Stats cs = stats_of(r.compute), bs = stats_of(r.baseline), hs = stats_of(r.host_total);
  nlohmann::ordered_json j;
  j["scene"] = c.view.scene;
  j["width"] = settings.width;
  j["height"] = settings.height;
  j["triangles"] = frame.stats.triangles_in;
  j["points"] = frame.stats.points_in;
  j["frames"] = c.bench_frames;
  j["compute_ms"] = to_json(cs);
  j["baseline"] = c.bench_baseline;
  if (!r.baseline.empty()) j["baseline_ms"] = to_json(bs);
  if (!r.baseline.empty()) j["ratio"] = bs.median / cs.median;
  // The graphics pipeline transforms, culls and clips inside its draw: the
  // fair whole-frame comparison counts vkscan's host stages too.
  if (!r.baseline.empty()) j["end_to_end_ratio"] = bs.median / (cs.median + hs.median);
  j["device"] = gpu.device_name();
  j["driver"] = gpu.driver();
  for (auto& [name, v] : r.stages) j["gpu_stage_ms"][name] = stats_of(v).median;
  for (auto& [name, v] : r.host) j["host_stage_ms"][name] = stats_of(v).median;
  j["host_ms"] = to_json(hs);
  j["host_share"] = hs.median / (hs.median + cs.median);
  j["bytes_per_pixel"] = r.bytes_per_pixel;
  j["png_ms"] = to_json(stats_of(r.png));
  if (r.match >= 0) j["image_match"] = r.match;
  if (r.match_8 >= 0) j["image_match_within_8"] = r.match_8;
  std::printf("%s\n", j.dump().c_str());
}

void print_text(const Command& c, const FrameSettings& settings, const Frame& frame, Gpu& gpu, const BenchResult& r) {
  const Stats cs = stats_of(r.compute), bs = stats_of(r.baseline), hs = stats_of(r.host_total);
  std::printf("scene        %s (%d x %d, %llu triangles, %llu points)\n", c.view.scene.c_str(), settings.width,
              settings.height, (unsigned long long)frame.stats.triangles_in, (unsigned long long)frame.stats.points_in);
  std::printf("device       %s (%s)\n", gpu.device_name().c_str(), gpu.driver().c_str());
  std::printf("compute      median %.3f ms (min %.3f, max %.3f) over %d frames\n", cs.median, cs.min, cs.max,
              c.bench_frames);
  for (auto& [name, v] : r.stages) std::printf("  gpu %-8s %.3f ms\n", name.c_str(), stats_of(v).median);
  std::printf("host         median %.3f ms (%.0f%% of host + compute)\n", hs.median,
              100 * hs.median / (hs.median + cs.median));
  for (auto& [name, v] : r.host) std::printf("  host %-7s %.3f ms\n", name.c_str(), stats_of(v).median);
  if (!r.baseline.empty()) {
    std::printf("baseline     %s: median %.3f ms (min %.3f, max %.3f)\n", c.bench_baseline.c_str(), bs.median, bs.min,
                bs.max);
    std::printf("ratio        %.2f (baseline / compute)\n", bs.median / cs.median);
    std::printf("end to end   %.2f (baseline / (compute + host))\n", bs.median / (cs.median + hs.median));
  }
  if (r.match >= 0)
    std::printf("image match  %.4f%% of pixels within 1/255 of the baseline, %.4f%% within 8/255\n", 100 * r.match,
                100 * r.match_8);
  std::printf("memory       %.1f bytes per pixel\n", r.bytes_per_pixel);
  std::printf("png encode   median %.3f ms (one thread)\n", stats_of(r.png).median);
}

}  // namespace

int run_bench(const Command& c) {
  const RenderOptions& o = c.view;
  const Scene scene = load_scene(o.scene);
  const FrameSettings settings = frame_settings(o, scene);
  use_runtime_shaders(o);
  Gpu gpu(GpuOptions{o.device, o.validation});
  check_size(settings, device_limit(&gpu));
  BenchResult r;
  const Frame frame = time_host_stages(scene, settings, c.bench_frames, r);
  GpuRenderer renderer(gpu);
  // The image only, as a real frame: no linear color, and no z-buffer where
  // the tile path needs none (the baseline keeps no depth either).
  auto prepared = renderer.prepare(frame, false, false, false);
  for (int i = 0; i < 2; ++i) renderer.run(*prepared);  // warm-up
  r.compute = time_frames("compute", c.bench_frames, [&] {
    for (auto& st : renderer.run(*prepared)) r.stages[st.name].push_back(st.ms);
  });
  const FrameImages ours = renderer.read(*prepared);
  r.bytes_per_pixel = renderer.bytes_per_pixel(*prepared);
  r.png = time_frames("png", std::min(c.bench_frames, 5),
                      [&] { encode_png(frame.width, frame.height, ours.rgba8.data()); });
  time_baseline(c, gpu, scene, frame, ours, r);
  if (c.bench_json)
    print_json(c, settings, frame, gpu, r);
  else
    print_text(c, settings, frame, gpu, r);
  return 0;
}

}  // namespace vks
