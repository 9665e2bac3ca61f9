#include "vk/present.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/gpu.h"

namespace vks {

std::vector<std::string> window_instance_extensions() {
  uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  if (!names)
    throw std::runtime_error("the window system offers Vulkan no surface (glfwGetRequiredInstanceExtensions)");
  return std::vector<std::string>(names, names + n);
}

struct Presenter::State {
  Context& ctx;
  GLFWwindow* window;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkSurfaceFormatKHR format{};
  VkExtent2D extent{};
  std::vector<VkImage> images;
  Buffer staging{};  // the frame's pixels in the swapchain's byte order
  explicit State(Context& c, GLFWwindow* w) : ctx(c), window(w) {}
};

namespace {

// A format whose bytes pass unchanged: the pixels are sRGB-encoded already.
VkSurfaceFormatKHR choose_format(Context& ctx, VkSurfaceKHR surface) {
  uint32_t n = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, surface, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, surface, &n, formats.data()));
  for (VkFormat want : {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM})
    for (const VkSurfaceFormatKHR& f : formats)
      if (f.format == want) return f;
  throw std::runtime_error("the window offers no 8-bit RGBA or BGRA format");
}

void make_swapchain(Presenter::State& s) {
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(s.ctx.physical, s.surface, &caps));
  int w = 0, h = 0;
  glfwGetFramebufferSize(s.window, &w, &h);
  s.extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : VkExtent2D{uint32_t(w), uint32_t(h)};
  s.extent.width = std::clamp(s.extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
  s.extent.height = std::clamp(s.extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    throw std::runtime_error("the window's images cannot be copied to");
  VkSwapchainCreateInfoKHR sci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  sci.surface = s.surface;
  sci.minImageCount = std::max(caps.minImageCount, 2u);
  if (caps.maxImageCount) sci.minImageCount = std::min(sci.minImageCount, caps.maxImageCount);
  sci.imageFormat = s.format.format;
  sci.imageColorSpace = s.format.colorSpace;
  sci.imageExtent = s.extent;
  sci.imageArrayLayers = 1;
  sci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  sci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  sci.preTransform = caps.currentTransform;
  sci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                           ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                           : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  sci.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // every implementation has it
  sci.clipped = VK_TRUE;
  sci.oldSwapchain = s.swapchain;
  VkSwapchainKHR made;
  VK_CHECK(vkCreateSwapchainKHR(s.ctx.device, &sci, nullptr, &made));
  if (s.swapchain) vkDestroySwapchainKHR(s.ctx.device, s.swapchain, nullptr);
  s.swapchain = made;
  uint32_t n = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(s.ctx.device, s.swapchain, &n, nullptr));
  s.images.resize(n);
  VK_CHECK(vkGetSwapchainImagesKHR(s.ctx.device, s.swapchain, &n, s.images.data()));
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = from == VK_IMAGE_LAYOUT_UNDEFINED ? 0 : VK_ACCESS_TRANSFER_WRITE_BIT;
  b.dstAccessMask = to == VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL ? VK_ACCESS_TRANSFER_WRITE_BIT : 0;
  b.oldLayout = from, b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0, nullptr,
                       1, &b);
}

// The pixels in the swapchain's byte order, in a buffer of the frame's size.
void stage(Presenter::State& s, const uint32_t* rgba8, int width, int height) {
  const VkDeviceSize bytes = VkDeviceSize(width) * VkDeviceSize(height) * 4;
  if (s.staging.size != std::max<VkDeviceSize>(bytes, 16)) {
    if (s.staging.buffer) destroy_buffer(s.ctx, s.staging);
    s.staging = create_buffer(s.ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, "the window's image");
  }
  if (s.format.format == VK_FORMAT_R8G8B8A8_UNORM) return upload(s.ctx, s.staging, rgba8, bytes);
  std::vector<uint32_t> bgra(size_t(width) * size_t(height));
  for (size_t p = 0; p < bgra.size(); ++p) {
    const uint32_t c = rgba8[p];  // bytes R, G, B, A -> B, G, R, A
    bgra[p] = (c & 0xFF00FF00u) | ((c & 0xFFu) << 16) | ((c >> 16) & 0xFFu);
  }
  upload(s.ctx, s.staging, bgra.data(), bytes);
}

}  // namespace

Presenter::Presenter(Gpu& gpu, GLFWwindow* window) : s_(std::make_unique<State>(gpu.context(), window)) {
  Context& ctx = s_->ctx;
  if (glfwCreateWindowSurface(ctx.instance, window, nullptr, &s_->surface) != VK_SUCCESS)
    throw std::runtime_error("cannot make a Vulkan surface of the window");
  VkBool32 can = VK_FALSE;
  vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical, ctx.queue_family, s_->surface, &can);
  if (!can) {
    vkDestroySurfaceKHR(ctx.instance, s_->surface, nullptr);
    throw std::runtime_error(std::string(ctx.props.deviceName) + " cannot present to the window");
  }
  s_->format = choose_format(ctx, s_->surface);
  make_swapchain(*s_);
}

Presenter::~Presenter() {
  Context& ctx = s_->ctx;
  vkDeviceWaitIdle(ctx.device);
  if (s_->staging.buffer) destroy_buffer(ctx, s_->staging);
  if (s_->swapchain) vkDestroySwapchainKHR(ctx.device, s_->swapchain, nullptr);
  vkDestroySurfaceKHR(ctx.instance, s_->surface, nullptr);
}

void Presenter::show(const uint32_t* rgba8, int width, int height) {
  State& s = *s_;
  stage(s, rgba8, width, height);
  int w = 0, h = 0;  // a resized window: X11 reports no stale swapchain, so ask the window
  glfwGetFramebufferSize(s.window, &w, &h);
  if (uint32_t(w) != s.extent.width || uint32_t(h) != s.extent.height) make_swapchain(s);
  for (int attempt = 0; attempt < 3; ++attempt) {
    // Acquired with a fence, copied and presented after one submit waited
    // for: a viewer redraws on demand, it has no frames to overlap.
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence acquired;
    VK_CHECK(vkCreateFence(s.ctx.device, &fci, nullptr, &acquired));
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(s.ctx.device, s.swapchain, UINT64_MAX, VK_NULL_HANDLE, acquired, &index);
    if (r == VK_SUCCESS || r == VK_SUBOPTIMAL_KHR)
      VK_CHECK(vkWaitForFences(s.ctx.device, 1, &acquired, VK_TRUE, UINT64_MAX));
    vkDestroyFence(s.ctx.device, acquired, nullptr);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
      make_swapchain(s);
      continue;
    }
    if (r != VK_SUBOPTIMAL_KHR) VK_CHECK(r);
    const VkImage image = s.images[index];
    submit_and_wait(s.ctx, [&](VkCommandBuffer cmd) {
      image_barrier(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
      VkClearColorValue black{};
      VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &all);
      image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
      VkBufferImageCopy copy{};
      copy.bufferRowLength = uint32_t(width);
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.imageExtent = {std::min(uint32_t(width), s.extent.width), std::min(uint32_t(height), s.extent.height), 1};
      vkCmdCopyBufferToImage(cmd, s.staging.buffer, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
      image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
    });
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.swapchainCount = 1;
    pi.pSwapchains = &s.swapchain;
    pi.pImageIndices = &index;
    r = vkQueuePresentKHR(s.ctx.queue, &pi);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) {
      make_swapchain(s);
      if (r == VK_SUBOPTIMAL_KHR) return;  // shown; the next frame uses the new swapchain
      continue;
    }
    VK_CHECK(r);
    return;
  }
}

}  // namespace vks
