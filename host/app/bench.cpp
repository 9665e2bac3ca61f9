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
#include "vk/gpu.h"

namespace vks {
namespace {

using Clock = std::chrono::steady_clock;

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
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    if (tty) std::fprintf(stderr, "\r%-9s frame %d / %d  %.1f ms   ", what, i + 1, frames, ms.back());
  }
  if (tty) std::fprintf(stderr, "\r%60s\r", "");
  return ms;
}

nlohmann::ordered_json to_json(const Stats& s) { return {{"median", s.median}, {"min", s.min}, {"max", s.max}}; }

}  // namespace

int run_bench(const Command& c) {
  const RenderOptions& o = c.view;
  const Scene scene = load_scene(o.scene);
  const FrameSettings settings = frame_settings(o, scene);
  use_runtime_shaders(o);
  Gpu gpu(GpuOptions{o.device, o.validation});
  check_size(settings, device_limit(&gpu));
  const int frames = c.bench_frames;

  // Host stages: after the same warm-up, the frame built K times too (they
  // run once per frame in a real loop).
  Frame frame;
  std::map<std::string, std::vector<double>> host;
  std::vector<double> host_total;
  for (int i = 0; i < 2 + std::max(1, frames); ++i) {
    auto t = Clock::now();
    frame = build_frame(scene.meshes, settings, std::move(frame));  // its buffers reused, as in a render loop
    if (i < 2) continue;
    host_total.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    for (auto& st : frame.stats.host) host[st.name].push_back(st.ms);
  }

  GpuRenderer renderer(gpu);
  // The image only, as a real frame: no linear color, and no z-buffer where
  // the tile path needs none (the baseline keeps no depth either).
  auto prepared = renderer.prepare(frame, false, false, false);
  std::map<std::string, std::vector<double>> stages;
  for (int i = 0; i < 2; ++i) renderer.run(*prepared);  // warm-up
  std::vector<double> compute = time_frames("compute", frames, [&] {
    for (auto& st : renderer.run(*prepared)) stages[st.name].push_back(st.ms);
  });
  const FrameImages ours = renderer.read(*prepared);

  std::vector<double> baseline;
  double match = -1;  // fraction of pixels within 1/255 of the baseline's image
  if (c.bench_baseline == "graphics") {
    const bool maps = map_features(frame) != 0;
    if (maps || !frame.shadow_maps.empty())
      std::fprintf(stderr, "vkscan: warning: the graphics baseline draws no %s: its image differs from the "
                   "compute path's (set render.shadows false in the scene, or use --baseline none)\n",
                   maps && !frame.shadow_maps.empty() ? "textures or shadows" : maps ? "textures" : "shadows");
    GraphicsBaseline g(gpu, frame);
    for (int i = 0; i < 2; ++i) g.run();
    baseline = time_frames("graphics", frames, [&] { g.run(); });
    std::vector<uint32_t> theirs = g.image();
    size_t same = 0;
    for (size_t p = 0; p < theirs.size(); ++p) {
      int worst = 0;
      for (int k = 0; k < 24; k += 8)
        worst = std::max(worst, std::abs(int((theirs[p] >> k) & 255) - int((ours.rgba8[p] >> k) & 255)));
      same += worst <= 1;
    }
    match = double(same) / double(theirs.size());
  } else if (c.bench_baseline == "cpu") {
    baseline = time_frames("cpu", std::min(frames, 3), [&] { render_cpu(frame); });
  }

  const Stats cs = stats_of(compute), bs = stats_of(baseline), hs = stats_of(host_total);
  const double ratio = baseline.empty() ? 0 : bs.median / cs.median;
  if (c.bench_json) {
    nlohmann::ordered_json j;
    j["scene"] = o.scene;
    j["width"] = settings.width;
    j["height"] = settings.height;
    j["triangles"] = frame.stats.triangles_in;
    j["frames"] = frames;
    j["compute_ms"] = to_json(cs);
    j["baseline"] = c.bench_baseline;
    if (!baseline.empty()) j["baseline_ms"] = to_json(bs);
    if (!baseline.empty()) j["ratio"] = ratio;
    j["device"] = gpu.device_name();
    j["driver"] = gpu.driver();
    for (auto& [name, v] : stages) j["gpu_stage_ms"][name] = stats_of(v).median;
    for (auto& [name, v] : host) j["host_stage_ms"][name] = stats_of(v).median;
    j["host_ms"] = to_json(hs);
    j["host_share"] = hs.median / (hs.median + cs.median);
    j["bytes_per_pixel"] = renderer.bytes_per_pixel(*prepared);
    if (match >= 0) j["image_match"] = match;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("scene        %s (%d x %d, %llu triangles)\n", o.scene.c_str(), settings.width, settings.height,
              (unsigned long long)frame.stats.triangles_in);
  std::printf("device       %s (%s)\n", gpu.device_name().c_str(), gpu.driver().c_str());
  std::printf("compute      median %.3f ms (min %.3f, max %.3f) over %d frames\n", cs.median, cs.min, cs.max, frames);
  for (auto& [name, v] : stages) std::printf("  gpu %-8s %.3f ms\n", name.c_str(), stats_of(v).median);
  std::printf("host         median %.3f ms (%.0f%% of host + compute)\n", hs.median,
              100 * hs.median / (hs.median + cs.median));
  for (auto& [name, v] : host) std::printf("  host %-7s %.3f ms\n", name.c_str(), stats_of(v).median);
  if (!baseline.empty()) {
    std::printf("baseline     %s: median %.3f ms (min %.3f, max %.3f)\n", c.bench_baseline.c_str(), bs.median,
                bs.min, bs.max);
    std::printf("ratio        %.2f (baseline / compute)\n", ratio);
  }
  if (match >= 0) std::printf("image match  %.4f%% of pixels within 1/255 of the baseline\n", 100 * match);
  std::printf("memory       %.1f bytes per pixel\n", renderer.bytes_per_pixel(*prepared));
  return 0;
}

}  // namespace vks
