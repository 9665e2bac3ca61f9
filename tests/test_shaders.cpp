// Runtime shaders as a kernel experimenter uses them: a copy of a kernel in a
// --shaders folder, edited, changes the picture; -D reaches it; an error names
// the file and line (in an included header too); a kernel whose interface no
// longer matches the host is refused saying which; --watch renders again.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <stb/stb_image.h>

#include "cli_support.h"
#include "support.h"

namespace vks {
namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<glm::u8vec3> load_rgb(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* d = stbi_load(path.c_str(), &w, &h, &n, 3);
  std::vector<glm::u8vec3> px;
  for (int i = 0; d && i < w * h; ++i) px.push_back({d[3 * i], d[3 * i + 1], d[3 * i + 2]});
  stbi_image_free(d);
  return px;
}

// The mean of each channel, in bytes, over the pixels a shading kernel writes:
// those of `reference` (a PNG of the same size) that do not have the
// showcase's background color (written by a fill or as the background).
glm::dvec3 mean_shaded_rgb(const std::string& path, const std::string& reference) {
  const uint bg = pack_srgb8(glm::vec3(0.04f, 0.05f, 0.07f));  // scenes/showcase.json
  const glm::u8vec3 bg_rgb(bg & 255u, (bg >> 8) & 255u, (bg >> 16) & 255u);
  std::vector<glm::u8vec3> px = load_rgb(path), ref = load_rgb(reference);
  if (px.empty() || px.size() != ref.size()) return glm::dvec3(-1.0);
  glm::dvec3 m(0.0);
  int n = 0;
  for (size_t i = 0; i < px.size(); ++i)
    if (ref[i] != bg_rgb) m += glm::dvec3(px[i]), ++n;
  return n ? m / double(n) : glm::dvec3(-1.0);
}

class Shaders : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    if (!test::shared_gpu().gpu && !test::in_ci()) GTEST_SKIP() << "no Vulkan device";
    kernels = dir / "kernels";
    fs::create_directories(kernels);
    use_kernel("shade.comp");
  }
  // The kernel edit() copies: shade.comp (whose interface the host checks in
  // the tests below), or tiles.comp, which shades the showcase's frame (the
  // tile path: no lines).
  void use_kernel(const std::string& name) {
    kernel = name;
    original = slurp(fs::path(VKSCAN_SCENES) / "../shaders" / name);
  }
  // Writes the kernel with `from` replaced by `to` (which must occur).
  void edit(const std::string& from, const std::string& to) {
    std::string text = original;
    size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(kernels / kernel) << text;
  }
  Outcome render(const std::string& extra, const std::string& png) {
    return run("render " VKSCAN_SCENES "/showcase.json --width 160 --height 90 -o " + png + " --shaders " +
               kernels.string() + " " + extra);
  }
  int line_of(const std::string& needle) const {
    size_t at = original.find(needle);
    return 1 + int(std::count(original.begin(), original.begin() + long(at), '\n'));
  }
  fs::path kernels;
  std::string kernel, original;
};

// The image store, as both kernels write it (their indentation differs).
const char* kStore = "image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap));";

TEST_F(Shaders, AnEditedKernelChangesThePictureAndDefinesReachIt) {
  const std::string base = (dir / "base.png").string(), same = (dir / "same.png").string(),
                    red = (dir / "red.png").string(), off = (dir / "off.png").string();
  ASSERT_EQ(run("render " VKSCAN_SCENES "/showcase.json --width 160 --height 90 -o " + base).code, 0);
  use_kernel("tiles.comp");
  edit(kStore, kStore);  // compiled at run time, unchanged: the same picture
  Outcome r = render("", same);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(slurp(base), slurp(same));
  edit(kStore, "image[p] = pack_srgb8(tone_map(c * TINT, pc.exposure, pc.tonemap));");
  r = render("-D 'TINT=vec3(1,0,0)'", red);
  ASSERT_EQ(r.code, 0) << r.output;
  glm::dvec3 b = mean_shaded_rgb(base, base), t = mean_shaded_rgb(red, base);
  EXPECT_NEAR(t.x, b.x, 0.5);
  EXPECT_EQ(t.y, 0.0);
  EXPECT_EQ(t.z, 0.0);
  r = render("-D 'TINT=vec3(0,1,0)' -D UNUSED", off);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(mean_shaded_rgb(off, base).x, 0.0);
  Outcome no = run("render " VKSCAN_SCENES "/showcase.json -o " + out + " -D TINT=1");
  EXPECT_EQ(no.code, 2);
  EXPECT_NE(no.output.find("defines need --shaders DIR"), std::string::npos) << no.output;
}

TEST_F(Shaders, ErrorsNameTheFileAndLine) {
  edit(kStore, "image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap)) oops;");
  Outcome r = render("", out);
  EXPECT_EQ(r.code, 1);
  const std::string where = (kernels / "shade.comp").string() + ":" + std::to_string(line_of(kStore)) + ":";
  EXPECT_NE(r.output.find(where), std::string::npos) << "expected " << where << " in\n" << r.output;
  EXPECT_FALSE(fs::exists(out));

  // An error in a header the copy includes from the folder's own shared/.
  fs::create_directories(kernels / "shared");
  for (auto& e : fs::directory_iterator(fs::path(VKSCAN_SCENES) / "../shaders/shared"))
    fs::copy_file(e.path(), kernels / "shared" / e.path().filename());
  edit(kStore, kStore);
  std::ofstream(kernels / "shared" / "lighting.h", std::ios::app) << "\nthis is not GLSL\n";
  const int lines =
      int(std::count(std::istreambuf_iterator<char>(std::ifstream(kernels / "shared" / "lighting.h").rdbuf()),
                     std::istreambuf_iterator<char>(), '\n'));
  r = render("", out);
  EXPECT_EQ(r.code, 1);
  const std::string header = (kernels / "shared" / "lighting.h").string() + ":" + std::to_string(lines) + ":";
  EXPECT_NE(r.output.find(header), std::string::npos) << "expected " << header << " in\n" << r.output;
}

TEST_F(Shaders, AMismatchedInterfaceIsRefused) {
  const std::string push = "layout(push_constant) uniform Push { ShadePush push; };";
  edit(push, "layout(push_constant) uniform Push { ShadePush push; vec4 extra; };");
  std::string text = slurp(kernels / "shade.comp");
  text.replace(text.find(kStore), std::strlen(kStore),
               "image[p] = pack_srgb8(tone_map(c * extra.xyz, pc.exposure, pc.tonemap));");
  std::ofstream(kernels / "shade.comp") << text;
  Outcome r = render("", out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("push constants of 112 bytes do not match the host's 96 bytes for shade.comp"),
            std::string::npos)
      << r.output;

  edit(kStore, std::string(kStore) + "\n  extra_out[0] = 1u;");
  text = slurp(kernels / "shade.comp");
  text.replace(text.find(push), push.size(),
               push + "\nlayout(std430, binding = 20) buffer Extra { uint extra_out[]; };");
  std::ofstream(kernels / "shade.comp") << text;
  r = render("", out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("buffer 'Extra' at binding 20 does not match the host, which binds 16 buffers"),
            std::string::npos)
      << r.output;

  // Each binding of the kind the host binds: a texel buffer where it binds a
  // storage buffer, and the other way round.
  const std::string lights = "layout(binding = SHADE_BINDING_LBUF) uniform usamplerBuffer lbuf_texels;";
  const struct {
    const char* declaration;
    const char* use;
    const char* error;
  } kinds[] = {{"layout(binding = SHADE_BINDING_IMAGE) uniform usamplerBuffer image_texels;",
                "image[p] = texelFetch(image_texels, int(p)).x;",
                "'image_texels' at binding 10 is a texel buffer, the host binds a storage buffer there"},
               {"layout(std430, binding = SHADE_BINDING_TRIS) readonly buffer T2 { uint t2[]; };", "image[p] = t2[p];",
                "'T2' at binding 1 is a storage buffer, the host binds a texel buffer (usamplerBuffer) there"}};
  for (const auto& k : kinds) {
    edit(lights, lights + "\n" + k.declaration);
    text = slurp(kernels / "shade.comp");
    text.replace(text.find(kStore), std::strlen(kStore), k.use);
    std::ofstream(kernels / "shade.comp") << text;
    r = render("", out);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find(k.error), std::string::npos) << r.output;
  }

  edit("layout(local_size_x = SHADE_GROUP_SIZE) in;", "layout(local_size_x = 32) in;");
  r = render("", out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("local_size 32 x 1 x 1 does not match the host's groups of 64 x 1 x 1"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  Outcome none = run("render " VKSCAN_SCENES "/showcase.json -o " + out + " --shaders " + dir.string());
  EXPECT_NE(none.output.find("holds none of the kernels"), std::string::npos) << none.output;
}

TEST_F(Shaders, WatchRendersAgainAndKeepsTheLastGoodPicture) {
  use_kernel("tiles.comp");
  edit(kStore, kStore);
  const std::string log = (dir / "watch.log").string();
  std::string cmd = "timeout 120 " VKSCAN_EXE " render " VKSCAN_SCENES "/showcase.json --width 160 --height 90 -o " +
                    out + " --shaders " + kernels.string() + " --watch > " + log + " 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  int pid = 0;
  ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
  pclose(p);
  auto wait_for = [&](const std::string& text) {
    for (int i = 0; i < 600; ++i) {
      if (slurp(log).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  };
  EXPECT_TRUE(wait_for("frame 1: ")) << slurp(log);
  const std::string first = slurp(out), first_png = (dir / "first.png").string();
  std::ofstream(first_png, std::ios::binary) << first;
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a new modification time
  edit(kStore, "image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap)) oops;");
  EXPECT_TRUE(wait_for("frame 2 failed")) << slurp(log);
  EXPECT_EQ(slurp(out), first);  // the last good picture stays
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  edit(kStore, "image[p] = pack_srgb8(tone_map(c * vec3(0, 0, 1), pc.exposure, pc.tonemap));");
  EXPECT_TRUE(wait_for("frame 3: ")) << slurp(log);
  EXPECT_EQ(mean_shaded_rgb(out, first_png).x, 0.0);
  std::system(("kill " + std::to_string(pid)).c_str());
}

}  // namespace
}  // namespace vks
