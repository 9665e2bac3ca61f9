#include "app/radiosity_view.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <GLFW/glfw3.h>

#include "frame/frame.h"
#include "vk/present.h"

namespace vks {
namespace {

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action == GLFW_PRESS && (key == GLFW_KEY_Q || key == GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(w, GLFW_TRUE);
}

}  // namespace

ProgressWindow::ProgressWindow(int width, int height, const std::string& scene)
    : scene_(std::filesystem::path(scene).filename().string()) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    throw std::invalid_argument("--view needs a display (DISPLAY and WAYLAND_DISPLAY are unset)");
  if (!glfwInit() || !glfwVulkanSupported()) {
    const char* why = nullptr;
    glfwGetError(&why);
    glfwTerminate();
    throw std::runtime_error(std::string("--view cannot open a window: ") + (why ? why : "no Vulkan loader"));
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);  // the solution renders at the scene's size
  window_ = glfwCreateWindow(width, height, ("vkscan - " + scene_ + " - radiosity").c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw std::runtime_error("--view cannot open a window");
  }
  glfwSetKeyCallback(window_, on_key);
}

ProgressWindow::~ProgressWindow() {
  presenter_.reset();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

std::vector<std::string> ProgressWindow::instance_extensions() const { return window_instance_extensions(); }

void ProgressWindow::attach(Gpu& gpu) { presenter_ = std::make_unique<Presenter>(gpu, window_); }
void ProgressWindow::detach() { presenter_.reset(); }

bool ProgressWindow::show(const FrameImages& frame, const std::string& status) {
  presenter_->show(frame.rgba8.data(), frame.width, frame.height);
  glfwSetWindowTitle(window_, ("vkscan - " + scene_ + " - radiosity - " + status).c_str());
  glfwPollEvents();
  return !glfwWindowShouldClose(window_);
}

}  // namespace vks
