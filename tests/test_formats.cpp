// The mesh formats Assimp reads: one cube written as ASCII and binary PLY,
// ASCII and binary STL, OFF and OBJ renders to the same triangle ids and
// image; real files of each format from Debian's assimp-testmodels render
// with the default camera; a PLY of vertices alone is a point cloud; broken
// files get one message naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>

#include <cstring>
#include <fstream>
#include <set>

#include <glm/glm.hpp>
#include <stb/stb_image.h>

#include "cli_support.h"
#include "util/image_io.h"

namespace vks {
namespace {

#define MODELS "/usr/share/assimp/models/"

// A unit cube: 8 corners, 12 triangles counter-clockwise seen from outside.
const float kCorners[8][3] = {{-0.5f, -0.5f, -0.5f}, {0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, -0.5f}, {-0.5f, 0.5f, -0.5f},
                              {-0.5f, -0.5f, 0.5f},  {0.5f, -0.5f, 0.5f},  {0.5f, 0.5f, 0.5f},  {-0.5f, 0.5f, 0.5f}};
const int kTriangles[12][3] = {{4, 5, 6}, {4, 6, 7}, {1, 0, 3}, {1, 3, 2}, {5, 1, 2}, {5, 2, 6},
                               {0, 4, 7}, {0, 7, 3}, {7, 6, 2}, {7, 2, 3}, {0, 1, 5}, {0, 5, 4}};

glm::vec3 corner(int i) { return {kCorners[i][0], kCorners[i][1], kCorners[i][2]}; }
glm::vec3 normal_of(const int* t) {
  return glm::normalize(glm::cross(corner(t[1]) - corner(t[0]), corner(t[2]) - corner(t[0])));
}

std::string numbers(glm::vec3 v) { return std::to_string(v.x) + " " + std::to_string(v.y) + " " + std::to_string(v.z); }

class Formats : public Cli {
 protected:
  void SetUp() override {
    if (!fs::exists(MODELS)) GTEST_SKIP() << "assimp-testmodels is not installed";
    Cli::SetUp();
  }
  void write_bytes(const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  }
  template <class T>
  static void put(std::string& out, T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void write_cubes() {
    std::string obj, off = "OFF\n8 12 0\n",
                     ply =
                         "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 12\n"
                         "property list uchar int vertex_indices\nend_header\n";
    std::string binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
        "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 8; ++i) {
      obj += "v " + numbers(corner(i)) + "\n", off += numbers(corner(i)) + "\n", ply += numbers(corner(i)) + "\n";
      for (float c : kCorners[i]) put(binary, c);
    }
    std::string stl = "solid cube\n", stl_binary(80, ' ');
    put(stl_binary, uint32_t(12));
    for (const int* t : kTriangles) {
      obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
      off += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
      ply += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
      put(binary, uint8_t(3));
      for (int k = 0; k < 3; ++k) put(binary, int32_t(t[k]));
      stl += " facet normal " + numbers(normal_of(t)) + "\n  outer loop\n";
      for (int k = 0; k < 3; ++k) stl += "   vertex " + numbers(corner(t[k])) + "\n";
      stl += "  endloop\n endfacet\n";
      const glm::vec3 n = normal_of(t);
      for (float c : {n.x, n.y, n.z}) put(stl_binary, c);
      for (int k = 0; k < 3; ++k)
        for (float c : kCorners[t[k]]) put(stl_binary, c);
      put(stl_binary, uint16_t(0));
    }
    stl += "endsolid cube\n";
    write("cube.obj", obj), write("cube.off", off), write("cube.ply", ply), write("cube.stl", stl);
    write_bytes("cube_binary.ply", binary), write_bytes("cube_binary.stl", stl_binary);
  }
  // `vkscan render FILE --stats --json`: its exit code and the JSON line.
  Outcome stats(const std::string& file, const std::string& extra = "") {
    return run("render " + file + " --width 160 --height 120 --stats --json -o " + (dir / "s.png").string() + extra);
  }
  static long long field(const std::string& json, const std::string& key) {
    const size_t at = json.find("\"" + key + "\":");
    return at == std::string::npos ? -1 : std::atoll(json.c_str() + at + key.size() + 3);
  }
};

TEST_F(Formats, OneCubeInEveryFormatGivesTheSameIdsAndImage) {
  write_cubes();
  const std::string view = " --width 96 --height 72 --eye 1.6,1.2,2.2 --target 0,0,0 --fovy 40";
  auto render = [&](const std::string& name) {
    Outcome r = run("render " + (dir / name).string() + view + " -o " + (dir / (name + ".png")).string() +
                    " --aov ids=" + (dir / (name + ".ids.pfm")).string());
    EXPECT_EQ(r.code, 0) << name << "\n" << r.output;
  };
  render("cube.obj");
  const std::vector<float> ids = read_pfm((dir / "cube.obj.ids.pfm").string()).pixels;
  // Ids follow the file's face order: the eye sees the +z (1, 2), +x (5, 6) and +y (9, 10) faces.
  const std::set<float> seen(ids.begin(), ids.end());
  EXPECT_EQ(seen, (std::set<float>{0, 1, 2, 5, 6, 9, 10}));
  for (const char* name : {"cube.ply", "cube_binary.ply", "cube.stl", "cube_binary.stl", "cube.off"}) {
    SCOPED_TRACE(name);
    render(name);
    EXPECT_EQ(read_pfm((dir / (std::string(name) + ".ids.pfm")).string()).pixels, ids);
    Outcome d = run("diff " + (dir / (std::string(name) + ".png")).string() + " " + (dir / "cube.obj.png").string());
    EXPECT_EQ(d.code, 0) << d.output;
  }
}

TEST_F(Formats, RealFilesOfEachFormatRenderWithTheDefaultCamera) {
  const std::pair<const char*, long long> files[] = {{"PLY/Wuson.ply", 500},
                                                     {"PLY/cube_binary.ply", 3000},
                                                     {"STL/Spider_binary.stl", 500},
                                                     {"STL/Spider_ascii.stl", 500},
                                                     {"OFF/Wuson.off", 500},
                                                     {"Collada/COLLADA.dae", 500},
                                                     {"3DS/cube_with_diffuse_texture.3DS", 3000},
                                                     {"FBX/box.fbx", 1000}};
  for (auto [file, pixels] : files) {
    SCOPED_TRACE(file);
    Outcome r = stats(std::string(MODELS) + file);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_GT(field(r.output, "triangles_in"), 0);
    EXPECT_GT(field(r.output, "pixels_covered"), pixels) << r.output;  // framed by the default camera
  }
  // The same figure as PLY, STL and OFF: the same triangles, framed alike.
  const long long ply = field(stats(MODELS "PLY/Wuson.ply").output, "pixels_covered");
  EXPECT_EQ(field(stats(MODELS "OFF/Wuson.off").output, "pixels_covered"), ply);
}

TEST_F(Formats, APlyOfVerticesAloneIsAPointCloud) {
  // Four points with byte colors (white, magenta, yellow, cyan) and no faces:
  // each a 3 x 3 square in exactly its color (sRGB bytes in, the same bytes out).
  const std::string png = (dir / "points.png").string();
  Outcome r = run(std::string("render " MODELS "PLY/points.ply --width 64 --height 48 --point-size 3 -o ") + png);
  ASSERT_EQ(r.code, 0) << r.output;
  int w = 0, h = 0, c = 0;
  unsigned char* px = stbi_load(png.c_str(), &w, &h, &c, 3);
  ASSERT_TRUE(px);
  const unsigned char colors[4][3] = {{255, 255, 255}, {255, 0, 255}, {255, 255, 0}, {0, 255, 255}};
  int lit = 0, seen = 0;
  for (int i = 0; i < w * h; ++i) {
    if (std::memcmp(px + 3 * i, px, 3) == 0) continue;  // the corner's background
    ++lit;
    for (int k = 0; k < 4; ++k)
      if (std::memcmp(px + 3 * i, colors[k], 3) == 0) seen |= 1 << k;
    EXPECT_TRUE(std::any_of(std::begin(colors), std::end(colors),
                            [&](const unsigned char* k) { return std::memcmp(px + 3 * i, k, 3) == 0; }))
        << "pixel " << i;
  }
  stbi_image_free(px);
  EXPECT_GE(std::popcount(unsigned(seen)), 3) << "the points' colors (the default camera puts two on one spot)";
  EXPECT_GE(lit, 3 * 9);  // two of the four may overlap
  EXPECT_LE(lit, 4 * 9);
}

TEST_F(Formats, BrokenFilesGetOneMessageNamingTheFile) {
  const std::pair<const char*, const char*> cases[] = {
      {"invalid/empty.ply", "empty"},
      {"invalid/empty.off", "File is empty"},
      {"invalid/empty.3ds", "empty"},
      {"invalid/OutOfMemory.off", "its header claims 353535235364 elements, more than its 309 bytes hold"},
      {"PLY/pond.0.ply", "the file ends before its 70051 vertex elements"},  // truncated
      {"Collada/cameras.dae", "cameras.dae: "},
  };
  for (auto [file, message] : cases) {
    SCOPED_TRACE(file);
    expect_error(std::string(MODELS) + file, std::string(MODELS) + file + ": ");
    expect_error(std::string(MODELS) + file, message);
  }
  // A malformed line: the file and the line.
  expect_error(MODELS "OFF/invalid.off", "invalid.off:6: a face needs a vertex count k >= 1 and k vertex indices");
}

}  // namespace
}  // namespace vks
