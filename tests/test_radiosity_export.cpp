// A radiosity solution as glTF: the Khronos glTF Validator (npm's
// gltf-validator, installed by this test into a folder of its own) finds no
// error and no warning in the file, it declares KHR_materials_unlit, and
// vkscan renders it to the solution's own image within 1/255.
#include <gtest/gtest.h>

#include <fstream>

#include "app/radiosity_gltf.h"
#include "cli_support.h"

namespace vks {
namespace {

// The folder the validator is installed into once (a folder of the tests' own
// in the build tree), or why it cannot be: no node or npm, or no registry.
std::string install_validator(const fs::path& folder) {
  if (run_shell("command -v node > /dev/null && command -v npm > /dev/null").code != 0) return "no node and npm";
  if (fs::exists(folder / "node_modules" / "gltf-validator")) return "";
  fs::create_directories(folder);
  Outcome r = run_shell("npm install --prefix '" + folder.string() +
                        "' --no-audit --no-fund --loglevel=error gltf-validator@2.0.0-dev.3.10");
  return r.code == 0 ? "" : "npm could not install gltf-validator: " + r.output;
}

// The validator's report of `file` as one JSON line.
std::string validate(const fs::path& file, const fs::path& folder, const fs::path& work) {
  std::ofstream(work / "validate.js") << R"(
const fs = require('fs');
const validator = require(process.argv[2]);
validator.validateBytes(new Uint8Array(fs.readFileSync(process.argv[3])), {uri: process.argv[3]}).then((r) => {
  console.log(JSON.stringify({errors: r.issues.numErrors, warnings: r.issues.numWarnings,
                              unlit: (r.info.extensionsUsed || []).includes('KHR_materials_unlit'),
                              first: r.issues.messages.length ? r.issues.messages[0].message : ''}));
});
)";
  return run_shell("node '" + (work / "validate.js").string() + "' '" +
                   (folder / "node_modules" / "gltf-validator").string() + "' '" + file.string() + "'")
      .output;
}

TEST_F(Cli, RadiositySolutionAsGltfValidatesAndRendersToItsImage) {
  const std::string solve = std::string("radiosity ") + VKSCAN_SCENES +
                            "/cornell.json --width 96 --height 96 --hemicube 32 --max-patch-area 5000 -o " +
                            (dir / "solution.png").string();
  ASSERT_EQ(run(solve + " --save-gltf " + (dir / "solution.glb").string()).code, 0);
  ASSERT_EQ(run(solve + " --save-gltf " + (dir / "solution.gltf").string()).code, 0);
  for (const char* file : {"solution.glb", "solution.gltf"}) {
    SCOPED_TRACE(file);
    // Rendered through the solution's camera and background: the solution's image.
    write("shown.json", R"({ "camera": { "eye": [278, 273, -800], "target": [278, 273, 0], "up": [0, 1, 0],
        "fovy": 39.3, "near": 10, "far": 3000 }, "image": { "width": 96, "height": 96, "background": [0, 0, 0] },
        "objects": [ { "mesh": ")" +
                            std::string(file) + R"(" } ] })");
    ASSERT_EQ(run("render " + (dir / "shown.json").string() + " -o " + (dir / "shown.png").string()).code, 0);
    Outcome d = run("diff " + (dir / "shown.png").string() + " " + (dir / "solution.png").string() + " --tolerance 1");
    EXPECT_EQ(d.code, 0) << d.output;
  }
  // The Khronos validator needs node, npm and the npm registry: without them it says why and skips.
  const fs::path folder = fs::path(VKSCAN_BUILD_DIR) / "tests" / "npm";
  if (const std::string why = install_validator(folder); !why.empty()) GTEST_SKIP() << why;
  for (const char* file : {"solution.glb", "solution.gltf"}) {
    const std::string report = validate(dir / file, folder, dir);
    EXPECT_NE(report.find("\"errors\":0,\"warnings\":0,\"unlit\":true"), std::string::npos) << file << ": " << report;
  }
}

// The cut keeps the surface (its area) and puts every piece on one side of
// each channel's 1, so that clamping at the corners equals clamping inside.
TEST(RadiosityGltf, ColorsAreCutWhereAChannelCrossesOne) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.colors = {{0, 0, 0.5f}, {2, 0, 0.5f}, {0, 3, 0.5f}};
  m.triangles = {{0, 1, 2}};
  const Mesh cut = clamped_colors(m);
  EXPECT_GT(cut.triangles.size(), 1u);
  double area = 0;
  for (const glm::uvec3& t : cut.triangles) {
    const glm::vec3 a = cut.positions[t.x], b = cut.positions[t.y], c = cut.positions[t.z];
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k) {
      // The original colors at the piece's corners (linear in x, y) lie on one side of 1.
      auto original = [&](glm::vec3 p) { return glm::vec3(2 * p.x, 3 * p.y, 0.5f)[k]; };
      const float lo = std::min({original(a), original(b), original(c)});
      const float hi = std::max({original(a), original(b), original(c)});
      EXPECT_TRUE(hi <= 1 + 1e-5f || lo >= 1 - 1e-5f) << "channel " << k << ": " << lo << " to " << hi;
    }
    for (uint32_t v : {t.x, t.y, t.z})
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(cut.colors[v][k] >= 0 && cut.colors[v][k] <= 1);
  }
  EXPECT_NEAR(area, 0.5, 1e-6);
}

}  // namespace
}  // namespace vks
