#include "vk/image.h"

#include <algorithm>

#include "vk/buffer.h"
#include "vk/check.h"
#include "shaders/shared/texture.h"

namespace vks {

Image create_image(Context& ctx, const ImageDesc& d) {
  Image im;
  im.levels = d.levels, im.layers = d.layers;
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = d.format;
  ici.extent = {uint32_t(d.width), uint32_t(d.height), 1};
  ici.mipLevels = d.levels;
  ici.arrayLayers = d.layers;
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.usage = d.usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VK_CHECK(vkCreateImage(ctx.device, &ici, nullptr, &im.image));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(ctx.device, im.image, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  for (uint32_t i = 0; i < ctx.memory.memoryTypeCount; ++i)
    if (req.memoryTypeBits & (1u << i)) {
      mai.memoryTypeIndex = i;
      if (ctx.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) break;
    }
  VK_CHECK(vkAllocateMemory(ctx.device, &mai, nullptr, &im.memory));
  VK_CHECK(vkBindImageMemory(ctx.device, im.image, im.memory, 0));
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = im.image;
  vci.viewType = d.layers > 1 || d.array ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
  vci.format = d.format;
  vci.components = d.swizzle;
  vci.subresourceRange = {d.aspect, 0, d.levels, 0, d.layers};
  VK_CHECK(vkCreateImageView(ctx.device, &vci, nullptr, &im.view));
  return im;
}

void destroy_image(Context& ctx, Image& im) {
  vkDestroyImageView(ctx.device, im.view, nullptr);
  vkDestroyImage(ctx.device, im.image, nullptr);
  vkFreeMemory(ctx.device, im.memory, nullptr);
  im = Image{};
}

VkImageView layer_view(Context& ctx, const Image& im, VkFormat format, VkImageAspectFlags aspect, uint32_t layer) {
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = im.image;
  vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vci.format = format;
  vci.subresourceRange = {aspect, 0, 1, layer, 1};
  VkImageView view;
  VK_CHECK(vkCreateImageView(ctx.device, &vci, nullptr, &view));
  return view;
}

void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                VkAccessFlags src_access, VkAccessFlags dst_access, VkPipelineStageFlags src,
                VkPipelineStageFlags dst) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
  vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &b);
}

Image upload_texture(Context& ctx, VkFormat format, VkComponentMapping swizzle, int width, int height,
                     std::span<const uint32_t> words, std::span<const uint32_t> level_words) {
  const uint32_t texel_words = format == VK_FORMAT_R32_SFLOAT ? 1 : 2;
  const uint32_t levels = uint32_t(level_words.size());
  const size_t first = level_words[0];
  const size_t last = level_words[levels - 1] +
                      size_t(level_size(uint(width), levels - 1)) * level_size(uint(height), levels - 1) * texel_words;
  Buffer staging = create_buffer(ctx, (last - first) * 4, 0, "a texture's staging buffer");
  upload(ctx, staging, words.data() + first, (last - first) * 4);
  ImageDesc d;
  d.format = format, d.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  d.width = width, d.height = height, d.levels = levels, d.swizzle = swizzle;
  Image im = create_image(ctx, d);
  std::vector<VkBufferImageCopy> regions(levels);
  for (uint32_t l = 0; l < levels; ++l) {
    VkBufferImageCopy& r = regions[l];
    r.bufferOffset = (level_words[l] - first) * 4;
    r.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1};
    r.imageExtent = {uint32_t(level_size(uint(width), l)), uint32_t(level_size(uint(height), l)), 1};
  }
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) {
    transition(cmd, im.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
               VK_PIPELINE_STAGE_TRANSFER_BIT);
    vkCmdCopyBufferToImage(cmd, staging.buffer, im.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, levels, regions.data());
    transition(cmd, im.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT,
               VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
  });
  destroy_buffer(ctx, staging);
  return im;
}

}  // namespace vks
