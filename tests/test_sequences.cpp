// Sequences from one `vkscan render`: a turntable's frames against single
// renders from the eye each frame should have, the frame range, the output
// name templates, and PNGs streamed to standard output.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/sequence.h"
#include "cli_support.h"
#include "support.h"
#include "util/image_io.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace vks {
namespace {

const std::string kScene = std::string(VKSCAN_SCENES) + "/showcase.json";
// The start camera: eye - target = (0.4, 0.9, 4.5), turned about +y.
const std::string kView = kScene + " --width 96 --height 64 --target 0,0.3,0 --up 0,1,0 --fovy 45 --near 0.5 --far 20";

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The PNG files one after another in `stream`, split at each IEND chunk.
std::vector<std::string> split_pngs(const std::string& stream) {
  std::vector<std::string> out;
  size_t at = 0;
  while (at + 8 <= stream.size() && stream.compare(at, 8, "\x89PNG\r\n\x1a\n") == 0) {
    size_t pos = at + 8;
    for (bool end = false; !end && pos + 12 <= stream.size();) {
      const auto* b = reinterpret_cast<const unsigned char*>(stream.data() + pos);
      const size_t n = (size_t(b[0]) << 24) | (size_t(b[1]) << 16) | (size_t(b[2]) << 8) | b[3];
      end = stream.compare(pos + 4, 4, "IEND") == 0;
      pos += 12 + n;
    }
    out.push_back(stream.substr(at, pos - at));
    at = pos;
  }
  EXPECT_EQ(at, stream.size()) << "nothing but PNGs";
  return out;
}

// Frame k of 8 turns the eye by 45 k degrees counter-clockwise seen from
// above (right-handed about +up): after 90 degrees the eye that was at +z is
// at +x. Each frame equals `vkscan render --eye` from there, byte for byte.
TEST_F(Cli, TurntableFramesAreTheEyeTurnedAboutUp) {
  Outcome r = run("render " + kView + " --eye 0.4,1.2,4.5 --turntable 8 -o " + (dir / "t_{frame:02}.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(fs::exists(dir / ("t_0" + std::to_string(k) + ".png"))) << k;
  const std::pair<int, const char*> turned[] = {
      {0, "0.4,1.2,4.5"}, {2, "4.5,1.2,-0.4"}, {4, "-0.4,1.2,-4.5"}, {6, "-4.5,1.2,0.4"}};
  for (auto [k, eye] : turned) {
    const std::string single = (dir / ("single_" + std::to_string(k) + ".png")).string();
    ASSERT_EQ(run("render " + kView + " --eye " + std::string(eye) + " -o " + single).code, 0);
    EXPECT_EQ(bytes_of(single), bytes_of(dir / ("t_0" + std::to_string(k) + ".png"))) << "frame " << k;
  }
  EXPECT_NE(bytes_of(dir / "t_01.png"), bytes_of(dir / "t_00.png"));
}

TEST_F(Cli, FrameRangeAndTemplatesNameTheFrames) {
  Outcome r = run("render " + kView + " --eye 0.4,1.2,4.5 --turntable 8 --frames 3:5 -o " +
                  (dir / "f{frame}.png").string() + " --aov depth=" + (dir / "d{frame:03}.pfm").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<std::string> names;
  for (auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"d003.pfm", "d004.pfm", "f3.png", "f4.png"}));
  EXPECT_EQ(frame_name("-o", "a{frame:04}b.png", 7), "a0007b.png");
  EXPECT_THROW(frame_name("-o", "a{frame:04}b{frame}.png", 7), std::invalid_argument);
  EXPECT_EQ(frame_name("-o", "x{frame:01}.png", 12), "x12.png");
}

TEST_F(Cli, SequenceOutputsNeedTheirFrameNumber) {
  const std::string seq = "render " + kView + " --turntable 4 ";
  const std::pair<std::string, std::string> cases[] = {
      {seq + "-o " + out, "-o " + out + ": a sequence needs {frame} in the name"},
      {seq + "-o " + (dir / "{frame}.png").string() + " --aov depth=" + (dir / "d.pfm").string(),
       "--aov depth= " + (dir / "d.pfm").string() + ": a sequence needs {frame}"},
      {seq + "-o " + (dir / "{fr}.png").string(), "braces may only hold {frame} or {frame:0W}"},
      {seq + "-o " + (dir / "{frame:4}.png").string(), "braces may only hold"},
      {seq + "--frames 2:9 -o " + (dir / "{frame}.png").string(), "--frames 2:9: the turntable has frames 0 to 3"},
      {seq + "--frames 3:3 -o " + (dir / "{frame}.png").string(), "--frames 3:3: expected A:B with A < B"},
      {seq + "--frames x -o " + (dir / "{frame}.png").string(), "--frames x: expected A:B"},
      {"render " + kView + " --frames 0:2 -o " + (dir / "{frame}.png").string(), "a sequence needs --turntable N"},
      {seq + "-o - --stats", "--stats: -o - writes the images to standard output"},
      {seq + "--turntable 0 -o " + (dir / "{frame}.png").string(), "--turntable"},
  };
  for (auto& [args, message] : cases) {
    Outcome r = run(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_NE(r.output.find(message), std::string::npos) << "expected '" << message << "' in:\n" << r.output;
    EXPECT_TRUE(fs::is_empty(dir)) << args;
  }
}

// -o - writes the frames as one PNG after another (what `ffmpeg -f image2pipe`
// reads), the same bytes as the files, and nothing else on standard output.
TEST_F(Cli, FramesStreamToStandardOutput) {
  const std::string stream = (dir / "stream").string();
  Outcome r = run_shell(std::string("VKSCAN_VALIDATION=1 ") + VKSCAN_EXE + " render " + kView +
                        " --eye 0.4,1.2,4.5 --turntable 4 -o - > " + stream);
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_EQ(run("render " + kView + " --eye 0.4,1.2,4.5 --turntable 4 -o " + (dir / "{frame}.png").string()).code, 0);
  const std::vector<std::string> pngs = split_pngs(bytes_of(stream));
  ASSERT_EQ(pngs.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(pngs[size_t(k)], bytes_of(dir / (std::to_string(k) + ".png"))) << k;
}

// A turntable's motion AOV takes each pixel of frame k to where its surface
// point was in frame k - 1. The oracle: the point rebuilt from the depth AOV
// through frame k's camera, projected through frame k - 1's (both written
// here with GLM from the turned eyes). Frame 0 moves against itself (all 0),
// and a range starting later still moves against the frame before.
TEST_F(Cli, TurntableMotionIsWhereThePointWasTheFrameBefore) {
  const std::string seq = "render " + kView + " --eye 0.4,1.2,4.5 --turntable 24 ";
  ASSERT_EQ(run(seq + "--frames 0:3 -o " + (dir / "f{frame}.png").string() +
                " --aov motion=" + (dir / "m{frame}.pfm").string() + " --aov depth=" + (dir / "d{frame}.pfm").string())
                .code,
            0);
  ASSERT_EQ(run(seq + "--frames 2:3 -o " + (dir / "g{frame}.png").string() +
                " --aov motion=" + (dir / "n{frame}.pfm").string())
                .code,
            0);
  const PfmImage m0 = read_pfm((dir / "m0.pfm").string()), m2 = read_pfm((dir / "m2.pfm").string());
  const PfmImage depth = read_pfm((dir / "d2.pfm").string());
  ASSERT_EQ(m2.channels, 3);
  for (float v : m0.pixels) ASSERT_EQ(v, 0.0f);
  EXPECT_EQ(read_pfm((dir / "n2.pfm").string()).pixels, m2.pixels);
  const int w = m2.width, h = m2.height;
  const double n = 0.5, f = 20, t = 1 / std::tan(glm::radians(22.5));
  auto view = [&](int k) {  // eye - target = (0.4, 0.9, 4.5) turned by 15 k degrees about +y
    const double a = glm::radians(15.0 * k);
    const glm::dvec3 target(0, double(0.3f), 0), v = glm::dvec3(double(0.4f), double(1.2f), 4.5) - target;
    const glm::dvec3 eye =
        target + glm::dvec3(v.x * std::cos(a) + v.z * std::sin(a), v.y, -v.x * std::sin(a) + v.z * std::cos(a));
    return glm::lookAt(glm::dvec3(glm::vec3(eye)), target, glm::dvec3(0, 1, 0));
  };
  const glm::dmat4 world_from_view2 = glm::inverse(view(2)), view1 = view(1);
  int drawn = 0, close = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t q = size_t(y) * w + x;
      const double z = depth.pixels[q];
      if (z == 0) {
        EXPECT_EQ(m2.pixels[3 * q], 0.0f) << "the background";
        continue;
      }
      ++drawn;
      const double d = n * f / (z * (f - n) + n);  // the reversed depth's distance along the view axis
      const double xn = 2 * (x + 0.5) / w - 1, yn = 1 - 2 * (y + 0.5) / h;
      const glm::dvec4 p = world_from_view2 * glm::dvec4(xn * d * double(w) / h / t, yn * d / t, -d, 1);
      const glm::dvec4 v1 = view1 * p;  // in frame 1's view: project as its camera does
      const double u = (t * h / w * v1.x / -v1.z + 1) * 0.5 * w, vv = (1 - t * v1.y / -v1.z) * 0.5 * h;
      close +=
          std::abs(u - (x + 0.5) - m2.pixels[3 * q]) < 0.05 && std::abs(vv - (y + 0.5) - m2.pixels[3 * q + 1]) < 0.05;
    }
  EXPECT_GT(drawn, w * h / 3);
  EXPECT_GT(close, drawn * 99 / 100);
}

// The pipe the docs show: ffmpeg reads the stream as images and encodes them
// into an MP4 file whose frames ffprobe counts (Debian's ffmpeg, installed by
// .ci/install).
TEST_F(Cli, StreamEncodesWithFfmpeg) {
  if (run_shell("command -v ffmpeg && command -v ffprobe").code != 0) {
    if (test::in_ci()) FAIL() << "CI=true and no ffmpeg";
    GTEST_SKIP() << "no ffmpeg";
  }
  const std::string mp4 = (dir / "turn.mp4").string();
  Outcome r =
      run_shell(std::string("VKSCAN_VALIDATION=1 ") + VKSCAN_EXE + " render " + kView +
                " --eye 0.4,1.2,4.5 --turntable 6 -o - | ffmpeg -v error -f image2pipe -framerate 24 -i - " + mp4);
  ASSERT_EQ(r.code, 0) << r.output;
  Outcome frames = run_shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height -of csv=p=0 " +
      mp4);
  ASSERT_EQ(frames.code, 0) << frames.output;
  EXPECT_EQ(frames.output, "96,64,6\n");
}

// A sequence uploads its textures once (and keeps its shadow maps where
// they hold): each frame still equals the same frame from a process of its own.
TEST_F(Cli, KeptTexturesAndShadowMapsGiveEachFrameAsAProcessOfItsOwn) {
  for (const char* scene : {"textured.json", "bump.json", "spot.json"}) {
    SCOPED_TRACE(scene);
    const std::string args =
        "render " + std::string(VKSCAN_SCENES) + "/" + scene + " --width 96 --height 64 --turntable 6 ";
    ASSERT_EQ(run(args + "--frames 0:3 -o " + (dir / "s{frame}.png").string()).code, 0);
    for (int k = 0; k < 3; ++k) {
      const std::string frames = std::to_string(k) + ":" + std::to_string(k + 1);
      ASSERT_EQ(run(args + "--frames " + frames + " -o " + (dir / "p{frame}.png").string()).code, 0);
      const std::string name = std::to_string(k) + ".png";
      EXPECT_EQ(bytes_of(dir / ("s" + name)), bytes_of(dir / ("p" + name))) << "frame " << k;
    }
  }
}

// The shadow maps depend on the lights, the geometry and its transforms, not
// on the camera: a turntable renders them for its first frame only (and its
// frames still equal single renders, above); an animated object renders
// them again each frame.
TEST_F(Cli, ATurntableKeepsItsShadowMapsAndAMovingObjectRendersThem) {
  auto kept_per_frame = [&](const std::string& args) {
    Outcome r = run("render " + args + " --stats --json -o " + (dir / "k{frame}.png").string());
    EXPECT_EQ(r.code, 0) << r.output;
    std::vector<int> kept;
    for (size_t at = r.output.find("\"shadow_maps_kept\":"); at != std::string::npos;
         at = r.output.find("\"shadow_maps_kept\":", at + 1))
      kept.push_back(r.output.compare(at + 19, 4, "true") == 0);
    return kept;
  };
  EXPECT_EQ(kept_per_frame(kView + " --eye 0.4,1.2,4.5 --turntable 4"), (std::vector<int>{0, 1, 1, 1}));
  EXPECT_EQ(kept_per_frame(std::string(VKSCAN_SCENES) + "/animated.json --width 64 --height 48 --frames 0:3"),
            (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(kept_per_frame(std::string(VKSCAN_SCENES) + "/animated.json --width 64 --height 48 --frames 0:2 "
                                                        "--backend cpu"),
            (std::vector<int>{0, 0}));
}

}  // namespace
}  // namespace vks
