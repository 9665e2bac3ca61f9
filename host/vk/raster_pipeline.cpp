#include "vk/raster_pipeline.h"

#include "vk/check.h"
#include "vk/kernel.h"

namespace vks {
namespace {

VkShaderModule module(Context& ctx, std::span<const uint32_t> code) {
  VkShaderModuleCreateInfo smi{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smi.codeSize = code.size_bytes();
  smi.pCode = code.data();
  VkShaderModule m;
  VK_CHECK(vkCreateShaderModule(ctx.device, &smi, nullptr, &m));
  return m;
}

}  // namespace

RenderTarget create_target(Context& ctx, int width, int height, VkFormat color_format) {
  RenderTarget t;
  t.width = width, t.height = height, t.color_format = color_format;
  ImageDesc d;
  d.width = width, d.height = height;
  d.format = color_format, d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  t.color = create_image(ctx, d);
  d.format = VK_FORMAT_D32_SFLOAT, d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  d.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
  t.depth = create_image(ctx, d);
  return t;
}

void destroy_target(Context& ctx, RenderTarget& t) {
  destroy_image(ctx, t.color);
  destroy_image(ctx, t.depth);
}

GraphicsPipeline create_graphics_pipeline(Context& ctx, const RenderTarget& target, const GraphicsPipelineDesc& d) {
  GraphicsPipeline p;
  std::vector<VkDescriptorSetLayoutBinding> slots(d.storage_buffers);
  for (uint32_t i = 0; i < d.storage_buffers; ++i)
    slots[i] = {
        i,
        (d.image_bindings >> i) & 1 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : descriptor_type(d.texel_bindings, i),
        1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo dli{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dli.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  dli.bindingCount = d.storage_buffers;
  dli.pBindings = slots.data();
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &dli, nullptr, &p.set_layout));
  VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, d.push_size};
  VkPipelineLayoutCreateInfo pli{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &p.set_layout;
  pli.pushConstantRangeCount = d.push_size ? 1 : 0;
  pli.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(ctx.device, &pli, nullptr, &p.layout));

  const bool depth_only = d.frag.empty();
  VkShaderModule vs = module(ctx, d.vert), fs = depth_only ? VK_NULL_HANDLE : module(ctx, d.frag);
  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main"}};
  const Specialization spec(d.frag_constants);
  stages[1].pSpecializationInfo = spec.get();
  VkVertexInputBindingDescription binding{0, d.vertex_stride, VK_VERTEX_INPUT_RATE_VERTEX};
  VkPipelineVertexInputStateCreateInfo vin{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vin.vertexBindingDescriptionCount = 1;
  vin.pVertexBindingDescriptions = &binding;
  vin.vertexAttributeDescriptionCount = uint32_t(d.attributes.size());
  vin.pVertexAttributeDescriptions = d.attributes.data();
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = d.topology;
  VkViewport viewport{0, 0, float(target.width), float(target.height), 0, 1};
  VkRect2D scissor{{0, 0}, {uint32_t(target.width), uint32_t(target.height)}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  const VkDynamicState dynamic[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dyn.dynamicStateCount = d.dynamic_viewport ? 2 : 0;
  dyn.pDynamicStates = dynamic;
  vp.viewportCount = vp.scissorCount = 1;
  vp.pViewports = &viewport;
  vp.pScissors = &scissor;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = VK_POLYGON_MODE_FILL;
  rs.cullMode = d.cull_back ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
  // vkscan's front faces are counter-clockwise in y-up NDC; after the y flip in
  // the vertex shaders that is Vulkan's counter-clockwise (its area formula has y down).
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = 1;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = ds.depthWriteEnable = VK_TRUE;
  ds.depthCompareOp = VK_COMPARE_OP_GREATER;  // reversed depth, as the textbook's z-buffer
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask =
      VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = depth_only ? 0 : 1;
  cb.pAttachments = &blend;
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  ri.colorAttachmentCount = depth_only ? 0 : 1;
  ri.pColorAttachmentFormats = &target.color_format;
  ri.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
  VkGraphicsPipelineCreateInfo gpi{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  gpi.stageCount = depth_only ? 1 : 2;
  gpi.pStages = stages;
  gpi.pVertexInputState = &vin;
  gpi.pInputAssemblyState = &ia;
  gpi.pViewportState = &vp;
  gpi.pRasterizationState = &rs;
  gpi.pMultisampleState = &ms;
  gpi.pDepthStencilState = &ds;
  gpi.pColorBlendState = &cb;
  gpi.pDynamicState = &dyn;
  gpi.layout = p.layout;
  VkResult r = vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &gpi, nullptr, &p.pipeline);
  vkDestroyShaderModule(ctx.device, vs, nullptr);
  if (fs) vkDestroyShaderModule(ctx.device, fs, nullptr);
  VK_CHECK(r);
  return p;
}

void destroy_graphics_pipeline(Context& ctx, GraphicsPipeline& p) {
  vkDestroyPipeline(ctx.device, p.pipeline, nullptr);
  vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
  vkDestroyDescriptorSetLayout(ctx.device, p.set_layout, nullptr);
  p = GraphicsPipeline{};
}

void record_pass(VkCommandBuffer cmd, const RenderTarget& t, VkClearColorValue clear,
                 const std::function<void(VkCommandBuffer)>& draw, const Buffer* color_out, const Buffer* depth_out) {
  transition(cmd, t.color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
             VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, 0, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
             VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT);
  transition(cmd, t.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
             VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, 0,
             VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
             VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, kDepthStages);
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = t.color.view;
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue.color = clear;
  VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  da.imageView = t.depth.view;
  da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  da.storeOp = depth_out ? VK_ATTACHMENT_STORE_OP_STORE : VK_ATTACHMENT_STORE_OP_DONT_CARE;
  da.clearValue.depthStencil.depth = 0.0f;
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {uint32_t(t.width), uint32_t(t.height)}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  ri.pDepthAttachment = &da;
  vkCmdBeginRendering(cmd, &ri);
  draw(cmd);
  vkCmdEndRendering(cmd);
  transition(cmd, t.color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT,
             VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  transition(cmd, t.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
             VK_ACCESS_TRANSFER_READ_BIT, kDepthStages, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {uint32_t(t.width), uint32_t(t.height), 1};
  if (color_out)
    vkCmdCopyImageToBuffer(cmd, t.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, color_out->buffer, 1, &region);
  region.imageSubresource.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT;
  if (depth_out)
    vkCmdCopyImageToBuffer(cmd, t.depth.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, depth_out->buffer, 1, &region);
  barrier(cmd);
}

void draw_and_wait(Context& ctx, const RenderTarget& t, glm::vec3 background,
                   const std::function<void(VkCommandBuffer)>& draw, const Buffer* color_out) {
  VkClearColorValue clear{};
  clear.float32[0] = background.r, clear.float32[1] = background.g, clear.float32[2] = background.b;
  clear.float32[3] = 1;
  submit_and_wait(ctx, [&](VkCommandBuffer cmd) { record_pass(cmd, t, clear, draw, color_out, nullptr); });
}

std::vector<uint32_t> read_rgba8(Context& ctx, const RenderTarget& t, const Buffer& color_out) {
  std::vector<uint32_t> out(size_t(t.width) * size_t(t.height));
  download(ctx, color_out, out.data(), out.size() * sizeof(uint32_t));
  return out;
}

}  // namespace vks
