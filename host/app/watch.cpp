// `vkscan render --watch`: render, then render again whenever the scene file or
// a file under --shaders changes (polled every 200 ms), printing each frame's
// time; a failed load or compile says why and keeps the last good picture.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "app/render.h"
#include "util/clock.h"

namespace fs = std::filesystem;

namespace vks {

std::map<std::string, fs::file_time_type> file_stamps(const std::string& scene, const std::string& shaders) {
  std::map<std::string, fs::file_time_type> out;
  std::error_code ec;
  auto add = [&](const fs::path& p) {
    auto t = fs::last_write_time(p, ec);
    if (!ec) out[p.string()] = t;
  };
  add(scene);
  if (!shaders.empty() && fs::is_directory(shaders, ec))
    for (auto& e : fs::recursive_directory_iterator(shaders, ec))
      if (e.is_regular_file(ec)) add(e.path());
  return out;
}

namespace {
std::map<std::string, fs::file_time_type> stamps(const RenderOptions& o) { return file_stamps(o.scene, o.shaders); }
}  // namespace

int watch_render(const RenderOptions& o) {
  for (int frame = 1;; ++frame) {
    auto seen = stamps(o);
    auto t0 = Clock::now();
    try {
      int code = run_render(o);
      double ms = ms_since(t0);
      std::fprintf(stderr, "vkscan: frame %d: %s in %.1f ms%s\n", frame, o.output.c_str(), ms,
                   code ? " (with validation messages)" : "");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vkscan: error: %s\nvkscan: frame %d failed; %s keeps the last good picture\n", e.what(),
                   frame, o.output.c_str());
    }
    std::fflush(stderr);
    while (stamps(o) == seen) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

}  // namespace vks
