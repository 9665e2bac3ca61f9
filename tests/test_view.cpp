// `vkscan view` under Xvfb, driven by xdotool as a user drives it: the
// window's pixels (read back from the X server with xwd) equal `vkscan
// render` of the same scene, camera and size, after keys, a resize and edits
// on disk; q quits with status 0; without a display the exit status is 2.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stb/stb_image.h>

#include "cli_support.h"

namespace vks {
namespace {

struct Rgb {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // rows top to bottom, red, green, blue
};

uint32_t big_endian(const std::string& s, size_t at) {
  auto b = [&](size_t i) { return uint32_t(uint8_t(s[at + i])); };
  return (b(0) << 24) | (b(1) << 16) | (b(2) << 8) | b(3);
}

// An XWD file of a 24- or 32-bit TrueColor window (what xwd writes from Xvfb).
Rgb parse_xwd(const std::string& s) {
  Rgb out;
  if (s.size() < 100) return out;
  auto field = [&](int i) { return big_endian(s, size_t(4 * i)); };
  const uint32_t header = field(0), bpp = field(11), line = field(12), ncolors = field(19), order = field(7);
  const uint32_t masks[3] = {field(14), field(15), field(16)};
  out.width = int(field(4)), out.height = int(field(5));
  const size_t data = header + size_t(ncolors) * 12;
  if (bpp != 32 || s.size() < data + size_t(line) * out.height) return Rgb{};
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const size_t at = data + size_t(y) * line + size_t(x) * 4;
      uint32_t p = 0;
      for (int i = 0; i < 4; ++i)
        p |= uint32_t(uint8_t(s[at + size_t(i)])) << (order == 0 ? 8 * i : 8 * (3 - i));  // 0: LSBFirst
      for (uint32_t m : masks) {
        int shift = 0;
        while (m && !((m >> shift) & 1)) ++shift;
        out.pixels.push_back(uint8_t((p & m) >> shift));
      }
    }
  return out;
}

Rgb read_png_rgb(const std::string& path) {
  Rgb out;
  int c = 0;
  unsigned char* px = stbi_load(path.c_str(), &out.width, &out.height, &c, 3);
  if (px) out.pixels.assign(px, px + size_t(out.width) * out.height * 3);
  stbi_image_free(px);
  return out;
}

bool have(const char* tool) { return run_shell(std::string("command -v ") + tool + " > /dev/null").code == 0; }

class View : public Cli {
 protected:
  void SetUp() override {
    if (!have("Xvfb") || !have("xdotool") || !have("xwd")) GTEST_SKIP() << "needs xvfb, xdotool and x11-apps";
    Cli::SetUp();
    // Xvfb picks a free display itself and says which (-displayfd). Two
    // starting at once (ctest -j2) can both take the same display, one lock
    // file judged stale by the other: the test processes start theirs one
    // at a time, the lock held until the display answers.
    const int lock = ::open("/tmp/vkscan_tests_xvfb.lock", O_CREAT | O_RDWR, 0666);
    if (lock >= 0) ::flock(lock, LOCK_EX);
    struct Unlock {
      int fd;
      ~Unlock() {
        if (fd >= 0) ::close(fd);  // closing releases the lock
      }
    } unlock{lock};
    // A server that said its display but does not answer on it (seen on a
    // machine where an earlier server's display was left half-released) is
    // replaced, up to three times.
    for (int attempt = 0; attempt < 3 && !answers(); ++attempt) {
      stop_xvfb();
      display.clear();
      start_xvfb();
    }
    ASSERT_TRUE(answers()) << "Xvfb did not start or does not answer on " << display;
  }
  // -noreset: by default the server resets when its last client leaves (each
  // xdotool call is one), and a client connecting during that reset is
  // dropped before it is accepted: vkscan's "Failed to open display".
  void start_xvfb() {
    const std::string file = (dir / "display").string();
    fs::remove(file);
    xvfb = std::stoi(run_shell("Xvfb -displayfd 3 -screen 0 640x480x24 -nolisten tcp -noreset 3> '" + file +
                               "' > /dev/null 2>&1 & echo $!")
                         .output);
    for (int i = 0; i < 1200 && display.empty(); ++i) {  // a loaded machine starts it slowly
      std::ifstream in(file);
      std::string number;
      if (std::getline(in, number) && !number.empty()) display = std::string(":").append(number);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    for (int i = 0; i < 100 && !display.empty() && !answers(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Stops the server and waits until it has exited: one still exiting when
  // the next test's server takes the same display removes that display's
  // socket as it goes, and the next server then stops answering.
  void stop_xvfb() {
    if (xvfb <= 0) return;
    ::kill(xvfb, SIGTERM);
    for (int i = 0; i < 200 && running(xvfb); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    xvfb = -1;
  }
  // Alive and not a zombie (a server whose parent shell has gone is reaped by init).
  static bool running(int pid) {
    if (::kill(pid, 0) != 0) return false;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    const size_t paren = line.rfind(')');
    return paren == std::string::npos || paren + 2 >= line.size() || line[paren + 2] != 'Z';
  }
  bool answers() {
    return !display.empty() && run_shell("DISPLAY=" + display + " xdotool getdisplaygeometry").code == 0;
  }
  void TearDown() override {
    if (view_pid > 0) ::kill(view_pid, SIGKILL);
    stop_xvfb();
    Cli::TearDown();
  }
  std::string x(const std::string& command) { return run_shell("DISPLAY=" + display + " " + command).output; }
  // Starts `vkscan view ARGS` in the background; its status goes to dir/status.
  void start(const std::string& args) {
    const std::string cmd = "(cd " + dir.string() + " && DISPLAY=" + display + " " + VKSCAN_EXE + " view " + args +
                            " > view.out 2> view.err; echo $? > status) > /dev/null 2>&1 & echo $!";
    view_pid = std::stoi(run_shell(cmd).output);
    for (int i = 0; i < 1200 && window.empty(); ++i) {
      window = x("xdotool search --name '^vkscan - '");
      if (!window.empty()) window = window.substr(0, window.find('\n'));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_FALSE(window.empty()) << "no window; stderr: " << read("view.err");
  }
  std::string read(const std::string& name) {
    std::ifstream in(dir / name, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  void key(const std::string& k) { x("xdotool key --window " + window + " " + k); }
  // The window's process ends (after q or Esc) with status 0.
  void expect_exit_0() {
    // The shell creates the file before it writes the status: wait for the line.
    for (int i = 0; i < 600 && read("status").find('\n') == std::string::npos; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(read("status"), "0\n") << read("view.err");
    view_pid = -1;
  }
  // Waits until the window shows `png` (rendered by `vkscan render ARGS`), up to 20 s.
  void expect_shows(const std::string& args) {
    const std::string png = (dir / "expected.png").string();
    if (args.find("--turntable") == std::string::npos) {
      ASSERT_EQ(run("render " + args + " -o " + png).code, 0) << args;
    } else {  // a turntable's one frame, named by its number
      ASSERT_EQ(run("render " + args + " -o " + (dir / "frame{frame}.png").string()).code, 0) << args;
      for (auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind("frame", 0) == 0) fs::rename(e.path(), png);
    }
    const Rgb want = read_png_rgb(png);
    Rgb got;
    for (int i = 0; i < 300; ++i) {
      got = parse_xwd(x("xwd -silent -id " + window));
      if (got.width == want.width && got.height == want.height && got.pixels == want.pixels) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    size_t differ = 0;
    for (size_t i = 0; i < std::min(got.pixels.size(), want.pixels.size()); ++i)
      differ += got.pixels[i] != want.pixels[i];
    ADD_FAILURE() << "the window (" << got.width << "x" << got.height << ") is not `vkscan render " << args << "` ("
                  << want.width << "x" << want.height << "): " << differ << " values differ; title "
                  << x("xdotool getwindowname " + window);
  }
  std::string display, window;
  int xvfb = -1, view_pid = -1;
};

TEST_F(View, TheWindowShowsWhatRenderWritesAfterKeysResizeAndEdits) {
  std::string text = R"({ "image": { "width": 160, "height": 120 },
    "lights": [ { "type": "ambient", "intensity": 0.2 }, { "type": "point", "position": [2, 3, 3] } ],
    "objects": [ { "prototype": "cube" }, { "prototype": "plane", "size": 5, "transform": [ { "translate": [0, -0.5, 0] } ] } ] })";
  const std::string scene = write("scene.json", text);
  start(scene);
  expect_shows(scene);
  const std::string title = x("xdotool getwindowname " + window);
  EXPECT_EQ(title.rfind("vkscan - scene.json - 160x120 - ", 0), 0u) << title;
  for (int i = 0; i < 4; ++i) key("Right");  // 4 x 15 degrees: the turntable's frame 4 of 24
  const std::string turned = scene + " --turntable 24 --frames 4:5";
  expect_shows(turned);
  key("1");
  expect_shows(turned + " --shading flat");
  key("w");
  expect_shows(turned + " --shading flat --wireframe lines");
  x("xdotool windowsize --sync " + window + " 200 150");
  expect_shows(turned + " --shading flat --wireframe lines --width 200 --height 150");
  text.replace(text.find("\"size\": 5"), 9, "\"size\": 3");  // an edit on disk
  write("scene.json", text);
  expect_shows(turned + " --shading flat --wireframe lines --width 200 --height 150");
  write("scene.json", "{ \"objects\": [ { \"prototype\": \"cubic\" } ] }");  // a broken edit keeps the picture
  for (int i = 0; i < 300 && x("xdotool getwindowname " + window).find("error") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NE(x("xdotool getwindowname " + window).find("error: "), std::string::npos);
  EXPECT_NE(read("view.err").find("/objects/0/prototype: 'cubic' is not one of"), std::string::npos)
      << read("view.err");
  write("scene.json", text);
  expect_shows(turned + " --shading flat --wireframe lines --width 200 --height 150");
  key("p");  // a screenshot: the PNG render writes
  for (int i = 0; i < 300 && !fs::exists(dir / "vkscan_0001.png"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(read("vkscan_0001.png") == read("expected.png")) << "the screenshot is not the render's PNG";
  key("q");
  expect_exit_0();
}

// A left drag orbits (the window no longer shows the scene's camera), a
// wheel step dollies, R brings the scene's camera back.
TEST_F(View, TheMouseMovesTheCameraAndRResetsIt) {
  const std::string scene = std::string(VKSCAN_SCENES) + "/showcase.json --width 160 --height 120";
  start(scene);
  expect_shows(scene);
  const Rgb before = parse_xwd(x("xwd -silent -id " + window));
  x("xdotool mousemove --window " + window + " 60 60 mousedown 1 mousemove --window " + window +
    " 100 70 mouseup 1 click 4");
  Rgb after;
  for (int i = 0; i < 150 && (after = parse_xwd(x("xwd -silent -id " + window))).pixels == before.pixels; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_NE(after.pixels, before.pixels) << "the drag did not move the camera";
  key("r");
  expect_shows(scene);
  key("Escape");
  expect_exit_0();
}

// Progressive refinement live: the title counts the shots and the unshot
// power; the converged solution then opens to orbit around, and q quits.
TEST_F(View, RadiosityShowsTheRefinementThenTheSolution) {
  const std::string cmd =
      "(cd " + dir.string() + " && DISPLAY=" + display + " " + VKSCAN_EXE + " radiosity " + VKSCAN_SCENES +
      "/cornell.json --view --width 96 --height 96 --hemicube 32 " +
      "--max-patch-area 20000 --progress-every 5 -o rad.png > view.out 2> view.err; echo $? > status)" +
      " > /dev/null 2>&1 & echo $!";
  view_pid = std::stoi(run_shell(cmd).output);
  std::string progress, solution;
  for (int i = 0; i < 2400 && solution.empty(); ++i) {  // up to 2 minutes (the sanitizer build is slow)
    const std::string titles = x("xdotool search --name '^vkscan - cornell.json' getwindowname %@");
    if (titles.find("shots, unshot") != std::string::npos) progress = titles;
    if (titles.find("cornell.json - 96x96 - ") != std::string::npos) solution = titles;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_NE(progress.find("vkscan - cornell.json - radiosity - "), std::string::npos) << progress;
  ASSERT_FALSE(solution.empty()) << read("view.err");
  EXPECT_TRUE(fs::exists(dir / "rad.png"));
  window = x("xdotool search --name '^vkscan - cornell.json - 96x96'");
  window = window.substr(0, window.find('\n'));
  key("q");
  expect_exit_0();
}

TEST_F(Cli, ViewWithoutADisplayExitsWithStatusTwo) {
  Outcome r = run_shell(std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + VKSCAN_EXE + " view " + VKSCAN_SCENES +
                        "/showcase.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("vkscan view needs a display"), std::string::npos) << r.output;
  Outcome rad = run_shell(std::string("env -u DISPLAY -u WAYLAND_DISPLAY ") + VKSCAN_EXE + " radiosity " +
                          VKSCAN_SCENES + "/cornell.json --view -o " + (dir / "r.png").string());
  EXPECT_EQ(rad.code, 2);
  EXPECT_NE(rad.output.find("--view needs a display"), std::string::npos) << rad.output;
  Outcome flags = run(std::string("view ") + VKSCAN_SCENES + "/showcase.json --turntable 4");
  EXPECT_NE(flags.code, 0);
  EXPECT_NE(flags.output.find("--turntable: not for vkscan view"), std::string::npos) << flags.output;
}

}  // namespace
}  // namespace vks
