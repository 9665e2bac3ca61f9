// Real messy files (Debian's assimp-testmodels) and hostile polygons: each file
// renders correctly or fails with one message naming it, and none crashes or
// hangs; concave polygons are ear-clipped with their ids still in place.
#include <gtest/gtest.h>

#include <cmath>

#include <stb/stb_image.h>

#include "cli_support.h"
#include "reference/cpu_reference.h"
#include "support.h"
#include "vk/check.h"

namespace vks {
namespace {

#define OBJS "/usr/share/assimp/models/OBJ/"
#define GLTFS "/usr/share/assimp/models/glTF2/"

class Messy : public Cli {
 protected:
  void SetUp() override {
    if (!fs::exists(OBJS)) GTEST_SKIP() << "assimp-testmodels is not installed";
    Cli::SetUp();
  }
  Outcome render(const std::string& file, const std::string& png, const std::string& extra = "") {
    return run("render " + file + " -o " + png + " --width 160 --height 120 --backend cpu " + extra, "timeout 120 env");
  }
};

TEST_F(Messy, EveryCorpusFileRendersOrFailsWithItsName) {
  int rendered = 0, refused = 0;
  std::vector<std::string> files;
  for (auto& e : fs::directory_iterator(OBJS))
    if (e.path().extension() == ".obj") files.push_back(e.path().string());
  for (const char* f : {"IndexOutOfRange/IndexOutOfRange.gltf", "IndexOutOfRange/AllIndicesOutOfRange.gltf",
                        "MissingBin/BoxTextured.gltf", "SchemaFailures/sceneWrongType.gltf",
                        "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "RecursiveNodes/RecursiveNodes.gltf",
                        "TestNoRootNode/NoScene.gltf", "IncorrectVertexArrays/Cube.gltf", "wrongTypes/badArray.gltf",
                        "wrongTypes/badNumber.gltf", "BoxBadNormals-glTF-Binary/BoxBadNormals.glb"})
    files.push_back(GLTFS + std::string(f));
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    fs::remove(out);
    Outcome r = render(f, out);
    ASSERT_TRUE(r.code == 0 || r.code == 1) << "exit " << r.code << " (a crash, a hang or a bad option)\n" << r.output;
    if (r.code == 0) {
      ++rendered;
      EXPECT_TRUE(fs::exists(out));
    } else {
      ++refused;
      EXPECT_NE(r.output.find("vkscan: error: " + f), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(out));
    }
  }
  EXPECT_GE(rendered, 20);
  EXPECT_GE(refused, 5);
}

// The same box as UTF-16 with a byte order mark and without a final line
// ending: the same picture.
TEST_F(Messy, VariantsOfTheBoxLookTheSame) {
  const std::string box = (dir / "box.png").string();
  ASSERT_EQ(render(OBJS "box.obj", box).code, 0);
  for (const char* f : {"box_UTF16BE.obj", "box_without_lineending.obj"}) {
    SCOPED_TRACE(f);
    Outcome r = render(OBJS + std::string(f), out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(run("diff " + box + " " + out).code, 0);
  }
}

TEST_F(Messy, ObjLinesPointsAndWindowsPaths) {
  Outcome r = render(OBJS "testline.obj", out, "--stats --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("\"line_segments\":0"), std::string::npos) << r.output;
  r = render(OBJS "testpoints.obj", out, "--stats --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"points_in\":24,\"points_drawn\":24"), std::string::npos) << r.output;
  r = render(OBJS "spider.obj", out);  // map_Kd .\wal67ar_small.jpg
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning: map_Kd"), std::string::npos) << r.output;
  r = render(OBJS "number_formats.obj", out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("number_formats.obj:11: '3.1+e2' is not a number"), std::string::npos) << r.output;
  // Vertices and no elements: a point cloud, every vertex a point.
  r = render(OBJS "point_cloud.obj", out, "--stats --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("\"points_in\":0"), std::string::npos) << r.output;
  fs::remove(out);
  expect_error(write("empty.obj", ""), "empty.obj: nothing to draw");
  expect_error(write("short.obj", "v 0 0 0\nv 1 0 0\nl 1\n"), "short.obj:3: a line needs at least 2 vertices");
  expect_error(write("far.obj", "v 0 0 0\np 2\n"), "far.obj:2: index 2 in '2' is out of range");
  // Found by the fuzzer: tinyobj read "2/2/  3/3/1" as normal 3 of 1 (a heap overflow behind it).
  expect_error(write("slash.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/  3/1/1\n"),
               "slash.obj:6: bad vertex reference '2/1/' (ends in '/')");
}

TEST_F(Messy, CtrlCStopsARadiositySolveCleanly) {
  const fs::path progress = dir / "progress";
  fs::create_directories(progress);
  // Interrupted once the first progress image exists, so that the solve is surely shooting.
  const std::string cmd =
      "(" VKSCAN_EXE " radiosity " VKSCAN_SCENES "/cornell.json -o " + out +
      " --backend cpu --hemicube 64 --max-patch-area 2000 --tolerance 0.000001 --max-shots 100000000"
      " --progress " +
      progress.string() +
      " --progress-every 5 --width 48 --height 48 & pid=$!;"
      " for i in $(seq 600); do [ -e " +
      (progress / "shot_000005.png").string() + " ] && break; sleep 0.1; done; kill -INT $pid; wait $pid)";
  Outcome r = run_shell(cmd);
  EXPECT_EQ(r.code, 130) << r.output;
  EXPECT_NE(r.output.find("interrupted after"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  int images = 0;
  for (auto& e : fs::directory_iterator(progress)) {
    EXPECT_EQ(e.path().extension(), ".png") << e.path();  // no temporary file left behind
    int w = 0, h = 0, n = 0;
    EXPECT_TRUE(stbi_info(e.path().string().c_str(), &w, &h, &n)) << e.path();
    ++images;
  }
  EXPECT_GT(images, 0);
}

// A concave polygon: the triangles cover exactly the pixel centres inside it
// (the even-odd rule on the outline), k - 2 of them, all with the polygon's face.
TEST(EarClipping, ConcavePolygonsCoverExactlyTheirInside) {
  Mesh star;
  std::vector<unsigned> poly;
  for (int i = 0; i < 14; ++i) {
    double a = 2 * M_PI * i / 14, r = i % 2 ? 0.35 : 0.95;
    star.positions.push_back(glm::vec3(float(r * std::cos(a)), float(r * std::sin(a)), 0.0f));
    poly.push_back(unsigned(i));
  }
  add_polygon(star, poly);
  Mesh ring;  // the corpus's kind: an outline that walks into a hole and back along a bridge
  std::vector<unsigned> rpoly;
  for (int i = 0; i <= 16; ++i) rpoly.push_back(unsigned(i % 16));
  for (int i = 16; i >= 0; --i) rpoly.push_back(unsigned(16 + i % 16));
  for (int i = 0; i < 16; ++i) {
    double a = 2 * M_PI * i / 16;
    ring.positions.push_back(glm::vec3(float(0.9 * std::cos(a)), float(0.9 * std::sin(a)), 0.0f));
  }
  for (int i = 0; i < 16; ++i) {
    double a = 2 * M_PI * i / 16;
    ring.positions.push_back(glm::vec3(float(0.5 * std::cos(a)), float(0.5 * std::sin(a)), 0.0f));
  }
  add_polygon(ring, rpoly);
  for (Mesh* m : {&star, &ring}) {
    const std::vector<unsigned>& outline = m == &star ? poly : rpoly;
    EXPECT_EQ(m->triangles.size(), outline.size() - 2);
    EXPECT_EQ(m->face_count, 1u);
    FrameSettings s;
    s.width = s.height = 200;
    s.camera.projection = Projection::parallel;
    s.camera.eye = {0, 0, 5}, s.camera.target = {0, 0, 0};
    s.camera.window = {2, 2}, s.camera.near = 1, s.camera.far = 10;
    s.cull = Cull::none;
    std::vector<uint32_t> cover = coverage_count(build_frame({*m}, s));
    int wrong = 0, inside_count = 0;
    for (int y = 0; y < 200; ++y)
      for (int x = 0; x < 200; ++x) {
        glm::dvec2 p(-1 + (x + 0.5) / 100, 1 - (y + 0.5) / 100);
        bool inside = false;
        double nearest = 1e9;
        for (size_t i = 0; i < outline.size(); ++i) {
          glm::dvec2 a(m->positions[outline[i]]), b(m->positions[outline[(i + 1) % outline.size()]]);
          if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
          glm::dvec2 d = b - a;
          double t = glm::dot(d, d) > 0 ? std::clamp(glm::dot(p - a, d) / glm::dot(d, d), 0.0, 1.0) : 0.0;
          nearest = std::min(nearest, glm::length(p - (a + t * d)));
        }
        if (nearest < 0.011) continue;  // within a pixel of the outline: either is right
        inside_count += inside;
        wrong += int(cover[y * 200 + x]) != (inside ? 1 : 0);
      }
    EXPECT_GT(inside_count, 3000);
    EXPECT_EQ(wrong, 0);
  }
}

// How a lost device or exhausted memory reaches the user: every Vulkan call
// goes through VK_CHECK, whose exception main() prints as one line with exit 1.
// (lavapipe cannot be made to lose its device; this checks the message.)
TEST(VulkanErrors, NameTheCallTheResultAndWhatToDo) {
  for (auto [r, words] :
       {std::pair{VK_ERROR_DEVICE_LOST, "vkQueueSubmit failed: VK_ERROR_DEVICE_LOST (the GPU stopped responding)"},
        std::pair{VK_ERROR_OUT_OF_DEVICE_MEMORY,
                  "vkQueueSubmit failed: VK_ERROR_OUT_OF_DEVICE_MEMORY (try a smaller image or scene)"}}) {
    try {
      throw_vk(r, "vkQueueSubmit", "context.cpp", 42);
      ADD_FAILURE() << "no exception";
    } catch (const VulkanError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("context.cpp:42: ") + words);
      EXPECT_EQ(e.result, r);
    }
  }
}

}  // namespace
}  // namespace vks
