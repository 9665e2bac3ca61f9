// Showing frames in a window: a GLFW window's Vulkan surface and swapchain,
// each frame's 8-bit image (the bytes a PNG holds) copied into a swapchain
// image and presented. The device must have been made with the window
// system's instance extensions and the swapchain (GpuOptions).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace vks {

class Gpu;

// The instance extensions a GLFW window's surface needs (after glfwInit).
std::vector<std::string> window_instance_extensions();

class Presenter {
 public:
  // Throws std::runtime_error when the device cannot present to the window.
  Presenter(Gpu& gpu, GLFWwindow* window);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;
  // Shows width x height RGBA8 pixels (rows top to bottom) at the window's
  // top-left corner; the swapchain follows the window's size.
  void show(const uint32_t* rgba8, int width, int height);

  struct State;  // the surface, swapchain and staging buffer (vk/present.cpp)

 private:
  std::unique_ptr<State> s_;
};

}  // namespace vks
