// Animation: the samplers against their formulas, each kind of track posed
// from a scene file, glTF channels against frames whose transforms are
// written by hand, the motion of an animated object, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "cli_support.h"
#include "scene/animation.h"
#include "scene/scene.h"
#include "util/image_io.h"

namespace vks {
namespace {

Keyframes keys(Interpolation interpolation, int width, std::vector<double> times, std::vector<double> values) {
  Keyframes k;
  k.interpolation = interpolation, k.width = width, k.rotation = width == 4;
  k.times = std::move(times), k.values = std::move(values);
  return k;
}

// The cubic Hermite basis, as glTF's specification writes it.
double hermite(double p0, double m0, double p1, double m1, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}

TEST(Animation, VectorSamplersEqualTheirFormulas) {
  const std::vector<double> times{0, 1, 3};
  const std::vector<double> values{0, 10, -1, 2, 20, -1, 8, 0, 5};
  const Keyframes step = keys(Interpolation::step, 3, times, values);
  const Keyframes linear = keys(Interpolation::linear, 3, times, values);
  const Keyframes cubic = keys(Interpolation::cubic, 3, times, values);
  for (const Keyframes* k : {&step, &linear, &cubic})
    for (size_t i = 0; i < 3; ++i) {  // at the keys, and clamped outside them
      EXPECT_EQ(sample(*k, times[i]), std::vector<double>(values.begin() + 3 * i, values.begin() + 3 * i + 3));
      EXPECT_EQ(sample(*k, -5)[1], 10.0);
      EXPECT_EQ(sample(*k, 7)[2], 5.0);
    }
  EXPECT_EQ(sample(step, 0.99)[0], 0.0);
  EXPECT_EQ(sample(step, 2.5)[1], 20.0);
  EXPECT_DOUBLE_EQ(sample(linear, 0.25)[0], 0.5);
  EXPECT_DOUBLE_EQ(sample(linear, 2.0)[1], 10.0);  // halfway from 20 to 0
  // Catmull-Rom: tangents (p[i+1] - p[i-1]) / (t[i+1] - t[i-1]), one-sided at the ends, per second.
  const double m0 = (2 - 0) / 1.0, m1 = (8 - 0) / 3.0, m2 = (8 - 2) / 2.0;
  EXPECT_NEAR(sample(cubic, 0.4)[0], hermite(0, m0 * 1, 2, m1 * 1, 0.4), 1e-12);
  EXPECT_NEAR(sample(cubic, 1.5)[0], hermite(2, m1 * 2, 8, m2 * 2, 0.25), 1e-12);
  // glTF's CUBICSPLINE: in-tangent, value, out-tangent per key; the interval scales the tangents.
  const Keyframes spline = keys(Interpolation::cubic_spline, 1, {1, 3}, {9, 4, -2, 6, 7, 9});
  EXPECT_EQ(sample(spline, 1)[0], 4.0);
  EXPECT_EQ(sample(spline, 3)[0], 7.0);
  EXPECT_NEAR(sample(spline, 2.5)[0], hermite(4, 2 * -2, 7, 2 * 6, 0.75), 1e-12);
}

TEST(Animation, RotationsSlerpAlongTheShorterArc) {
  // Rotations about one axis: slerp from a to b degrees is the rotation by a + s (b - a).
  const glm::dvec4 a = axis_angle_quaternion({1, 2, 2}, 20), b = axis_angle_quaternion({1, 2, 2}, 140);
  const Keyframes k = keys(Interpolation::linear, 4, {0, 2}, {a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w});
  for (double t : {0.0, 0.3, 1.0, 1.7, 2.0}) {
    const glm::dvec4 want = axis_angle_quaternion({1, 2, 2}, 20 + t / 2 * 120);
    const std::vector<double> q = sample(k, t);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(q[size_t(i)], want[i], 1e-12) << t;
  }
  // 350 degrees is -10: the way from 0 is 10 degrees back, not 350 forward.
  const glm::dvec4 z = axis_angle_quaternion({0, 0, 1}, 0), w = axis_angle_quaternion({0, 0, 1}, 350);
  const std::vector<double> q =
      sample(keys(Interpolation::linear, 4, {0, 1}, {z.x, z.y, z.z, z.w, w.x, w.y, w.z, w.w}), 0.5);
  const glm::dvec4 want = axis_angle_quaternion({0, 0, 1}, -5);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(q[size_t(i)], want[i], 1e-12);
}

class AnimationCli : public Cli {
 protected:
  // `vkscan render ARGS` fails with `fragment` in its message and writes no file.
  void expect_failure(const std::string& args, const std::string& fragment) {
    Outcome r = run("render " + args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << "expected '" << fragment << "' in:\n" << r.output;
    for (auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".png") << args;
  }
};

// Every kind of track, read from a scene file and posed: each value the
// sampler's at that time, objects moved by T R S after their own transform.
TEST_F(AnimationCli, EachTrackKindPosesTheScene) {
  const std::string path = write("a.json", R"({
    "camera": { "eye": [0, 0, 5], "up": [0, 1, 0] },
    "lights": [ { "type": "ambient" }, { "type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "spread": 30 } ],
    "objects": [ { "prototype": "cube", "name": "box", "transform": [ { "translate": [0, 1, 0] } ] } ],
    "animation": { "fps": 10, "tracks": [
      { "camera": "eye", "keys": [ { "time": 0, "value": [0, 0, 5] }, { "time": 2, "value": [4, 0, 5] } ] },
      { "camera": "fovy", "interpolation": "step", "keys": [ { "time": 0, "value": 40 }, { "time": 1, "value": 60 } ] },
      { "object": "box", "property": "rotate", "keys": [ { "time": 0, "value": { "axis": [0, 1, 0], "degrees": 0 } },
                                                       { "time": 2, "value": [0, 0.7071068, 0, 0.7071068] } ] },
      { "object": 0, "property": "scale", "keys": [ { "time": 0, "value": 1 }, { "time": 2, "value": [3, 1, 1] } ] },
      { "object": 0, "property": "translate", "interpolation": "cubic",
        "keys": [ { "time": 0, "value": [0, 0, 0] }, { "time": 1, "value": [1, 0, 0] }, { "time": 2, "value": [1, 1, 0] } ] },
      { "light": 1, "property": "position", "keys": [ { "time": 0, "value": [0, 4, 0] }, { "time": 2, "value": [2, 4, 0] } ] },
      { "light": 1, "property": "direction", "keys": [ { "time": 0, "value": [0, -1, 0] }, { "time": 2, "value": [-1, 0, 0] } ] },
      { "light": 1, "property": "intensity", "keys": [ { "time": 0, "value": 1 }, { "time": 2, "value": [0, 1, 2] } ] } ] } })");
  Scene s = load_scene_json(path);
  ASSERT_EQ(s.animations.size(), 1u);
  const Animation& a = s.animations[0];
  EXPECT_EQ(frame_range(a, a.fps), (std::array<int, 2>{0, 21}));  // 0 to 2 s at 10 frames a second
  const RestPose rest = rest_pose(s);
  pose_scene(s, rest, a, 0.5);
  EXPECT_EQ(*s.camera.eye, glm::vec3(1, 0, 5));
  EXPECT_EQ(*s.camera.fovy, 40.0f);
  const Light& l = s.lights[1];
  EXPECT_FLOAT_EQ(l.px, 0.5f);
  const glm::vec3 d = glm::normalize(glm::vec3(-0.25f, -0.75f, 0));  // the lerp, made a direction again
  EXPECT_NEAR(l.dx, d.x, 1e-6);
  EXPECT_NEAR(l.dy, d.y, 1e-6);
  EXPECT_FLOAT_EQ(l.b, 1.25f);
  // translate: Catmull-Rom with tangents (1, 0, 0) / 1 at 0 and (1, 1, 0) / 2 at 1.
  const glm::vec3 t(float(hermite(0, 1, 1, 0.5, 0.5)), float(hermite(0, 0, 0, 0.5, 0.5)), 0);
  const glm::mat4 want = glm::translate(glm::mat4(1), t) *
                         glm::rotate(glm::mat4(1), glm::radians(22.5f), glm::vec3(0, 1, 0)) *
                         glm::scale(glm::mat4(1), glm::vec3(1.5f, 1, 1)) * glm::translate(glm::mat4(1), {0, 1, 0});
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(s.meshes[0].model[c][r], want[c][r], 1e-5) << c << r;
  pose_scene(s, rest, a, 1.0);
  EXPECT_EQ(*s.camera.fovy, 60.0f);  // step: the new key's value from its time on
  pose_scene(s, rest, a, 9.0);       // after the last key: the last values
  EXPECT_EQ(*s.camera.eye, glm::vec3(4, 0, 5));
  EXPECT_EQ(s.lights[1].px, 2.0f);
}

// A glTF file written by the specification: a parent node translated
// (LINEAR) with a child rotated (STEP), and a node scaled (CUBICSPLINE). Each
// frame at --fps 2 looks like a still file whose nodes' matrices are written
// here from the samplers' values at that time.
class GltfAnimation : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    const float data[] = {
        -0.4f, -0.4f, 0, 0.4f, -0.4f, 0, 0.4f,       0.4f,       0, -0.4f, 0.4f, 0,  // a square facing +z
        0,     1,     2,                                                             // times of the translation
        0,     0,     0, 1,    0,     0, 1,          -1,         0,                  // LINEAR translations
        0,     1,                                                                    // times of the rotation and scale
        0,     0,     0, 1,    0,     0, 0.7071068f, 0.7071068f,  // STEP rotations: 0, 90 degrees about z
        0,     0,     0, 1,    1,     1, 1,          -1,         0, 0,     2,    0,
        0.5f,  1.5f,  1, 0,    0,     0};  // CUBICSPLINE scales
    const uint16_t idx[] = {0, 1, 2, 0, 2, 3};
    std::ofstream bin(dir / "quad.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(data), sizeof(data));
    bin.write(reinterpret_cast<const char*>(idx), sizeof(idx));
    bin.close();
    // Float offsets: positions 0, times 12, translations 15, times 24, rotations 26, scales 34; indices at 52 floats.
    write("anim.gltf", R"({ "asset": { "version": "2.0" }, "scene": 0, "scenes": [ { "nodes": [0, 2] } ],
      "nodes": [ { "mesh": 0, "children": [1] }, { "mesh": 0, "translation": [0, 0.9, 0] },
                 { "mesh": 0, "translation": [-1.2, 0, 0] } ],
      "meshes": [ { "primitives": [ { "attributes": { "POSITION": 0 }, "indices": 1 } ] } ],
      "animations": [ { "name": "move", "channels": [
          { "sampler": 0, "target": { "node": 0, "path": "translation" } },
          { "sampler": 1, "target": { "node": 1, "path": "rotation" } },
          { "sampler": 2, "target": { "node": 2, "path": "scale" } } ],
        "samplers": [ { "input": 2, "output": 3 }, { "input": 4, "output": 5, "interpolation": "STEP" },
                      { "input": 4, "output": 6, "interpolation": "CUBICSPLINE" } ] } ],
      "buffers": [ { "uri": "quad.bin", "byteLength": 220 } ],
      "bufferViews": [ { "buffer": 0, "byteOffset": 0, "byteLength": 48 }, { "buffer": 0, "byteOffset": 208, "byteLength": 12 },
                       { "buffer": 0, "byteOffset": 48, "byteLength": 12 }, { "buffer": 0, "byteOffset": 60, "byteLength": 36 },
                       { "buffer": 0, "byteOffset": 96, "byteLength": 8 }, { "buffer": 0, "byteOffset": 104, "byteLength": 32 },
                       { "buffer": 0, "byteOffset": 136, "byteLength": 72 } ],
      "accessors": [
        { "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.4, -0.4, 0], "max": [0.4, 0.4, 0] },
        { "bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR" },
        { "bufferView": 2, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [0], "max": [2] },
        { "bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3" },
        { "bufferView": 4, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1] },
        { "bufferView": 5, "componentType": 5126, "count": 2, "type": "VEC4" },
        { "bufferView": 6, "componentType": 5126, "count": 6, "type": "VEC3" } ] })");
  }

  // The still file at time t: each node's world matrix from the samplers' formulas.
  std::string still(double t, const std::string& name) {
    const glm::dvec3 p = t <= 1 ? glm::dvec3(t, 0, 0) : glm::dvec3(1, -(t - 1), 0);  // LINEAR
    const double angle = t < 1 ? 0 : 90;                                             // STEP
    const double s = std::min(t, 1.0);                                               // CUBICSPLINE, dt = 1
    const glm::dvec3 scale(hermite(1, 1, 0.5, 0, s), hermite(1, -1, 1.5, 2, s), 1);
    const glm::dmat4 parent = glm::translate(glm::dmat4(1), p);
    const glm::dmat4 child = parent * glm::translate(glm::dmat4(1), {0, 0.9, 0}) *
                             glm::rotate(glm::dmat4(1), glm::radians(angle), glm::dvec3(0, 0, 1));
    const glm::dmat4 scaled = glm::translate(glm::dmat4(1), {-1.2, 0, 0}) * glm::scale(glm::dmat4(1), scale);
    auto matrix = [](const glm::dmat4& m) {
      std::string numbers = "[";
      for (int i = 0; i < 16; ++i) {
        if (i) numbers += ", ";
        numbers += std::to_string(glm::value_ptr(m)[i]);
      }
      return numbers + "]";
    };
    std::string text = bytes("anim.gltf");
    const std::string nodes = R"("nodes": [ { "mesh": 0, "matrix": )" + matrix(parent) +
                              R"( }, { "mesh": 0, "matrix": )" + matrix(child) + R"( }, { "mesh": 0, "matrix": )" +
                              matrix(scaled) + " } ],";
    const size_t a = text.find("\"nodes\": [ {"), b = text.find("\"meshes\"");
    text = text.substr(0, a) + nodes + text.substr(b);
    const std::string roots = R"("nodes": [0, 2])";
    text.replace(text.find(roots), roots.size(), R"("nodes": [0, 1, 2])");
    const size_t anims = text.find("\"animations\""), buffers = text.find("\"buffers\"");
    return write(name, text.substr(0, anims) + text.substr(buffers));
  }
  std::string bytes(const std::string& name) {
    std::ifstream in(dir / name);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  const std::string view = " --width 160 --height 120 --eye 0,0,6 --target 0,0,0 --fovy 45 --backend cpu";
};

TEST_F(GltfAnimation, FramesMatchTransformsWrittenByHand) {
  const std::string frames = (dir / "f{frame}.png").string();
  Outcome r = run("render " + (dir / "anim.gltf").string() + view + " --animation move --fps 2 -o " + frames);
  ASSERT_EQ(r.code, 0) << r.output;
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    const std::string n = std::to_string(k), hand = (dir / ("hand" + n + ".png")).string();
    const std::string frame = (dir / ("f" + n + ".png")).string();
    ASSERT_EQ(run("render " + still(0.5 * k, "still" + n + ".gltf") + view + " -o " + hand).code, 0);
    // Vertices placed by the node matrices (the still file) or the model matrix (the animation) round
    // differently in the last bit: an edge pixel or two may change.
    Outcome d = run("diff " + frame + " " + hand + " --tolerance 2 --max-fraction 0.002");
    EXPECT_EQ(d.code, 0) << d.output;
  }
  EXPECT_FALSE(fs::exists(dir / "f5.png"));
  // Without --animation the file is still: its rest pose, as the frame at time 0.
  ASSERT_EQ(run("render " + (dir / "anim.gltf").string() + view + " -o " + (dir / "rest.png").string()).code, 0);
  EXPECT_EQ(run("diff " + (dir / "rest.png").string() + " " + (dir / "hand0.png").string() +
                " --tolerance 2 --max-fraction 0.002")
                .code,
            0);
}

TEST_F(GltfAnimation, FpsAndTheAnimationByIndexSetTheFrames) {
  Outcome r = run("render " + (dir / "anim.gltf").string() + view + " --animation 0 --fps 4 --frames 7:9 -o " +
                  (dir / "g{frame:02}.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "g07.png"));
  EXPECT_TRUE(fs::exists(dir / "g08.png"));  // 2 s at 4 frames a second: frames 0 to 8
  const std::string hand = (dir / "hand.png").string();
  ASSERT_EQ(run("render " + still(1.75, "still.gltf") + view + " -o " + hand).code, 0);
  EXPECT_EQ(run("diff " + (dir / "g07.png").string() + " " + hand + " --tolerance 2 --max-fraction 0.002").code, 0);
}

// An object turning about the view axis at 10 degrees a frame: the motion
// AOV is the rotation field about the image's centre at every pixel it
// covers, and exactly 0 on the object that stands still.
TEST_F(AnimationCli, MotionOfAnObjectTurningAboutTheViewAxis) {
  const std::string scene = write("spin.json", R"({
    "camera": { "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 40, "near": 1, "far": 10 },
    "image": { "width": 96, "height": 96 },
    "lights": [ { "type": "ambient", "intensity": 1 } ],
    "objects": [ { "polygons": [ [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]] ], "name": "spinner" },
                 { "prototype": "cube", "transform": [ { "scale": 0.1 }, { "translate": [1.5, 1.5, 0] } ] } ],
    "animation": { "fps": 4, "tracks": [ { "object": "spinner", "property": "rotate", "keys": [
      { "time": 0, "value": { "axis": [0, 0, 1], "degrees": 0 } }, { "time": 1, "value": { "axis": [0, 0, 1], "degrees": 40 } } ] } ] } })");
  Outcome r = run("render " + scene + " --frames 2:3 -o " + (dir / "f{frame}.png").string() + " --aov motion=" +
                  (dir / "m{frame}.pfm").string() + " --aov object=" + (dir / "o{frame}.pfm").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const PfmImage m = read_pfm((dir / "m2.pfm").string()), o = read_pfm((dir / "o2.pfm").string());
  const double theta = glm::radians(10.0);
  int spinning = 0, still = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const size_t q = size_t(y) * m.width + x;
      const float dx = m.pixels[3 * q], dy = m.pixels[3 * q + 1];
      if (o.pixels[o.channels * q] != 1) {  // the cube, or the background: nothing moved
        EXPECT_EQ(dx, 0.0f);
        EXPECT_EQ(dy, 0.0f);
        still += o.pixels[o.channels * q] == 2;
        continue;
      }
      // Turned back by 10 degrees counter-clockwise about +z, seen with y down.
      const double u = x + 0.5 - 48, v = y + 0.5 - 48;
      const double pu = u * std::cos(theta) - v * std::sin(theta), pv = u * std::sin(theta) + v * std::cos(theta);
      EXPECT_NEAR(dx, pu - u, 1e-3) << x << "," << y;
      EXPECT_NEAR(dy, pv - v, 1e-3) << x << "," << y;
      ++spinning;
    }
  EXPECT_GT(spinning, 96 * 96 / 4);
  EXPECT_GT(still, 4);
}

TEST_F(AnimationCli, BadInputGetsOneMessage) {
  auto scene = [&](const std::string& tracks, const std::string& extra = "") {
    return write("bad.json", R"({ "lights": [ { "type": "ambient" } ], "objects": [ { "prototype": "cube" } ],
      "animation": { )" + extra + R"("tracks": [ )" +
                                 tracks + " ] } }");
  };
  const std::string key0 = R"({ "time": 0, "value": [0, 0, 0] })", key1 = R"({ "time": 1, "value": [1, 0, 0] })";
  const std::string frames = " -o " + (dir / "f{frame}.png").string();
  expect_failure(scene(R"({ "sun": "eye", "keys": [)" + key0 + "] }") + frames,
                 "/animation/tracks/0: a track moves exactly one of camera, object, light");
  expect_failure(scene(R"({ "object": 0, "property": "color", "keys": [)" + key0 + "] }") + frames,
                 "/animation/tracks/0/property: 'color' is not one of translate, rotate, scale");
  expect_failure(scene(R"({ "camera": "zoom", "keys": [)" + key0 + "] }") + frames,
                 "/animation/tracks/0/camera: 'zoom' is not one of eye, target, up, fovy");
  expect_failure(scene(R"({ "camera": "eye", "keys": [)" + key1 + ", " + key0 + "] }") + frames,
                 "/animation/tracks/0/keys/1/time: key 1 at 0.000000 s is not after key 0 at 1.000000 s");
  expect_failure(
      scene(R"({ "object": 0, "property": "rotate", "keys": [ { "time": 0, "value": [0, 0, 0, 0] } ] })") + frames,
      "/animation/tracks/0/keys/0/value: a quaternion of length 0 is no rotation");
  expect_failure(scene(R"({ "light": 0, "property": "position", "keys": [)" + key0 + "] }") + frames,
                 "/animation/tracks/0/property: this light has no position");
  expect_failure(scene(R"({ "object": 3, "property": "scale", "keys": [)" + key0 + "] }") + frames,
                 "/animation/tracks/0/object: no object 3 (the scene has 1)");
  const std::string good = scene(R"({ "camera": "eye", "keys": [)" + key0 + ", " + key1 + "] }", R"("fps": 4, )");
  expect_failure(good + " --frames 3:9" + frames, "--frames 3:9: outside the animation, whose frames are 0 to 4");
  expect_failure(good + " -o " + (dir / "f{frame}_{frame}.png").string(), "the frame's number may appear once");
  expect_failure(good + " --turntable 4" + frames, "--turntable: the scene plays an animation");
  expect_failure(good + " --animation walk" + frames, "--animation walk: the scene's animations are 0 'animation'");
  expect_failure(std::string(VKSCAN_SCENES) + "/spot.json --fps 10" + frames, "--fps: no animation plays");
  expect_failure(good + " -o " + out, "a sequence needs {frame} in the name");
  // One frame of it, picked with --frames, needs no number in its name.
  Outcome one = run("render " + good + " --frames 1:2 -o " + out);
  EXPECT_EQ(one.code, 0) << one.output;
  EXPECT_TRUE(fs::exists(out));
}

// A scene file's animation plays by default, --animation none renders it still.
TEST_F(AnimationCli, TheExampleSceneAnimatesAndStopsOnRequest) {
  const std::string scene = std::string(VKSCAN_SCENES) + "/animated.json";
  Outcome r = run("render " + scene + " --width 64 --height 48 --frames 0:2 -o " + (dir / "f{frame}.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_EQ(run("render " + scene + " --width 64 --height 48 --animation none -o " + out).code, 0);
  std::ifstream a(dir / "f0.png", std::ios::binary), b(dir / "f1.png", std::ios::binary);
  const std::string fa((std::istreambuf_iterator<char>(a)), {}), fb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_NE(fa, fb);
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace vks
