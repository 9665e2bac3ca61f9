// `vkscan radiosity --view`: progressive refinement shown live in a window
// (the picture refreshed every --progress-every shots, the shots and the
// unshot power in the title), as the textbook's figure of it; afterwards
// the converged solution opens in `vkscan view` to orbit around.
#pragma once
#include <memory>
#include <string>
#include <vector>

struct GLFWwindow;

namespace vks {

class Gpu;
class Presenter;
struct FrameImages;

class ProgressWindow {
 public:
  // Opens the window; throws std::runtime_error (with the reason) where
  // there is no display or no window.
  ProgressWindow(int width, int height, const std::string& scene);
  ~ProgressWindow();
  ProgressWindow(const ProgressWindow&) = delete;
  ProgressWindow& operator=(const ProgressWindow&) = delete;
  // The instance extensions the device must have for attach().
  std::vector<std::string> instance_extensions() const;
  void attach(Gpu& gpu);  // frames from now on go to this device's swapchain
  void detach();          // before the device goes
  // Shows the frame with `status` in the title and handles the input;
  // false once q, Esc or the window's close asked to stop.
  bool show(const FrameImages& frame, const std::string& status);

 private:
  GLFWwindow* window_ = nullptr;
  std::string scene_;
  std::unique_ptr<Presenter> presenter_;
};

}  // namespace vks
