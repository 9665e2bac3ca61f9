// `vkscan render` as a user scripts it: outputs, AOVs, both backends, and one
// clear message with a non-zero exit (and no output file) for bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "scene/scene.h"
#include "util/image_io.h"
#include "support.h"

namespace vks {
namespace {

const char* kQuad = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n";

TEST_F(Cli, RendersWithAovsOnBothBackends) {
  std::string obj = write("quad.obj", kQuad);
  for (const char* backend : {"cpu", "gpu"}) {
    if (std::string(backend) == "gpu" && !test::shared_gpu().gpu) {
      if (test::in_ci()) FAIL() << "CI=true and no Vulkan device";
      continue;
    }
    std::string ids = (dir / (std::string(backend) + "_ids.pfm")).string();
    std::string depth = (dir / (std::string(backend) + "_depth.pfm")).string();
    Outcome r = run("render " + obj + " -o " + out + " --width 64 --height 32 --backend " + backend +
                    " --aov ids=" + ids + " --aov depth=" + depth + " --stats");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out));
    EXPECT_NE(r.output.find("triangles in      2"), std::string::npos) << r.output;
    PfmImage id = read_pfm(ids), z = read_pfm(depth);
    ASSERT_EQ(id.width, 64);
    ASSERT_EQ(id.height, 32);
    // The default camera frames the quad: its middle is covered, by ids 1 and 2 only.
    size_t covered = 0;
    for (size_t p = 0; p < id.pixels.size(); ++p) {
      EXPECT_TRUE(id.pixels[p] == 0 || id.pixels[p] == 1 || id.pixels[p] == 2);
      covered += id.pixels[p] != 0;
      EXPECT_EQ(id.pixels[p] != 0, z.pixels[p] > 0) << "depth 0 exactly where nothing was drawn";
    }
    EXPECT_GT(covered, 200u);
    EXPECT_NE(id.pixels[16 * 64 + 32], 0.0f);
    fs::remove(out);
  }
  // Both backends produce the same ids.
  if (fs::exists(dir / "gpu_ids.pfm")) {
    EXPECT_EQ(read_pfm((dir / "gpu_ids.pfm").string()).pixels, read_pfm((dir / "cpu_ids.pfm").string()).pixels);
  }
}

// The object AOV: 1 + the index of the object a pixel shows (instance
// masks), the background 0; each object's pixels are exactly those whose
// triangle ids lie in its range.
TEST_F(Cli, ObjectAovNumbersTheObjectsInSceneOrder) {
  if (!test::shared_gpu().gpu && !test::in_ci()) GTEST_SKIP() << "no Vulkan device";
  const std::string scene = std::string(VKSCAN_SCENES) + "/showcase.json";
  const std::string ids = (dir / "ids.pfm").string(), objects = (dir / "objects.pfm").string();
  Outcome r = run("render " + scene + " -o " + (dir / "o.png").string() + " --width 192 --height 108 --aov ids=" + ids +
                  " --aov object=" + objects + " --aov object=" + (dir / "objects.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Scene s = load_scene(scene);
  uint32_t first = 1;
  std::vector<uint32_t> end_of;  // one past each object's last triangle id
  for (const Mesh& m : s.meshes) end_of.push_back(first += uint32_t(m.triangles.size()));
  PfmImage id = read_pfm(ids), object = read_pfm(objects);
  ASSERT_EQ(id.pixels.size(), object.pixels.size());
  std::vector<size_t> seen(s.meshes.size() + 1, 0);
  for (size_t p = 0; p < id.pixels.size(); ++p) {
    const uint32_t t = uint32_t(id.pixels[p]);
    uint32_t expected = 0;
    while (t != 0 && expected < end_of.size() && t >= end_of[expected]) ++expected;
    if (t != 0) ++expected;
    ASSERT_EQ(uint32_t(object.pixels[p]), expected) << "pixel " << p << ", triangle " << t;
    ++seen[expected];
  }
  size_t shown = 0;
  for (size_t k = 1; k < seen.size(); ++k) shown += seen[k] > 0;
  EXPECT_GE(shown, 4u) << "the showcase shows most of its objects";
  EXPECT_GT(seen[0], 0u) << "and background";
  EXPECT_TRUE(fs::exists(dir / "objects.png"));
}

// --stats reports the job's times beside the frame's stages: the scene's
// load, the Vulkan device, the compute pipelines (created only on the GPU
// backend), and the wall time of the whole render, which holds the others.
TEST_F(Cli, StatsReportTheJobsTimes) {
  const std::string obj = write("quad.obj", kQuad);
  for (const char* backend : {"cpu", "gpu"}) {
    const bool on_gpu = std::string(backend) == "gpu";
    if (on_gpu && !test::shared_gpu().gpu) {
      if (test::in_ci()) FAIL() << "CI=true and no Vulkan device";
      continue;
    }
    Outcome r =
        run("render " + obj + " -o " + out + " --width 64 --height 32 --backend " + backend + " --stats --json");
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    const nlohmann::json& ms = j.at("ms");
    for (const char* key : {"load", "device", "pipelines", "wall"}) EXPECT_GE(ms.at(key).get<double>(), 0.0) << key;
    EXPECT_GE(ms.at("wall").get<double>(),
              ms.at("load").get<double>() + ms.at("device").get<double>() + ms.at("pipelines").get<double>());
    if (on_gpu) {
      EXPECT_GE(j.at("pipelines").get<int>(), 2) << "at least the corners' kernel and a tile kernel";
      EXPECT_GT(ms.at("pipelines").get<double>(), 0.0);
    } else {
      EXPECT_EQ(j.at("pipelines").get<int>(), 0) << "the CPU reference creates none";
      EXPECT_EQ(ms.at("pipelines").get<double>(), 0.0);
    }
    fs::remove(out);
  }
}

TEST_F(Cli, PfmRowsAreStoredBottomToTop) {
  // A triangle in the top half only: the PFM's first stored row (the image's
  // bottom) must be background.
  std::string obj = write("top.obj", "v -1 0.2 0\nv 1 0.2 0\nv 0 1 0\nf 1 2 3\n");
  std::string ids = (dir / "ids.pfm").string();
  Outcome r = run("render " + obj + " -o " + out +
                  " --backend cpu --width 20 --height 20 --eye 0,0,3 "
                  "--target 0,0,0 --aov ids=" +
                  ids);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(ids, std::ios::binary);
  std::string magic;
  int w, h;
  double scale;
  in >> magic >> w >> h >> scale;
  in.get();
  std::vector<float> raw(size_t(w) * h);
  in.read(reinterpret_cast<char*>(raw.data()), raw.size() * 4);
  float first_rows = 0, last_rows = 0;
  for (int x = 0; x < w * 3; ++x) first_rows += raw[x], last_rows += raw[raw.size() - 1 - x];
  EXPECT_EQ(first_rows, 0.0f);
  EXPECT_EQ(magic, "Pf");
  EXPECT_LT(scale, 0.0) << "little endian";
  EXPECT_GT(std::count(raw.begin(), raw.end(), 1.0f), 10);
}

TEST_F(Cli, BadMeshFilesNameTheFileAndLine) {
  expect_error((dir / "missing.obj").string(), "missing.obj: cannot open");
  expect_error(write("num.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n"), "num.obj:2: 'abc' is not a number");
  expect_error(write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"), "nan.obj:3: non-finite");
  expect_error(write("inf.obj", "v 0 0 inf\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "inf.obj:1: non-finite");
  expect_error(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "range.obj:4: index 4");
  expect_error(write("neg.obj", "v 0 0 0\nv 1 0 0\nf -3 1 2\n"), "neg.obj:3: index -3");
  expect_error(write("short.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n"),
               "short.obj:5: a face needs at least 3 vertices");
  expect_error(write("short_v.obj", "v 0 0\n"), "short_v.obj:1: 'v' needs 3 numbers");
  expect_error(write("empty.obj", "# nothing\n"), "empty.obj: nothing to draw (no vertices)");
  expect_error(write("scene.xyz", "{}"), "unsupported scene type");
  expect_error(write("scene.fbx", "{}"), "scene.fbx: FBX-Parser");  // Assimp's own message, naming the file
}

TEST_F(Cli, BadFlagsNameTheFlag) {
  std::string obj = write("quad.obj", kQuad);
  expect_error(obj + " --width 0", "--width/--height must be positive");
  expect_error(obj + " --height -5", "--width/--height must be positive");
  expect_error(obj + " --width 100000 --backend cpu", "at most 16384");
  if (test::shared_gpu().gpu || test::in_ci()) expect_error(obj + " --width 100000", "the device allows at most");
  expect_error(obj + " --near 5 --far 5", "--near must be less than --far");
  expect_error(obj + " --near 9 --far 2", "--near must be less than --far");
  expect_error(obj + " --fovy 0", "--fovy");
  expect_error(obj + " --fovy 180", "--fovy");
  expect_error(obj + " --fovy 200", "must lie in (0, 180)");
  expect_error(obj + " --eye 1,2", "--eye: expected 3");
  expect_error(obj + " --eye nan,0,1", "finite");
  expect_error(obj + " --eye 0,0,0 --target 0,0,0", "--eye and --target must differ");
  expect_error(obj + " --width abc", "--width");
  expect_error(obj + " --cull sideways", "--cull");
  expect_error(obj + " --aov normals=" + (dir / "n.pfm").string(), "unknown AOV");
  expect_error(obj + " --aov depth=" + (dir / "d.tiff").string(), "file type");
  expect_error(obj + " --aov depth=" + (dir / "nowhere/d.pfm").string(), "does not exist");
  expect_error(obj + " --device 99", "--device 99");
}

TEST_F(Cli, SceneAovsHoldTheLinearColorNormalAndAlbedo) {
  // A plane facing +z under one directional light, seen head-on by a parallel
  // camera: C = ka Ia Od + kd I Od cos + ks I Os cos(R, A)^Oe (textbook 18.1).
  std::string scene = write("plane.json", R"({
    "camera": { "eye": [0, 0, 5], "target": [0, 0, 0], "projection": "parallel", "window": [2, 2] },
    "image": { "width": 16, "height": 16 },
    "materials": { "m": { "ka": 0.5, "kd": 0.4, "ks": 0.5, "Od": [0.5, 0.25, 1], "Os": [1, 1, 1], "Oe": 3 },
                   "hot": { "kd": 0.9, "ks": 0.5 } },
    "lights": [ { "type": "ambient", "intensity": 0.2 },
                { "type": "directional", "intensity": 2, "direction": [0, -0.6, -0.8] } ],
    "objects": [ { "polygons": [ [[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]] ], "material": "m" } ]
  })");
  const float cos_ln = 0.8f, cos_ra = 2 * cos_ln * 1.0f - 0.8f;  // R = 2 (N.L) N - L; A = N = +z
  const glm::vec3 od(0.5f, 0.25f, 1),
      want = 0.5f * 0.2f * od + 0.4f * 2 * od * cos_ln + glm::vec3(0.5f * 2 * std::pow(cos_ra, 3.0f));
  for (const char* backend : {"cpu", "gpu"}) {
    if (std::string(backend) == "gpu" && !test::shared_gpu().gpu && !test::in_ci()) continue;
    std::string c = (dir / "c.pfm").string(), n = (dir / "n.pfm").string(), a = (dir / "a.pfm").string();
    Outcome r = run("render " + scene + " -o " + out + " --backend " + backend + " --aov color=" + c +
                    " --aov normal=" + n + " --aov albedo=" + a);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning"), std::string::npos) << "material 'hot' has kd + ks > 1";
    EXPECT_NE(r.output.find("'hot'"), std::string::npos) << r.output;
    PfmImage color = read_pfm(c), normal = read_pfm(n), albedo = read_pfm(a);
    ASSERT_EQ(color.channels, 3);
    for (size_t p = 0; p < 16 * 16; ++p)
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(color.pixels[p * 3 + k], want[k], 1e-5) << backend;
        EXPECT_NEAR(normal.pixels[p * 3 + k], k == 2 ? 1.0f : 0.0f, 1e-6);
        EXPECT_NEAR(albedo.pixels[p * 3 + k], od[k], 1e-6);
      }
  }
}

TEST_F(Cli, BadSceneFilesFailWithTheirPath) {
  expect_error(write("syntax.json", "{ \"objects\": [ }"), "syntax.json:1:");
  expect_error(write("key.json", R"({ "objects": [ { "prototype": "cube", "colour": 1 } ] })"),
               "key.json: /objects/0/colour: unknown key");
  expect_error(write("type.json", R"({ "objects": [ { "prototype": 3 } ] })"),
               "/objects/0/prototype: expected a string");
  expect_error(write("spread.json", R"({ "lights": [ { "type": "spot", "position": [0, 1, 0],
      "direction": [0, -1, 0], "spread": 120 } ], "objects": [ { "prototype": "cube" } ] })"),
               "/lights/0/spread");
}

TEST_F(Cli, RadiositySolvesSavesAndRendersAgain) {
  std::string csv = (dir / "p.csv").string(), saved = (dir / "s.json").string(), again = (dir / "again.png").string();
  for (const char* solver : {"shooting", "gauss-seidel"}) {
    Outcome r = run("radiosity " VKSCAN_SCENES "/cornell.json -o " + out +
                    " --backend cpu --hemicube 32 "
                    "--max-patch-area 20000 --width 64 --height 64 --hemicube-points 2 --solver " +
                    solver + " --export-patches " + csv + " --save " + saved + " --stage-times");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("per row: hemicube setup"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("hemicube N = 32, 2 x 2 per patch"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out));
    std::ifstream rows(csv);
    std::string header, line;
    std::getline(rows, header);
    EXPECT_EQ(header, "id,object,area,cx,cy,cz,nx,ny,nz,E_r,E_g,E_b,rho_r,rho_g,rho_b,B_r,B_g,B_b");
    int n = 0;
    while (std::getline(rows, line)) ++n;
    EXPECT_GT(n, 50);
    Outcome re = run("render " + saved + " -o " + again + " --backend cpu --eye 100,400,-300");
    ASSERT_EQ(re.code, 0) << re.output;
    EXPECT_TRUE(fs::exists(again));
  }
}

TEST_F(Cli, BadRadiosityInput) {
  std::string dark = write("dark.json", R"({ "objects": [ { "prototype": "cube" } ] })");
  Outcome r = run("radiosity " + dark + " -o " + out + " --backend cpu --hemicube 16");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("emits no light"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  std::string lit = write("lit.json", R"({ "materials": { "lamp": { "emission": 1 } },
    "objects": [ { "prototype": "cube", "material": "lamp" },
                 { "polygons": [ [[0, 0, 0], [1, 0, 0], [2, 0, 0]] ] } ] })");
  for (auto [flags, fragment] :
       {std::pair{"--hemicube 51", "--hemicube 51: must be even"}, std::pair{"--hemicube 100000", "in [8, 4096]"},
        std::pair{"--max-patch-area 1e-12", "makes more than"},
        std::pair{"--max-patch-area -1", "--max-patch-area must be a positive number"},
        std::pair{"--tolerance 2", "--tolerance must lie in (0, 1)"},
        std::pair{"--hemicube-points 0", "--hemicube-points: Value 0 not in range"},
        std::pair{"--form-factors exact", "--form-factors"}}) {
    Outcome b = run("radiosity " + lit + " -o " + out + " --backend cpu " + flags);
    EXPECT_NE(b.code, 0) << flags;
    EXPECT_NE(b.output.find(fragment), std::string::npos) << flags << ": " << b.output;
    EXPECT_FALSE(fs::exists(out));
  }
  Outcome ok = run("radiosity " + lit + " -o " + out + " --backend cpu --hemicube 16 --max-patch-area 1");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("zero-area patches skipped"), std::string::npos) << ok.output;
}

TEST_F(Cli, BenchPrintsTheContractedJson) {
  if (!test::shared_gpu().gpu && !test::in_ci()) GTEST_SKIP() << "no Vulkan device";
  Outcome r = run("bench " VKSCAN_SCENES "/bench/bunny.json --frames 2 --width 320 --height 180 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"scene\"", "\"width\":320", "\"height\":180", "\"triangles\":69666", "\"frames\":2",
                          "\"compute_ms\":{\"median\"", "\"baseline\":\"graphics\"", "\"baseline_ms\":{\"median\"",
                          "\"ratio\"", "\"device\"", "\"gpu_stage_ms\"", "\"host_stage_ms\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << " in " << r.output;
  // Device memory: the 4-byte image at least, at most the 16 bytes per
  // pixel (the tile path keeps no z-buffer for bench: 4; the raster path 12.5).
  size_t bytes = r.output.find("\"bytes_per_pixel\":");
  ASSERT_NE(bytes, std::string::npos);
  EXPECT_GE(std::stod(r.output.substr(bytes + 18)), 4.0);
  EXPECT_LE(std::stod(r.output.substr(bytes + 18)), 16.0);
  // The graphics baseline draws the same picture: at least 99.9% of pixels within 1/255.
  size_t at = r.output.find("\"image_match\":");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GE(std::stod(r.output.substr(at + 14)), 0.999);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(Cli, BitIdenticalAcrossThreadCountsAndVectorWidths) {
  if (!test::shared_gpu().gpu && !test::in_ci()) GTEST_SKIP() << "no Vulkan device";
  // The z-buffer's atomics resolve ties by id and the shading is per pixel, so
  // the order lavapipe's threads run in cannot change a bit of the outputs.
  std::string first_png, first_ids, first_csv;
  for (const char* env :
       {"LP_NUM_THREADS=1", "LP_NUM_THREADS=2", "LP_NATIVE_VECTOR_WIDTH=128", "LP_NATIVE_VECTOR_WIDTH=256"}) {
    std::string png = (dir / "d.png").string(), ids = (dir / "d.pfm").string(), csv = (dir / "p.csv").string();
    Outcome r =
        run("render " VKSCAN_SCENES "/showcase.json -o " + png + " --width 240 --height 135 --aov ids=" + ids, env);
    ASSERT_EQ(r.code, 0) << env << "\n" << r.output;
    Outcome q = run("radiosity " VKSCAN_SCENES "/cornell.json -o " + out +
                        " --hemicube 16 --max-patch-area 40000 "
                        "--width 32 --height 32 --export-patches " +
                        csv,
                    env);
    ASSERT_EQ(q.code, 0) << env << "\n" << q.output;
    if (first_png.empty()) {
      first_png = file_bytes(png), first_ids = file_bytes(ids), first_csv = file_bytes(csv);
      continue;
    }
    EXPECT_TRUE(file_bytes(png) == first_png) << env;
    EXPECT_TRUE(file_bytes(ids) == first_ids) << env;
    EXPECT_TRUE(file_bytes(csv) == first_csv) << env << ": radiosity";
  }
}

TEST_F(Cli, DevicesListsThePickedDevice) {
  if (!test::shared_gpu().gpu && !test::in_ci()) GTEST_SKIP() << "no Vulkan device";
  Outcome r = run("devices");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("* 0: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("subgroup size"), std::string::npos);
  EXPECT_NE(r.output.find("64-bit buffer atomics yes"), std::string::npos);
  EXPECT_NE(r.output.find("vkscan picks device"), std::string::npos);
}

TEST_F(Cli, DiffComparesImagesForGoldenChecks) {
  std::string obj = write("quad.obj", kQuad), a = (dir / "a.png").string(), b = (dir / "b.png").string();
  ASSERT_EQ(run("render " + obj + " -o " + a + " --backend cpu --width 40 --height 30").code, 0);
  ASSERT_EQ(run("render " + obj + " -o " + b + " --backend cpu --width 40 --height 30 --exposure 0.05").code, 0);
  Outcome same = run("diff " + a + " " + a);
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("max 0,"), std::string::npos) << same.output;
  std::string heat = (dir / "heat.png").string();
  Outcome differ = run("diff " + a + " " + b + " --heatmap " + heat);
  EXPECT_EQ(differ.code, 1) << differ.output;
  EXPECT_TRUE(fs::exists(heat));
  EXPECT_EQ(run("diff " + a + " " + b + " --tolerance 255").code, 0) << "within a generous tolerance";
  ASSERT_EQ(run("render " + obj + " -o " + b + " --backend cpu --width 41 --height 30").code, 0);
  Outcome size = run("diff " + a + " " + b);
  EXPECT_NE(size.code, 0);
  EXPECT_NE(size.output.find("is 40x30"), std::string::npos) << size.output;
  Outcome kind = run("diff " + a + " " + obj);
  EXPECT_NE(kind.code, 0);
  EXPECT_NE(kind.output.find("diff reads .png, .pfm and .exr"), std::string::npos) << kind.output;
}

TEST_F(Cli, DumpSpirvWritesEveryModule) {
  std::string obj = write("quad.obj", kQuad), spv = (dir / "spv").string();
  fs::create_directories(spv);
  Outcome r = run("render " + obj + " -o " + out + " --backend cpu --width 8 --height 8 --dump-spirv " + spv);
  ASSERT_EQ(r.code, 0) << r.output;
  int modules = 0;
  for (auto& e : fs::directory_iterator(spv)) {
    if (e.path().extension() != ".spv") continue;
    std::ifstream in(e.path(), std::ios::binary);
    uint32_t magic = 0;
    in.read(reinterpret_cast<char*>(&magic), 4);
    EXPECT_EQ(magic, 0x07230203u) << e.path();
    ++modules;
  }
  EXPECT_EQ(modules, 16);
  fs::remove(out);
  expect_error(obj + " --dump-spirv " + (dir / "nowhere").string(), "--dump-spirv");
}

TEST_F(Cli, ExrHoldsTheHdrColorAndAovs) {
  // -o x.exr is the linear color times 2^EV (no tone map): twice --aov color at +1 EV.
  std::string exr = (dir / "c.exr").string(), pfm = (dir / "c.pfm").string(), dz = (dir / "d.exr").string(),
              dp = (dir / "d.pfm").string();
  Outcome r = run("render " VKSCAN_SCENES "/showcase.json -o " + exr +
                  " --exposure 1 --width 96 --height 54 "
                  "--backend cpu --aov color=" +
                  pfm + " --aov depth=" + dz + " --aov depth=" + dp);
  ASSERT_EQ(r.code, 0) << r.output;
  PfmImage e = read_exr(exr), c = read_pfm(pfm), z = read_exr(dz), zp = read_pfm(dp);
  ASSERT_EQ(e.pixels.size(), c.pixels.size());
  for (size_t i = 0; i < c.pixels.size(); ++i) ASSERT_EQ(e.pixels[i], 2 * c.pixels[i]) << i;
  for (size_t i = 0; i < zp.pixels.size(); ++i) ASSERT_EQ(z.pixels[3 * i], zp.pixels[i]) << i;
  EXPECT_EQ(run("diff " + exr + " " + exr).code, 0);
}

TEST_F(Cli, BadOutputNamesTheFile) {
  std::string obj = write("quad.obj", kQuad);
  Outcome r = run("render " + obj + " -o " + (dir / "out.jpg").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("out.jpg: the file type"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.jpg"));
}

}  // namespace
}  // namespace vks
