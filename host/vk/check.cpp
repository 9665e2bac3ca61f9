#include "vk/check.h"

namespace vks {

const char* result_name(VkResult r) {
  switch (r) {
#define VKS_NAME(x) \
  case x: return #x;
    VKS_NAME(VK_SUCCESS)
    VKS_NAME(VK_NOT_READY)
    VKS_NAME(VK_TIMEOUT)
    VKS_NAME(VK_INCOMPLETE)
    VKS_NAME(VK_ERROR_OUT_OF_HOST_MEMORY)
    VKS_NAME(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    VKS_NAME(VK_ERROR_INITIALIZATION_FAILED)
    VKS_NAME(VK_ERROR_DEVICE_LOST)
    VKS_NAME(VK_ERROR_MEMORY_MAP_FAILED)
    VKS_NAME(VK_ERROR_LAYER_NOT_PRESENT)
    VKS_NAME(VK_ERROR_EXTENSION_NOT_PRESENT)
    VKS_NAME(VK_ERROR_FEATURE_NOT_PRESENT)
    VKS_NAME(VK_ERROR_INCOMPATIBLE_DRIVER)
    VKS_NAME(VK_ERROR_TOO_MANY_OBJECTS)
    VKS_NAME(VK_ERROR_FORMAT_NOT_SUPPORTED)
    VKS_NAME(VK_ERROR_FRAGMENTED_POOL)
    VKS_NAME(VK_ERROR_OUT_OF_POOL_MEMORY)
    VKS_NAME(VK_ERROR_INVALID_SHADER_NV)
    VKS_NAME(VK_ERROR_UNKNOWN)
#undef VKS_NAME
    default: return "VkResult(unknown)";
  }
}

void throw_vk(VkResult r, const char* call, const char* file, int line) {
  std::string msg = std::string(file) + ":" + std::to_string(line) + ": " + call + " failed: " + result_name(r);
  if (r == VK_ERROR_DEVICE_LOST) msg += " (the GPU stopped responding)";
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) msg += " (try a smaller image or scene)";
  throw VulkanError(r, msg);
}

}  // namespace vks
