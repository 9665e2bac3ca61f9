// VK_CHECK: every Vulkan call's result is checked; a failure throws with the
// call site (file:line) and the VkResult's name.
#pragma once
#include <stdexcept>
#include <string>
#include <vulkan/vulkan.h>

namespace vks {

struct VulkanError : std::runtime_error {
  VkResult result;
  VulkanError(VkResult r, const std::string& what) : std::runtime_error(what), result(r) {}
};

const char* result_name(VkResult r);
[[noreturn]] void throw_vk(VkResult r, const char* call, const char* file, int line);

}  // namespace vks

#define VK_CHECK(call)                                                                                \
  do {                                                                                                \
    VkResult vk_check_result_ = (call);                                                               \
    if (vk_check_result_ != VK_SUCCESS) ::vks::throw_vk(vk_check_result_, #call, __FILE__, __LINE__); \
  } while (0)
