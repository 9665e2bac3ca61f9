// Texture files as users bring them: PNG (8- and 16-bit) and JPEG through
// stb_image, decoded from sRGB, OBJ's map_Kd with its upward v, sizes that
// are not powers of two, the shadow-map AOV, and one clear message with a
// non-zero exit for every bad file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include <stb/stb_image.h>
// The JPEG writer, for a texture file to read (vkscan itself writes PNGs by util/png.cpp).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include "cli_support.h"
#include "util/image_io.h"
#include "support.h"

namespace vks {
namespace {

// A scene that shows `material` on a plane of side n seen 1:1 (one pixel per
// unit, the image's top row at the plane's t = 0) under ambient light 1.
std::string plane_scene(int n, const std::string& material, const std::string& extra_render = "") {
  const std::string s = std::to_string(n), h = std::to_string(n / 2.0);
  return R"({ "camera": { "projection": "parallel", "eye": [)" + h + "," + h + R"(, 10], "target": [)" + h + "," + h +
         R"(, 0], "window": [)" + s + "," + s + R"(], "near": 1, "far": 20 },
    "image": { "width": )" +
         s + R"(, "height": )" + s + R"( },
    "render": { "shadows": false )" +
         extra_render + R"( },
    "materials": { "m": )" +
         material + R"( },
    "lights": [ { "type": "ambient", "intensity": 1 } ],
    "objects": [ { "prototype": "plane", "size": [)" +
         s + "," + s + R"(], "material": "m",
                   "transform": [ { "rotate": { "axis": [1, 0, 0], "degrees": 90 } },
                                  { "translate": [)" +
         h + "," + h + R"(, 0] } ] } ] })";
}

struct Png {
  int width = 0, height = 0;
  std::vector<uint32_t> rgba;
};
Png read_png(const std::string& path) {
  Png im;
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &im.width, &im.height, &n, 4);
  if (!data) return im;
  im.rgba.resize(size_t(im.width) * im.height);
  std::memcpy(im.rgba.data(), data, im.rgba.size() * 4);
  stbi_image_free(data);
  return im;
}

std::vector<uint32_t> pattern(int w, int h) {
  std::vector<uint32_t> px(size_t(w) * h);
  for (int i = 0; i < w * h; ++i)
    px[i] = uint32_t(17 * i % 256) | uint32_t(91 * i % 256) << 8 | uint32_t(200 - i % 200) << 16 | 255u << 24;
  return px;
}

TEST_F(Cli, PngTexturesComeBackTexelForTexelOnBothBackends) {
  for (int n : {8, 5}) {  // 5: not a power of two
    std::vector<uint32_t> tex = pattern(n, n);
    write_png((dir / "tex.png").string(), n, n, tex);
    std::string scene = write("s.json", plane_scene(n, R"({ "ka": 1, "kd": 0, "ks": 0, "texture": "tex.png" })"));
    for (const char* backend : {"cpu", "gpu"}) {
      Outcome r = run("render " + scene + " -o " + out + " --backend " + backend);
      if (std::string(backend) == "gpu" && !test::shared_gpu().gpu && !test::in_ci()) continue;
      ASSERT_EQ(r.code, 0) << r.output;
      Png im = read_png(out);
      ASSERT_EQ(im.width, n);
      int wrong = 0;
      for (int p = 0; p < n * n; ++p) wrong += (im.rgba[p] & 0xffffffu) != (tex[p] & 0xffffffu);
      EXPECT_EQ(wrong, 0) << backend << " n " << n;
    }
  }
}

// A 16-bit greyscale PNG (stb writes only 8 bits): stored zlib blocks, CRCs by hand.
void write_png16(const std::string& path, int w, int h, const std::vector<uint16_t>& v) {
  auto crc = [](const std::string& bytes) {
    uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
  };
  auto be32 = [](uint32_t x) { return std::string{char(x >> 24), char(x >> 16), char(x >> 8), char(x)}; };
  auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(uint32_t(data.size())) + type + data + be32(crc(type + data));
  };
  std::string raw;
  for (int y = 0; y < h; ++y) {
    raw += '\0';  // filter: none
    for (int x = 0; x < w; ++x) raw += char(v[y * w + x] >> 8), raw += char(v[y * w + x] & 255);
  }
  uint32_t a = 1, b = 0;  // Adler-32
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  std::string z = "\x78\x01";
  for (size_t at = 0; at < raw.size(); at += 65535) {
    uint16_t n = uint16_t(std::min<size_t>(65535, raw.size() - at));
    z += char(at + n == raw.size()), z += char(n & 255), z += char(n >> 8), z += char(~n & 255),
        z += char((~n >> 8) & 255);
    z += raw.substr(at, n);
  }
  z += be32((b << 16) | a);
  std::string ihdr = be32(uint32_t(w)) + be32(uint32_t(h)) + std::string{16, 0, 0, 0, 0};
  std::ofstream(path, std::ios::binary) << "\x89PNG\r\n\x1a\n" + chunk("IHDR", ihdr) + chunk("IDAT", z) +
                                               chunk("IEND", "");
}

TEST_F(Cli, SixteenBitHeightMapsKeepTheirPrecision) {
  // A ramp of 1/65535 per texel over 64 texels: an 8-bit map could not hold
  // it at all. Bumped by scale 4000 on a side of 64, the normal tilts by
  // atan(4000 * 64 / 65535 / 64) towards -x.
  std::vector<uint16_t> ramp(64 * 4);
  for (int i = 0; i < 64 * 4; ++i) ramp[i] = uint16_t(i % 64);
  write_png16((dir / "h.png").string(), 64, 4, ramp);
  std::string scene =
      write("s.json", plane_scene(64, R"({ "bump": { "map": "h.png", "scale": 4000, "address": "clamp" } })"));
  const std::string normals = (dir / "n.pfm").string();
  Outcome r = run("render " + scene + " -o " + out + " --backend cpu --aov normal=" + normals);
  ASSERT_EQ(r.code, 0) << r.output;
  PfmImage n = read_pfm(normals);
  const float want = std::atan(4000.0f / 65535.0f);
  const float* px = &n.pixels[(32 * 64 + 32) * 3];
  EXPECT_NEAR(std::atan2(-px[0], px[2]), want, 1e-4f);
}

TEST_F(Cli, JpegTexturesLoad) {
  std::vector<uint8_t> grey(16 * 16 * 3, 128);
  ASSERT_TRUE(stbi_write_jpg((dir / "tex.jpg").string().c_str(), 16, 16, 3, grey.data(), 95));
  std::string scene = write("s.json", plane_scene(16, R"({ "ka": 1, "kd": 0, "ks": 0, "texture": "tex.jpg" })"));
  Outcome r = run("render " + scene + " -o " + out + " --backend cpu");
  ASSERT_EQ(r.code, 0) << r.output;
  Png im = read_png(out);
  for (uint32_t px : im.rgba) EXPECT_NEAR(int(px & 255), 128, 2);
}

TEST_F(Cli, ObjMapKdFlipsV) {
  // vt (0, 0) is the image's bottom-left in OBJ: the quad's top-left corner
  // (v = 1) must show the PNG's first row.
  std::vector<uint32_t> tex = pattern(2, 2);
  write_png((dir / "tex.png").string(), 2, 2, tex);
  write("m.mtl", "newmtl t\nKa 1 1 1\nKd 0 0 0\nKs 0 0 0\nmap_Kd tex.png\n");
  write("q.obj",
        "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl t\n"
        "f 1/1 2/2 3/3 4/4\n");
  std::string scene = write("s.json", R"({ "camera": { "projection": "parallel", "eye": [1, 1, 5], "target": [1, 1, 0],
      "window": [2, 2], "near": 1, "far": 10 }, "image": { "width": 2, "height": 2 },
      "lights": [ { "type": "ambient", "intensity": 1 } ], "objects": [ { "mesh": "q.obj" } ] })");
  Outcome r = run("render " + scene + " -o " + out + " --backend cpu");
  ASSERT_EQ(r.code, 0) << r.output;
  Png im = read_png(out);
  for (int p = 0; p < 4; ++p) EXPECT_EQ(im.rgba[p] & 0xffffffu, tex[p] & 0xffffffu) << p;
}

TEST_F(Cli, ObjMapBumpTiltsTheNormal) {
  // A ramp of bytes 0..255 across 256 texels, -bm 100 (hundredths: b = 1) on a quad of side 2:
  // the normal tilts towards -x by atan((256/255) / 2).
  std::vector<uint32_t> ramp(256 * 4);
  for (int i = 0; i < 256 * 4; ++i) ramp[i] = uint32_t(i % 256) * 0x010101u | 0xff000000u;
  write_png((dir / "ramp.png").string(), 256, 4, ramp);
  write("m.mtl", "newmtl b\nKd 0.8 0.8 0.8\nmap_bump -bm 100 ramp.png\n");
  std::string obj = write("q.obj",
                          "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                          "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl b\nf 1/1 2/2 3/3 4/4\n");
  const std::string n = (dir / "n.pfm").string();
  Outcome r = run("render " + obj + " -o " + out + " --backend cpu --width 64 --height 64 --aov normal=" + n +
                  " --projection parallel --eye 0,0,5 --target 0,0,0 --window 2,2");
  ASSERT_EQ(r.code, 0) << r.output;
  PfmImage im = read_pfm(n);
  const float* px = &im.pixels[(32 * 64 + 32) * 3];
  EXPECT_NEAR(std::atan2(-px[0], px[2]), std::atan(256.0f / 255.0f / 2.0f), 1e-3f);
}

TEST_F(Cli, MissingMtlMapsAreAWarning) {
  write("m.mtl", "newmtl t\nKd 1 0 0\nmap_Kd nowhere.png\n");
  write("q.obj", "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 2 0\nusemtl t\nf 1 2 3\n");
  Outcome r = run("render " + (dir / "q.obj").string() + " -o " + out + " --backend cpu");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: map_Kd nowhere.png"), std::string::npos) << r.output;
}

TEST_F(Cli, BadTexturesFailWithTheFileAndJsonPath) {
  std::string scene = write("s.json", plane_scene(8, R"({ "texture": "missing.png" })"));
  expect_error(scene + " --backend cpu", "/materials/m/texture: " + (dir / "missing.png").string() + ": cannot open");
  write("bad.png", "\x89PNG\r\n\x1a\n this is not a PNG at all");
  scene = write("s.json", plane_scene(8, R"({ "texture": "bad.png" })"));
  expect_error(scene + " --backend cpu", "bad.png: cannot decode the image");
  // Only PNG and JPEG are read: a PNM file (whose header stb's parser would
  // overflow on) is refused as any other unknown type.
  write("p.ppm", "P6\n2 2\n255\n" + std::string(12, '\x7f'));
  scene = write("s.json", plane_scene(8, R"({ "texture": "p.ppm" })"));
  expect_error(scene + " --backend cpu", "p.ppm: cannot decode the image");
  write_png((dir / "wide.png").string(), 16385, 1, std::vector<uint32_t>(16385, 0xff808080u));
  scene = write("s.json", plane_scene(8, R"({ "texture": "wide.png" })"));
  expect_error(scene + " --backend cpu", "the texture is 16385 x 1 texels; at most 16384 per side");
  scene = write("s.json", plane_scene(8, R"({ "procedural": { "type": "zebra" } })"));
  expect_error(scene + " --backend cpu", "/materials/m/procedural/type: 'zebra' is not one of checker, wood, marble");
  scene = write("s.json", plane_scene(8, R"({ "texture": { "map": "wide.png", "address": "mirror" } })"));
  expect_error(scene + " --backend cpu", "/materials/m/texture/address: 'mirror' is not one of repeat, clamp");
  scene = write("s.json", plane_scene(8, R"({ "bump": { "map": "wide.png", "scal": 2 } })"));
  expect_error(scene + " --backend cpu", "/materials/m/bump/scal: unknown key");
  scene = write("s.json", plane_scene(8, R"({ "texture": "wide.png", "procedural": { "type": "wood" } })"));
  expect_error(scene + " --backend cpu", "texture and procedural both replace Od");
  scene = write("s.json", plane_scene(8, "{}", R"(, "texture_filter": "bicubic")"));
  expect_error(scene + " --backend cpu", "/render/texture_filter: 'bicubic' is not one of trilinear, anisotropic");
}

TEST_F(Cli, ShadowAovShowsTheLightsMaps) {
  std::string scene = write("s.json", R"({ "render": { "shadow_resolution": 64 },
      "lights": [ { "type": "ambient", "intensity": 0.2 },
                  { "type": "point", "position": [0, 3, 0] },
                  { "type": "directional", "direction": [0, -1, 0] } ],
      "objects": [ { "prototype": "plane", "size": [4, 4] },
                   { "prototype": "cube", "size": 1, "transform": [ { "translate": [0, 1, 0] } ] } ] })");
  const std::string map = (dir / "shadow.png").string();
  for (const char* backend : {"cpu", "gpu"}) {
    if (std::string(backend) == "gpu" && !test::shared_gpu().gpu && !test::in_ci()) continue;
    Outcome r = run("render " + scene + " -o " + out + " --backend " + backend + " --aov shadow=" + map);
    ASSERT_EQ(r.code, 0) << r.output;
    Png im = read_png(map);
    EXPECT_EQ(im.height, 32);     // point lights' faces get half the resolution
    EXPECT_EQ(im.width, 6 * 32);  // the six faces side by side
    r = run("render " + scene + " -o " + out + " --backend " + backend + " --aov shadow:2=" + map);
    ASSERT_EQ(r.code, 0) << r.output;
    im = read_png(map);
    ASSERT_EQ(im.width, 64);
    // Seen from above, the cube's top is nearer the light than the floor: brighter.
    EXPECT_GT(im.rgba[32 * 64 + 32] & 255u, im.rgba[2 * 64 + 2] & 255u);
  }
  fs::remove(out);
  expect_error(scene + " --aov shadow:0=" + map, "light 0 casts no shadows");
  expect_error(scene + " --aov shadow:7=" + map, "the scene has 3 lights");
  expect_error(scene + " --shadows off --aov shadow=" + map, "no light casts shadows");
  expect_error(scene + " --aov shadows=" + map, "unknown AOV");
}

}  // namespace
}  // namespace vks
