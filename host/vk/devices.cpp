// `vkscan devices`: every Vulkan device, what matters about it for vkscan,
// and which one vkscan picks (discrete > integrated > virtual > cpu).
#include <vector>

#include "vk/check.h"
#include "vk/context.h"
#include "vk/gpu.h"

namespace vks {
namespace {

const char* type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

}  // namespace

std::vector<DeviceInfo> list_devices() {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "vkscan";
  app.apiVersion = VK_API_VERSION_1_3;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  VkInstance instance;
  VkResult r = vkCreateInstance(&ici, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw std::runtime_error("no Vulkan driver found (is mesa-vulkan-drivers installed?)");
  VK_CHECK(r);
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  std::vector<VkPhysicalDevice> all(n);
  vkEnumeratePhysicalDevices(instance, &n, all.data());
  std::vector<DeviceInfo> out;
  int best = -1, best_rank = -1;
  for (uint32_t i = 0; i < n; ++i) {
    VkPhysicalDeviceDriverProperties drv{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceSubgroupProperties sub{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES, &drv};
    VkPhysicalDeviceProperties2 p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &sub};
    vkGetPhysicalDeviceProperties2(all[i], &p);
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    vkGetPhysicalDeviceFeatures2(all[i], &f);
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(all[i], &mem);
    DeviceInfo d;
    d.index = int(i);
    d.name = p.properties.deviceName;
    d.type = type_name(p.properties.deviceType);
    d.driver = std::string(drv.driverName) + " " + drv.driverInfo;
    uint32_t v = p.properties.apiVersion;
    d.api = std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
            std::to_string(VK_API_VERSION_PATCH(v));
    d.missing = missing_features(all[i]);
    d.subgroup_size = sub.subgroupSize;
    d.max_groups_x = p.properties.limits.maxComputeWorkGroupCount[0];
    d.max_image = p.properties.limits.maxImageDimension2D;
    d.max_storage_buffer = p.properties.limits.maxStorageBufferRange;
    for (uint32_t h = 0; h < mem.memoryHeapCount; ++h)
      if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) d.device_local_bytes += mem.memoryHeaps[h].size;
    d.int64_atomics = f12.shaderBufferInt64Atomics;
    if (d.missing.empty() && type_rank(p.properties.deviceType) > best_rank)
      best = int(i), best_rank = type_rank(p.properties.deviceType);
    out.push_back(d);
  }
  if (best >= 0) out[size_t(best)].chosen = true;
  vkDestroyInstance(instance, nullptr);
  return out;
}

}  // namespace vks
