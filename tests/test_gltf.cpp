// glTF 2.0 on third-party files (Debian's assimp-testmodels) and on a file
// written here by the specification for KHR_lights_punctual: each renders and
// matches the same scene written by hand, and broken files get one message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "cli_support.h"
#include "scene/gltf_accessors.h"
#include "util/image_io.h"
#include "support.h"

namespace vks {
namespace {

#define MODELS "/usr/share/assimp/models/glTF2/"

class Gltf : public Cli {
 protected:
  void SetUp() override {
    if (!fs::exists(MODELS)) GTEST_SKIP() << "assimp-testmodels is not installed";
    Cli::SetUp();
  }
  // Renders and returns the image file's path; expects success.
  std::string render(const std::string& args, const std::string& name) {
    const std::string png = (dir / name).string();
    Outcome r = run("render " + args + " -o " + png + " --width 160 --height 120 --backend cpu");
    EXPECT_EQ(r.code, 0) << args << "\n" << r.output;
    return png;
  }
  // `vkscan diff` of two renders: at most `fraction` of the values more than 2 steps apart.
  void expect_same(const std::string& a, const std::string& b, double fraction = 0) {
    Outcome d = run("diff " + a + " " + b + " --tolerance 2 --max-fraction " + std::to_string(fraction));
    EXPECT_EQ(d.code, 0) << d.output;
  }
};

// glTF-Asset-Generator's primitive modes: the same unit square as triangles,
// strips and fans, with and without indices of every width; the square written
// by hand as an OBJ (white, rough: the glTF default material) looks the same.
// Its points and lines are the square's outline.
TEST_F(Gltf, PrimitiveModesMatchTheSquareWrittenByHand) {
  write("square.mtl", "newmtl white\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\n");
  std::string obj = write("square.obj",
                          "mtllib square.mtl\nusemtl white\nv -0.5 -0.5 0\nv 0.5 -0.5 0\n"
                          "v 0.5 0.5 0\nv -0.5 0.5 0\nf 1 2 3 4\n");
  const std::string hand = render(obj, "hand.png");
  for (const char* mode : {"04", "05", "06", "11", "12", "13", "14", "15"}) {
    SCOPED_TRACE(mode);
    const std::string f =
        MODELS "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_" + std::string(mode) + ".gltf";
    expect_same(render(f, std::string("mode") + mode + ".png"), hand);
  }
  // Points (1,024 along the outline), lines, loops and strips: the outline of
  // a quadrilateral, as its edges written by hand and drawn with --wireframe
  // lines (white, like the default material's Od). Line ends are half open and
  // a point takes the pixel that holds it, so a few pixels may differ.
  // The line files' quadrilateral has one corner at (0.5, 0.3).
  std::string quad = write("quad.obj",
                           "mtllib square.mtl\nusemtl white\nv -0.5 -0.5 0\nv 0.5 -0.5 0\n"
                           "v 0.5 0.3 0\nv -0.5 0.5 0\nf 1 2 3 4\n");
  const std::string quad_edges = render(quad + " --wireframe lines", "quad_edges.png");
  for (const char* mode : {"00", "01", "02", "03", "07", "08", "09", "10"}) {
    SCOPED_TRACE(mode);
    const std::string f =
        MODELS "glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_" + std::string(mode) + ".gltf";
    // A point takes the pixel that holds it, a line the pixel holding it at
    // the column's centre: where the outline crosses rows they differ (about 6%).
    const bool points = std::string(mode) == "00" || std::string(mode) == "07";
    expect_same(render(f, std::string("mode") + mode + ".png"), quad_edges, points ? 0.002 : 0.0005);
  }
}

// The textured box three ways (external .bin and PNG, base64-embedded, .glb):
// the same picture; its shape and depth are those of a unit cube prototype.
TEST_F(Gltf, TexturedBoxAsGltfEmbeddedAndGlb) {
  const std::string a = render(MODELS "BoxTextured-glTF/BoxTextured.gltf", "a.png");
  expect_same(a, render(MODELS "BoxTextured-glTF-Embedded/BoxTextured.gltf", "b.png"));
  expect_same(a, render(MODELS "BoxTextured-glTF-Binary/BoxTextured.glb", "c.png"));
  const std::string dz = (dir / "box.pfm").string(), hz = (dir / "cube.pfm").string();
  render(MODELS "BoxTextured-glTF/BoxTextured.gltf --aov depth=" + dz, "d.png");
  std::string cube = write("cube.json", R"({ "objects": [ { "prototype": "cube", "size": 1 } ] })");
  render(cube + " --aov depth=" + hz, "e.png");
  PfmImage box = read_pfm(dz), want = read_pfm(hz);
  ASSERT_EQ(box.pixels.size(), want.pixels.size());
  int covered = 0, differ = 0;
  for (size_t i = 0; i < box.pixels.size(); ++i) {
    covered += want.pixels[i] > 0;
    differ += std::abs(box.pixels[i] - want.pixels[i]) > 1e-5f;
  }
  EXPECT_GT(covered, 2000);
  EXPECT_LE(differ, covered / 500) << "of " << covered;  // silhouette pixels may round apart
  // The logo is on it: the picture is not one flat color per face.
  render(MODELS "BoxTextured-glTF/BoxTextured.gltf --aov albedo=" + (dir / "alb.pfm").string(), "f.png");
  PfmImage color = read_pfm((dir / "alb.pfm").string());
  std::set<int> albedos;
  for (size_t i = 0; i < color.pixels.size(); i += 3) albedos.insert(int(color.pixels[i] * 50));
  EXPECT_GT(albedos.size(), 10u);
}

// Cameras.gltf's perspective and orthographic cameras against the same
// square and cameras written by hand as a vkscan scene.
TEST_F(Gltf, CamerasFromTheFile) {
  const double degrees = 2 * std::atan2(0.383, 0.92375) * 180 / M_PI;
  for (int cam : {0, 1}) {
    SCOPED_TRACE(cam);
    const std::string projection =
        cam ? R"("projection": "parallel", "window": [2, 2])" : R"("fovy": )" + std::to_string(0.7 * 180 / M_PI);
    std::string scene = write("cam.json", R"({ "camera": { "eye": [0.5, 0.5, 3], "target": [0.5, 0.5, 2], )" +
                                              projection + R"(, "near": 0.01, "far": 100 },
      "materials": { "white": { "ka": 1, "kd": 1, "ks": 0, "Od": 1 } },
      "lights": [ { "type": "ambient", "intensity": 0.1 }, { "type": "directional", "direction": [0, 0, -1] } ],
      "objects": [ { "polygons": [ [[0,0,0], [1,0,0], [1,1,0], [0,1,0]] ], "material": "white",
                     "transform": [ { "rotate": { "axis": [1, 0, 0], "degrees": )" +
                                              std::to_string(-degrees) + R"( } } ] } ] })");
    expect_same(render(MODELS "cameras/Cameras.gltf --camera " + std::to_string(cam), "g.png"), render(scene, "h.png"),
                0.002);
  }
  Outcome r = run("render " MODELS "cameras/Cameras.gltf -o " + out + " --camera 7");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--camera 7: not one of the scene's cameras (0, 1)"), std::string::npos) << r.output;
}

TEST_F(Gltf, EngineRendersTheSameOnBothBackends) {
  const std::string f = MODELS "2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
  Outcome r = run("render " + f + " -o " + out + " --width 320 --height 240 --stats --json --backend cpu");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"pixels_covered\":"), std::string::npos);
  EXPECT_EQ(r.output.find("\"pixels_covered\":0,"), std::string::npos);
  if (!test::shared_gpu().gpu && !test::in_ci()) return;
  const std::string g = (dir / "gpu.png").string();
  r = run("render " + f + " -o " + g + " --width 320 --height 240");
  ASSERT_EQ(r.code, 0) << r.output;
  Outcome d = run("diff " + out + " " + g + " --tolerance 1");
  EXPECT_EQ(d.code, 0) << d.output;
}

// A file written by the specification: a quad under KHR_lights_punctual's
// point, spot and directional lights, mirrored by its node (the winding must
// flip), with a metallic-roughness material; the vkscan scene of the same,
// through the documented mappings, looks the same.
TEST_F(Gltf, PunctualLightsMaterialsAndMirroredNodes) {
  const float quad[] = {-1, 0, -1, 1, 0, -1, 1, 0, 1, -1, 0, 1};
  // Counter-clockwise seen from +y in the node's own space; the mirror turns
  // that around, and the loader's flip must turn it back (or culling eats it).
  const uint16_t idx[] = {0, 2, 1, 0, 3, 2};
  {
    std::ofstream bin(dir / "quad.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(quad), sizeof(quad));
    bin.write(reinterpret_cast<const char*>(idx), sizeof(idx));
  }
  write("lights.gltf", R"({ "asset": { "version": "2.0" }, "extensionsUsed": ["KHR_lights_punctual"],
    "extensions": { "KHR_lights_punctual": { "lights": [
      { "type": "point", "color": [1, 0.8, 0.6], "intensity": 2 },
      { "type": "spot", "intensity": 3, "spot": { "innerConeAngle": 0.2, "outerConeAngle": 0.5 } },
      { "type": "directional", "color": [0.2, 0.3, 0.4], "intensity": 1 } ] } },
    "scene": 0, "scenes": [ { "nodes": [0, 1, 2, 3, 4] } ],
    "nodes": [
      { "mesh": 0, "scale": [-2, 1, 2] },
      { "translation": [0.5, 1.5, 0.5], "extensions": { "KHR_lights_punctual": { "light": 0 } } },
      { "translation": [-1, 2, 0], "rotation": [-0.7071068, 0, 0, 0.7071068], "extensions": { "KHR_lights_punctual": { "light": 1 } } },
      { "rotation": [-0.3826834, 0, 0, 0.9238795], "extensions": { "KHR_lights_punctual": { "light": 2 } } },
      { "translation": [0, 6, 0], "rotation": [-0.7071068, 0, 0, 0.7071068], "camera": 0 } ],
    "cameras": [ { "type": "perspective", "perspective": { "yfov": 0.9, "znear": 1, "zfar": 20 } } ],
    "materials": [ { "pbrMetallicRoughness": { "baseColorFactor": [0.8, 0.6, 0.4, 1], "metallicFactor": 0,
                     "roughnessFactor": 0.5 } } ],
    "meshes": [ { "primitives": [ { "attributes": { "POSITION": 0 }, "indices": 1, "material": 0 } ] } ],
    "buffers": [ { "uri": "quad.bin", "byteLength": 60 } ],
    "bufferViews": [ { "buffer": 0, "byteOffset": 0, "byteLength": 48 }, { "buffer": 0, "byteOffset": 48, "byteLength": 12 } ],
    "accessors": [
      { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, 0, -1], "max": [1, 0, 1] },
      { "bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR" } ] })");
  // docs/rendering.md's mappings: ks = 0.04 (1 - roughness), kd = ka = 1 - ks, Oe = 2 / alpha^2 - 2 with
  // alpha = roughness^2; I = color x intensity, attenuation [1, 1]; spread = the outer cone,
  // concentration halving the intensity halfway between the cones.
  const double mid = 0.5 * (0.2 + 0.5), le = std::log(0.5) / std::log(std::cos(mid));
  std::string scene = write("lights.json", R"({
    "camera": { "eye": [0, 6, 0], "target": [0, 5, 0], "up": [0, 0, -1], "fovy": )" +
                                               std::to_string(0.9 * 180 / M_PI) + R"(,
                "near": 1, "far": 20 },
    "render": { "cull": "back" },
    "materials": { "m": { "ka": 0.98, "kd": 0.98, "ks": 0.02, "Oe": 30, "Od": [0.8, 0.6, 0.4] } },
    "lights": [ { "type": "ambient", "intensity": 0.1 },
      { "type": "point", "intensity": [2, 1.6, 1.2], "position": [0.5, 1.5, 0.5], "attenuation": [1, 1] },
      { "type": "spot", "intensity": 3, "position": [-1, 2, 0], "direction": [0, -1, 0], "attenuation": [1, 1],
        "spread": )" + std::to_string(0.5 * 180 / M_PI) +
                                               R"(, "concentration": )" + std::to_string(le) + R"( },
      { "type": "directional", "intensity": [0.2, 0.3, 0.4], "direction": [0, -0.7071068, -0.7071068] } ],
    "objects": [ { "polygons": [ [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]] ], "material": "m" } ] })");
  expect_same(render((dir / "lights.gltf").string() + " --camera 0", "gltf.png"), render(scene, "hand.png"), 0.003);
}

TEST_F(Gltf, BrokenFilesGetOneMessage) {
  expect_error(MODELS "IndexOutOfRange/IndexOutOfRange.gltf", "/meshes/0/primitives/0/indices: index 255 out of range");
  expect_error(MODELS "RecursiveNodes/RecursiveNodes.gltf", "/nodes/0: the node hierarchy has a cycle");
  expect_error(MODELS "MissingBin/BoxTextured.gltf", "BoxTextured0.bin");
  expect_error(MODELS "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "non-finite value");
  expect_error((dir / "none.glb").string(), "none.glb: cannot open file");
  expect_error(write("bad.gltf", "{ \"asset\": "), "bad.gltf");
}

// Indices are integers: one above 2^24, which no float holds (16,777,217
// would read as 16,777,216), comes back exact, through the accessor and in
// the message that refuses it.
TEST_F(Gltf, IndicesAboveTwoToTheTwentyFourAreReadExactly) {
  const uint32_t idx[] = {0, 16777217u, 2, 4294967295u};
  tinygltf::Model model;
  model.buffers.resize(1);
  model.buffers[0].data.resize(sizeof(idx));
  std::memcpy(model.buffers[0].data.data(), idx, sizeof(idx));
  model.bufferViews.resize(1);
  model.bufferViews[0].buffer = 0, model.bufferViews[0].byteLength = sizeof(idx);
  model.accessors.resize(1);
  model.accessors[0].bufferView = 0, model.accessors[0].count = 4;
  model.accessors[0].componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
  model.accessors[0].type = TINYGLTF_TYPE_SCALAR;
  const std::string path = "memory.gltf";
  EXPECT_EQ((GltfAccessors{path, model}.indices(0, "/meshes/0/primitives/0/indices")),
            (std::vector<uint32_t>{0, 16777217u, 2, 4294967295u}));

  const float tri[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  {
    std::ofstream bin(dir / "big.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(tri), sizeof(tri));
    bin.write(reinterpret_cast<const char*>(idx), 12);
  }
  expect_error(write("big.gltf", R"({ "asset": { "version": "2.0" }, "scenes": [ { "nodes": [0] } ],
    "nodes": [ { "mesh": 0 } ], "meshes": [ { "primitives": [ { "attributes": { "POSITION": 0 }, "indices": 1 } ] } ],
    "buffers": [ { "uri": "big.bin", "byteLength": 48 } ],
    "bufferViews": [ { "buffer": 0, "byteOffset": 0, "byteLength": 36 }, { "buffer": 0, "byteOffset": 36, "byteLength": 12 } ],
    "accessors": [ { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0] },
                   { "bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR" } ] })"),
               "/meshes/0/primitives/0/indices: index 16777217 out of range (3 vertices)");
}

}  // namespace
}  // namespace vks
