// The scene format (docs/scene-format.md): what a file says arrives in the scene;
// OBJ/MTL materials and normals; the vertex-normal back-face rule; and every
// kind of bad scene file gets its JSON path in one message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "reference/cpu_reference.h"
#include "scene/scene.h"
#include "support.h"

namespace fs = std::filesystem;

namespace vks {
namespace {

class SceneFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vkscan_scene_" + std::to_string(::getpid()));
    fs::create_directories(dir / "models");
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  std::string error_of(const std::string& json) {
    try {
      load_scene(write("bad.json", json));
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir;
};

TEST_F(SceneFile, ReadsEveryPartOfTheFormat) {
  write("models/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Scene s = load_scene(write("s.json", R"({
    "camera": { "eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 2, 0], "projection": "parallel",
                "fovy": 50, "window": [4, 3], "near": 0.5, "far": 50 },
    "image": { "width": 320, "height": 200, "background": 0.25 },
    "render": { "shading": "gouraud", "shadows": false, "wireframe": "off", "cull": "none",
                "exposure": -1, "tonemap": "reinhard" },
    "materials": { "red": { "ka": 0.2, "kd": 0.5, "ks": 0.4, "Od": [0.8, 0.1, 0.1], "Os": [1, 1, 0.5],
                            "Oe": 33, "emission": [1, 2, 3], "reflectance": 0.5, "two_sided": true } },
    "lights": [ { "type": "ambient", "intensity": 0.2 },
                { "type": "directional", "intensity": [1, 0.5, 0.25], "direction": [0, -2, 0] },
                { "type": "point", "position": [1, 2, 3], "attenuation": [2, 0.5] },
                { "type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "spread": 60,
                  "concentration": 8 } ],
    "objects": [
      { "mesh": "models/tri.obj", "material": "red",
        "transform": [ { "translate": [1, 0, 0] }, { "rotate": { "axis": [0, 0, 1], "degrees": 90 } } ] },
      { "prototype": "torus", "radii": [1, 0.25], "segments": [12, 6], "deform": [ { "twist": 30 } ],
        "shading": "flat", "cull": false },
      { "polygons": [ [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [-0.5, 0.5, 0]] ] }
    ],
    "radiosity": { "max_patch_area": 0.1, "hemicube": 128, "solver": "gauss-seidel", "tolerance": 0.001 }
  })"));
  EXPECT_EQ(*s.camera.projection, Projection::parallel);
  EXPECT_EQ(*s.camera.up, glm::vec3(0, 1, 0)) << "directions are normalized";
  EXPECT_EQ(*s.camera.window, glm::vec2(4, 3));
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.background, glm::vec3(0.25f));
  EXPECT_EQ(s.shading, Shading::gouraud);
  EXPECT_FALSE(s.shadows.enabled);
  EXPECT_EQ(s.cull, Cull::none);
  EXPECT_EQ(s.tonemap, TONEMAP_REINHARD);
  ASSERT_EQ(s.materials.size(), 2u);
  const Material& red = s.materials[1].m;
  EXPECT_FLOAT_EQ(red.oe, 33);
  EXPECT_EQ(red.two_sided, 1u);
  EXPECT_EQ(s.materials[1].emission, glm::vec3(1, 2, 3));
  EXPECT_EQ(*s.materials[1].reflectance, glm::vec3(0.5f));
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_FLOAT_EQ(s.lights[1].dy, -1.0f);
  EXPECT_FLOAT_EQ(s.lights[2].c1, 2.0f);
  EXPECT_FLOAT_EQ(s.lights[3].cos_spread, 0.5f);
  ASSERT_EQ(s.meshes.size(), 3u);
  // Steps apply in order: (1, 0, 0) translated to (2, 0, 0), then rotated to (0, 2, 0).
  glm::vec4 p = s.meshes[0].model * glm::vec4(1, 0, 0, 1);
  EXPECT_NEAR(p.x, 0, 1e-6);
  EXPECT_NEAR(p.y, 2, 1e-6);
  EXPECT_EQ(s.meshes[0].material, 1u);
  EXPECT_FALSE(s.meshes[0].cull) << "two-sided materials are not culled";
  EXPECT_EQ(*s.meshes[1].shading, Shading::flat);
  EXPECT_EQ(s.meshes[2].triangles.size(), 3u) << "a pentagon fans into 3 triangles";
  EXPECT_EQ(s.radiosity.hemicube, 128);
  EXPECT_EQ(s.radiosity.solver, "gauss-seidel");
}

TEST_F(SceneFile, ObjMaterialsAndNormals) {
  write("m.mtl",
        "newmtl warm\nKa 0.2 0.2 0.2\nKd 0.8 0.4 0.2\nKs 0.5 0.5 0.25\nNs 30\nKe 0 0 1\n"
        "newmtl dull\nKd 0.3 0.3 0.3\n");
  std::string obj = write("m.obj",
                          "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvn 0 0.6 0.8\n"
                          "usemtl warm\nf 1//1 2//1 3//2\nusemtl dull\nf 2//1 4//2 3//2\nf 1//1 3//2 2//1\n");
  std::vector<MaterialDef> mats{{"default", FrameSettings::default_material()}};
  Mesh m = load_obj(obj, mats, 0);
  ASSERT_EQ(mats.size(), 3u);
  const Material& warm = mats[1].m;
  EXPECT_FLOAT_EQ(warm.kd, 0.8f);
  EXPECT_FLOAT_EQ(warm.odr, 1.0f);
  EXPECT_FLOAT_EQ(warm.odg, 0.5f);
  EXPECT_FLOAT_EQ(warm.odb, 0.25f);
  EXPECT_FLOAT_EQ(warm.ks, 0.5f);
  EXPECT_FLOAT_EQ(warm.osb, 0.5f);
  EXPECT_FLOAT_EQ(warm.ka, 0.2f);
  EXPECT_FLOAT_EQ(warm.oe, 30.0f);
  EXPECT_EQ(mats[1].emission, glm::vec3(0, 0, 1));
  EXPECT_EQ(m.tri_materials, (std::vector<uint32_t>{1, 2, 2}));
  ASSERT_EQ(m.normals.size(), m.positions.size());
  EXPECT_EQ(m.positions.size(), 4u) << "one vertex per distinct (position, normal)";
  EXPECT_NEAR(m.normals[m.triangles[0].z].y, 0.6f, 1e-6);

  // A cube without normals: split at its 90 degree edges (24 vertices, flat
  // face normals), or smooth (8 vertices) with a crease angle above 90.
  std::string cube = write("cube.obj",
                           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n");
  Mesh split = load_obj(cube, mats, 0, 40);
  EXPECT_EQ(split.positions.size(), 24u);
  for (auto& t : split.triangles) {
    glm::vec3 face = glm::normalize(
        glm::cross(split.positions[t.y] - split.positions[t.x], split.positions[t.z] - split.positions[t.x]));
    for (unsigned v : {t.x, t.y, t.z}) EXPECT_LT(glm::length(split.normals[v] - face), 1e-6);
  }
  Mesh smooth = load_obj(cube, mats, 0, 100);
  EXPECT_EQ(smooth.positions.size(), 8u);
  EXPECT_LT(glm::length(smooth.normals[0] - glm::normalize(glm::vec3(-1))), 1e-6) << "corner normal";
}

TEST(BackFaces, VertexNormalsDecideAsTheTextbookSays) {
  // A triangle whose plane faces away from the eye: culled by its plane, but
  // kept when one of its vertex normals faces the eye (textbook 17.1).
  Mesh t;
  t.positions = {{-1, -1, 0}, {0, 1, 0}, {1, -1, 0}};  // clockwise from +z: a back face
  t.triangles = {{0, 1, 2}};
  FrameSettings s = test::settings(40, 40, {0, 0, 4});
  EXPECT_EQ(build_frame({t}, s).stats.culled_backface, 1u);
  t.normals = {{0, 0, -1}, {0, 0, -1}, {0, 0, -1}};
  EXPECT_EQ(build_frame({t}, s).stats.culled_backface, 1u) << "all vertex normals face away";
  t.normals[1] = glm::normalize(glm::vec3(0, 0.2f, 1));
  EXPECT_EQ(build_frame({t}, s).stats.culled_backface, 0u) << "one vertex normal faces the eye";
}

TEST(Materials, WarningsNameTheMaterial) {
  MaterialDef ok{"ok", FrameSettings::default_material()};
  MaterialDef bright = ok, negative = ok;
  bright.name = "bright", bright.m.kd = 0.8f, bright.m.ks = 0.5f;
  negative.name = "negative", negative.m.ka = -0.1f;
  auto w = material_warnings({ok, bright, negative});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("'bright'"), std::string::npos);
  EXPECT_NE(w[0].find("kd + ks"), std::string::npos);
  EXPECT_NE(w[1].find("'negative'"), std::string::npos);
}

TEST_F(SceneFile, BadFilesNameTheJsonPath) {
  const std::string obj = R"("objects": [ { "prototype": "sphere" } ])";
  auto expect = [&](const std::string& json, const std::string& fragment) {
    std::string e = error_of(json);
    EXPECT_NE(e.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << e;
  };
  expect("{\n  \"objects\": [\n    { \"prototype\": \"sphere\", }\n  ]\n}", "bad.json:3:");
  expect(R"({ "camra": {}, )" + obj + "}", "/camra: unknown key");
  expect(R"({ "camera": { "fovy": "wide" }, )" + obj + "}", "/camera/fovy: expected a number");
  expect(R"({ "image": { "width": 0 }, )" + obj + "}", "/image/width");
  expect(R"({ "objects": [ { "mesh": "nothere.obj" } ] })", "/objects/0/mesh: ");
  expect(R"({ "objects": [ { "mesh": "nothere.obj" } ] })", "nothere.obj: cannot open file");
  expect(R"({ "objects": [ { "prototype": "sphere", "material": "gold" } ] })",
         "/objects/0/material: unknown material 'gold'");
  expect(R"({ "objects": [ { "prototype": "sphere", "segments": [-4, 8] } ] })", "/objects/0/segments/0");
  expect(R"({ "objects": [ { "prototype": "sphere", "segments": 2 } ] })", "/objects/0/segments");
  expect(R"({ "objects": [ { "prototype": "teapot" } ] })", "/objects/0/prototype: 'teapot' is not one of");
  expect(R"({ "lights": [ { "type": "directional", "direction": [0, 0, 0] } ], )" + obj + "}",
         "/lights/0/direction: a direction must not have zero length");
  expect(R"({ "lights": [ { "type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "spread": 95 } ], )" + obj +
             "}",
         "/lights/0/spread: ");
  expect(R"({ "lights": [ { "type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "spread": 0 } ], )" + obj +
             "}",
         "is outside (0, 90]");
  expect(R"({ "lights": [ { "type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0] } ], )" + obj + "}",
         "/lights/0: a spot light needs 'spread'");
  expect(R"({ "lights": [ { "type": "point", "position": [0, 1, 0], "attenuation": [0.5, 0] } ], )" + obj + "}",
         "/lights/0/attenuation: needs C1 >= 1");
  expect(R"({ "lights": [ { "type": "point", "position": [0, 1, 0], "direction": [0, 1, 0] } ], )" + obj + "}",
         "/lights/0/direction: unknown key");
  expect(R"({ "lights": [ { "type": "laser" } ], )" + obj + "}", "/lights/0/type");
  expect(R"({ "materials": { "m": { "Od": [1, -1, 0] } }, )" + obj + "}", "/materials/m/Od");
  expect(R"({ "materials": { "m": { "Oe": -3 } }, )" + obj + "}", "/materials/m/Oe");
  expect(R"({ "materials": { "m": { "texture": "bricks.png" } }, )" + obj + "}", "/materials/m/texture");
  expect(R"({ "objects": [ { "prototype": "sphere", "transform": [ { "scale": 2, "translate": [1, 0, 0] } ] } ] })",
         "/objects/0/transform/0: a step has exactly one");
  expect(
      R"({ "objects": [ { "prototype": "sphere", "transform": [ { "rotate": { "axis": [0, 0, 0], "degrees": 3 } } ] } ] })",
      "/objects/0/transform/0/rotate/axis");
  expect(R"({ "objects": [ { "prototype": "sphere", "mesh": "a.obj" } ] })", "/objects/0: an object has exactly one");
  expect(R"({ "objects": [] })", "/objects: expected a list");
  expect(R"({ "render": { "shading": "toon" }, )" + obj + "}", "/render/shading: 'toon' is not one of");
  expect(R"({ "radiosity": { "hemicube": 51 }, )" + obj + "}",
         "/radiosity/hemicube: the hemicube resolution must be even");
  expect(R"({ "radiosity": { "hemicube_points": 17 }, )" + obj + "}", "/radiosity/hemicube_points: at most 16");
  expect(R"({ "radiosity": { "form_factors": "exact" }, )" + obj + "}",
         "/radiosity/form_factors: 'exact' is not one of");
  expect(R"([1, 2])", "/: expected an object");
}

}  // namespace
}  // namespace vks
