// The headless Vulkan context: instance, one device with a compute+graphics
// queue, a command pool, and a counter of validation messages for the tests.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vulkan/vulkan.h>

namespace vks {

struct ContextOptions {
  int device = -1;          // index into vkEnumeratePhysicalDevices, -1: best
  bool validation = false;  // VK_LAYER_KHRONOS_validation with sync checks
  // For a window: the window system's instance extensions, and VK_KHR_swapchain.
  std::vector<std::string> instance_extensions;
  bool swapchain = false;
};

struct Context {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties props{};
  VkDeviceSize max_allocation = 0;  // maxMemoryAllocationSize (Vulkan 1.1)
  VkPhysicalDeviceMemoryProperties memory{};
  VkDevice device = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  VkCommandPool pool = VK_NULL_HANDLE;
  bool has_peer_features = false;  // geometryShader + dynamicRendering for the peer
  std::atomic<uint64_t> validation_messages{0};
  // Compute pipelines created so far, the wall time that took, and how many
  // of their modules an earlier process had specialized (kernels/variants.h).
  uint32_t pipelines_created = 0, variants_from_cache = 0;
  double pipeline_ms = 0;
  PFN_vkCmdPushDescriptorSetKHR push_descriptors = nullptr;
};

void create_context(Context& ctx, const ContextOptions& options);

// Why the device cannot run vkscan ("" if it can), and its rank for the choice.
std::string missing_features(VkPhysicalDevice pd);
int type_rank(VkPhysicalDeviceType t);
void destroy_context(Context& ctx);

// Records commands with `record`, submits them and waits for completion.
void submit_and_wait(Context& ctx, const std::function<void(VkCommandBuffer)>& record);

// A full compute/transfer -> compute/transfer/host barrier between passes.
void barrier(VkCommandBuffer cmd);

}  // namespace vks
