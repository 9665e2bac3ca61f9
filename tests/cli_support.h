// Running the vkscan executable as a user scripts it, for the command-line tests.
#pragma once
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace vks {

struct Outcome {
  int code;
  std::string output;  // stdout and stderr
};

// A shell command line; its exit status and its output (stdout and stderr).
inline Outcome run_shell(const std::string& command) {
  std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  Outcome r{-1, ""};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline Outcome run(const std::string& args, const std::string& env = "") {
  return run_shell(env + " VKSCAN_VALIDATION=1 " VKSCAN_EXE " " + args);
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vkscan_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    out = (dir / "out.png").string();
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  // Expects failure with `fragment` in the message and no output left behind.
  void expect_error(const std::string& args, const std::string& fragment) {
    Outcome r = run("render " + args + " -o " + out);
    EXPECT_NE(r.code, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << "expected '" << fragment << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
    for (auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
  }
  fs::path dir;
  std::string out;
};

}  // namespace vks
