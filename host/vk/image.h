// Images for the graphics pipeline's passes: attachments, the layers of a
// depth array that the baseline's shadow maps are drawn into, and mipmapped
// textures uploaded from vkscan's texel words.
#pragma once
#include <cstdint>
#include <span>
#include <vector>
#include <vulkan/vulkan.h>

#include "vk/context.h"

namespace vks {

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;  // every level and layer (an array view where layers > 1)
  uint32_t levels = 1, layers = 1;
};

struct ImageDesc {
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkImageUsageFlags usage = 0;  // TRANSFER_SRC is always added (attachments are copied out)
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  int width = 0, height = 0;
  uint32_t levels = 1, layers = 1;
  bool array = false;            // an array view even of one layer (a shader's sampler2DArray)
  VkComponentMapping swizzle{};  // of the view: identity unless given
};

Image create_image(Context& ctx, const ImageDesc& d);
void destroy_image(Context& ctx, Image& im);

// A 2D view of one layer of `im` (level 0), for rendering into that layer.
VkImageView layer_view(Context& ctx, const Image& im, VkFormat format, VkImageAspectFlags aspect, uint32_t layer);

// The stages that test and write depth, for barriers around a depth attachment.
constexpr VkPipelineStageFlags kDepthStages =
    VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;

// A layout transition of every level and layer of `image`.
void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                VkAccessFlags src_access, VkAccessFlags dst_access, VkPipelineStageFlags src, VkPipelineStageFlags dst);

// A sampled texture of `levels` mip levels, level l (max(1, width >> l) x
// max(1, height >> l) texels) copied from `words` at word offset
// level_words[l]; left in SHADER_READ_ONLY_OPTIMAL.
Image upload_texture(Context& ctx, VkFormat format, VkComponentMapping swizzle, int width, int height,
                     std::span<const uint32_t> words, std::span<const uint32_t> level_words);

}  // namespace vks
