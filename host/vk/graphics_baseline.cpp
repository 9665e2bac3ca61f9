// The benchmark baseline (shaders/shared/baseline.h): Vulkan's graphics
// pipeline drawing what the compute path draws, shadows and textures included,
// the way a graphics program would: a depth-only pass per shadow map, then
// one draw per texture with the hardware's sampler.
#include <algorithm>
#include <stdexcept>

#include "frame/frame.h"
#include "shaders/shared/baseline.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/gpu.h"
#include "vk/kernel.h"
#include "vk/raster_pipeline.h"
#include "vk/spirv.h"

namespace vks {
namespace {

// Triangles that share a texture: indices [first, first + count) of the
// index buffer, triangle first / 3 of the draw order on.
struct DrawGroup {
  uint32_t first = 0, count = 0;
  uint32_t texture = 0;  // 1 + the frame's texture index, 0: none
};

// The shadow casters: every triangle of every mesh in WC, as the compute
// path's depth frames take them (each map is drawn with all of them).
struct Casters {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

Casters shadow_casters(const std::vector<Mesh>& meshes) {
  Casters c;
  for (const Mesh& m : meshes) {
    const uint32_t base = uint32_t(c.positions.size());
    for (const glm::vec3& p : m.positions) c.positions.push_back(glm::vec3(m.model * glm::vec4(p, 1.0f)));
    for (const glm::uvec3& t : m.triangles) c.indices.insert(c.indices.end(), {base + t.x, base + t.y, base + t.z});
  }
  return c;
}

VkSampler create_sampler(Context& ctx, VkFilter filter, VkSamplerAddressMode address) {
  VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sci.magFilter = sci.minFilter = filter;
  sci.mipmapMode = filter == VK_FILTER_LINEAR ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sci.addressModeU = sci.addressModeV = sci.addressModeW = address;
  sci.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler s;
  VK_CHECK(vkCreateSampler(ctx.device, &sci, nullptr, &s));
  return s;
}

struct Texture {
  Image image;
  VkSampler sampler = VK_NULL_HANDLE;
};

// Texture t of the frame as a mipmapped image (its levels as the compute path
// filters them) and a trilinear sampler with its addressing.
Texture frame_texture(Context& ctx, const Frame& f, const TextureInfo& t) {
  const bool height = t.format == TEX_FORMAT_R32F;  // one channel, read as gray like fetch_texel
  const VkComponentMapping gray{VK_COMPONENT_SWIZZLE_R, VK_COMPONENT_SWIZZLE_R, VK_COMPONENT_SWIZZLE_R,
                                VK_COMPONENT_SWIZZLE_ONE};
  Texture out;
  out.image = upload_texture(ctx, height ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT,
                             height ? gray : VkComponentMapping{}, int(t.width), int(t.height), *f.texels,
                             std::span<const uint32_t>(t.level_offset, t.levels));
  out.sampler = create_sampler(
      ctx, VK_FILTER_LINEAR,
      t.address == TEX_ADDRESS_CLAMP ? VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE : VK_SAMPLER_ADDRESS_MODE_REPEAT);
  return out;
}

void destroy_texture(Context& ctx, Texture& t) {
  destroy_image(ctx, t.image);
  vkDestroySampler(ctx.device, t.sampler, nullptr);
}

VkDescriptorImageInfo image_info(VkSampler sampler, VkImageView view) {
  return {sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
}

}  // namespace

struct GraphicsBaseline::State {
  Context& ctx;
  const Frame& f;
  BufferSet buffers;
  Buffer *vertices, *indices, *materials, *lights, *tri_material, *shadow_maps, *image;
  std::vector<DrawGroup> groups;
  RenderTarget target;
  GraphicsPipeline pipe;
  // The shadow maps: layer k of `depth` is map k (its top-left size x size texels).
  Buffer *caster_positions = nullptr, *caster_indices = nullptr;
  uint32_t caster_index_count = 0;
  Image depth;
  std::vector<VkImageView> layers;
  VkSampler nearest = VK_NULL_HANDLE;
  GraphicsPipeline shadow_pipe;
  std::vector<Texture> textures;  // the frame's, then a 1 x 1 one for the draws without
  State(Context& c, const Frame& frame) : ctx(c), f(frame), buffers(c) {}
};

namespace {

// The frame's triangles in draw order, grouped by their material's texture
// (kept in frame order within a group), and the groups.
void group_by_texture(const Frame& f, bool textured, std::vector<uint32_t>& indices,
                      std::vector<uint32_t>& tri_material, std::vector<DrawGroup>& groups) {
  std::vector<std::vector<uint32_t>> by_texture(f.textures.size() + 1);
  for (uint32_t i = 0; i < uint32_t(f.shade.size()); ++i)
    by_texture[textured ? f.materials[f.shade[i].material].texture : 0].push_back(i);
  for (uint32_t t = 0; t < uint32_t(by_texture.size()); ++t) {
    if (by_texture[t].empty()) continue;
    groups.push_back({uint32_t(indices.size()), uint32_t(by_texture[t].size() * 3), t});
    for (uint32_t i : by_texture[t]) {
      const TriShade& s = f.shade[i];
      indices.insert(indices.end(), {s.v0, s.v1, s.v2});
      tri_material.push_back(s.material);
    }
  }
}

// The casters, the layers of one depth image (the largest map's size: a
// point light's faces are half a spot's), and the depth-only pipeline.
void create_shadow_passes(GraphicsBaseline::State& s, const std::vector<Mesh>& meshes) {
  const Frame& f = s.f;
  ImageDesc d;
  d.format = VK_FORMAT_D32_SFLOAT, d.aspect = VK_IMAGE_ASPECT_DEPTH_BIT, d.array = true;
  d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  d.width = d.height = 1;  // no maps: the binding still needs an image
  for (const ShadowMap& m : f.shadow_maps) d.width = d.height = std::max(d.width, int(m.size));
  d.layers = std::max<uint32_t>(1, uint32_t(f.shadow_maps.size()));
  s.depth = create_image(s.ctx, d);
  s.nearest = create_sampler(s.ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
  if (f.shadow_maps.empty()) return;
  for (uint32_t k = 0; k < uint32_t(f.shadow_maps.size()); ++k)
    s.layers.push_back(layer_view(s.ctx, s.depth, d.format, d.aspect, k));
  const Casters c = shadow_casters(meshes);
  s.caster_positions = &s.buffers.add(c.positions.size() * sizeof(glm::vec3), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  s.caster_indices = &s.buffers.add(c.indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  upload(s.ctx, *s.caster_positions, c.positions);
  upload(s.ctx, *s.caster_indices, c.indices);
  s.caster_index_count = uint32_t(c.indices.size());
  GraphicsPipelineDesc p;
  p.vert = spirv::baseline_shadow_vert();
  p.vertex_stride = sizeof(glm::vec3);
  p.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  p.cull_back = false;  // both sides cast shadows, as in the compute path's maps (shadows.cpp)
  p.dynamic_viewport = true;
  p.push_size = sizeof(BaselineShadowPush);
  RenderTarget depth_only;  // the pipeline's formats: no color, D32 depth
  s.shadow_pipe = create_graphics_pipeline(s.ctx, depth_only, p);
}

void create_main_pipeline(GraphicsBaseline::State& s, const GroupedLights& lights, uint32_t features) {
  GraphicsPipelineDesc d;
  d.vert = spirv::baseline_vert(), d.frag = spirv::baseline_frag();
  d.vertex_stride = sizeof(Vertex);
  d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, px)},
                  {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, nx)},
                  {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, s)},
                  {3, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, mx)}};
  d.cull_back = true;
  d.storage_buffers = BASELINE_BINDING_COUNT;
  d.texel_bindings = BASELINE_TEXEL_BINDINGS;
  d.image_bindings = BASELINE_IMAGE_BINDINGS;
  d.push_size = sizeof(BaselinePush);
  d.frag_constants = light_group_constants(lights.groups);  // as the compute path's
  d.frag_constants.resize(BASELINE_CONSTANT_PCF + 1);
  d.frag_constants[BASELINE_CONSTANT_FEATURES] = features;
  d.frag_constants[BASELINE_CONSTANT_PCF] = s.f.shadow_maps.empty() ? 0 : s.f.shadow_maps[0].pcf;
  s.pipe = create_graphics_pipeline(s.ctx, s.target, d);
}

// Pass 1 of every shadow map into its layer, which the main pass then samples.
void record_shadow_passes(GraphicsBaseline::State& s, VkCommandBuffer c) {
  transition(c, s.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
             VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ACCESS_SHADER_READ_BIT,
             VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
             VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, kDepthStages);
  for (size_t k = 0; k < s.layers.size(); ++k) {
    const ShadowMap& m = s.f.shadow_maps[k];
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = s.layers[k];
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    da.clearValue.depthStencil.depth = 0.0f;  // reversed depth: 0 is "nothing drawn"
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {m.size, m.size}};
    ri.layerCount = 1;
    ri.pDepthAttachment = &da;
    vkCmdBeginRendering(c, &ri);
    vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_GRAPHICS, s.shadow_pipe.pipeline);
    const VkViewport viewport{0, 0, float(m.size), float(m.size), 0, 1};
    vkCmdSetViewport(c, 0, 1, &viewport);
    vkCmdSetScissor(c, 0, 1, &ri.renderArea);
    const BaselineShadowPush push{m.clip_from_world};
    vkCmdPushConstants(c, s.shadow_pipe.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(push), &push);
    VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(c, 0, 1, &s.caster_positions->buffer, &offset);
    vkCmdBindIndexBuffer(c, s.caster_indices->buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(c, s.caster_index_count, 1, 0, 0, 0);
    vkCmdEndRendering(c);
  }
  transition(c, s.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
             VK_ACCESS_SHADER_READ_BIT, kDepthStages, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT);
}

void push_images(Context& ctx, VkCommandBuffer c, VkPipelineLayout layout, VkDescriptorImageInfo shadow,
                 VkDescriptorImageInfo texture) {
  VkWriteDescriptorSet w[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
  w[0].dstBinding = BASELINE_BINDING_SHADOW_DEPTH, w[0].pImageInfo = &shadow;
  w[1].dstBinding = BASELINE_BINDING_TEXTURE, w[1].pImageInfo = &texture;
  for (VkWriteDescriptorSet& x : w) x.descriptorCount = 1, x.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  ctx.push_descriptors(c, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 2, w);
}

// The main pass's draws: one per texture group.
void record_draws(GraphicsBaseline::State& s, VkCommandBuffer c) {
  const Frame& f = s.f;
  const BaselinePush push{f.clip_from_world, f.eye.x, f.eye.y, f.eye.z, f.eye.w, f.exposure, f.tonemap, 0, 0};
  vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_GRAPHICS, s.pipe.pipeline);
  push_buffers(s.ctx, c, VK_PIPELINE_BIND_POINT_GRAPHICS, s.pipe.layout, BASELINE_TEXEL_BINDINGS,
               {{BASELINE_BINDING_MATERIALS, s.materials},
                {BASELINE_BINDING_LIGHTS, s.lights},
                {BASELINE_BINDING_TRI_MATERIAL, s.tri_material},
                {BASELINE_BINDING_SHADOW_MAPS, s.shadow_maps}},
               BASELINE_BINDING_SHADOW_MAPS + 1, "the graphics baseline");
  const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  vkCmdPushConstants(c, s.pipe.layout, stages, 0, sizeof(push), &push);
  VkDeviceSize offset = 0;
  vkCmdBindVertexBuffers(c, 0, 1, &s.vertices->buffer, &offset);
  vkCmdBindIndexBuffer(c, s.indices->buffer, 0, VK_INDEX_TYPE_UINT32);
  for (const DrawGroup& g : s.groups) {
    const Texture& t = g.texture ? s.textures[g.texture - 1] : s.textures.back();
    push_images(s.ctx, c, s.pipe.layout, image_info(s.nearest, s.depth.view), image_info(t.sampler, t.image.view));
    const uint32_t first_triangle = g.first / 3;
    vkCmdPushConstants(c, s.pipe.layout, stages, offsetof(BaselinePush, first_triangle), sizeof(uint32_t),
                       &first_triangle);
    vkCmdDrawIndexed(c, g.count, 1, g.first, 0, 0);
  }
}

}  // namespace

GraphicsBaseline::GraphicsBaseline(Gpu& gpu, const Frame& f, const std::vector<Mesh>& meshes) {
  Context& ctx = gpu.context();
  if (!ctx.has_peer_features)
    throw std::runtime_error(gpu.device_name() +
                             ": the graphics baseline needs Vulkan 1.3 dynamic rendering "
                             "and the geometryShader feature (gl_PrimitiveID)");
  s_ = std::make_unique<State>(ctx, f);
  State& s = *s_;
  const uint32_t maps = map_features(f);
  const uint32_t features =
      (f.shadow_maps.empty() ? 0 : SHADE_FEATURE_SHADOWS) | (maps & (SHADE_FEATURE_TEXTURE | SHADE_FEATURE_PROCEDURAL));
  std::vector<uint32_t> indices, tri_material;
  group_by_texture(f, (features & SHADE_FEATURE_TEXTURE) != 0, indices, tri_material, s.groups);
  BufferSet& b = s.buffers;
  s.vertices = &b.add(f.vertices.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  s.indices = &b.add(indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
  s.materials = &b.add(f.materials.size() * sizeof(Material));
  s.lights = &b.add(f.lights.size() * sizeof(Light));
  s.tri_material = &b.add(tri_material.size() * sizeof(uint32_t));
  s.shadow_maps = &b.add(std::max<size_t>(1, f.shadow_maps.size()) * sizeof(ShadowMap));
  s.image = &b.add(size_t(f.width) * f.height * 4);
  upload(ctx, *s.vertices, f.vertices);
  upload(ctx, *s.indices, indices);
  upload(ctx, *s.materials, f.materials);
  const GroupedLights lights = group_lights(f.lights, f.highlights);
  upload(ctx, *s.lights, lights.lights);
  upload(ctx, *s.tri_material, tri_material);
  upload(ctx, *s.shadow_maps, f.shadow_maps);
  if (features & SHADE_FEATURE_TEXTURE)
    for (const TextureInfo& t : f.textures) s.textures.push_back(frame_texture(ctx, f, t));
  const uint32_t zero[2] = {0, 0}, level0[1] = {0};
  s.textures.push_back({upload_texture(ctx, VK_FORMAT_R16G16B16A16_SFLOAT, {}, 1, 1, zero, level0),
                        create_sampler(ctx, VK_FILTER_NEAREST, VK_SAMPLER_ADDRESS_MODE_REPEAT)});
  create_shadow_passes(s, meshes);
  s.target = create_target(ctx, f.width, f.height, VK_FORMAT_R8G8B8A8_SRGB);
  create_main_pipeline(s, lights, features);
}

GraphicsBaseline::~GraphicsBaseline() {
  State& s = *s_;
  destroy_graphics_pipeline(s.ctx, s.pipe);
  if (s.shadow_pipe.pipeline) destroy_graphics_pipeline(s.ctx, s.shadow_pipe);
  for (VkImageView v : s.layers) vkDestroyImageView(s.ctx.device, v, nullptr);
  destroy_image(s.ctx, s.depth);
  vkDestroySampler(s.ctx.device, s.nearest, nullptr);
  for (Texture& t : s.textures) destroy_texture(s.ctx, t);
  destroy_target(s.ctx, s.target);
}

void GraphicsBaseline::run() { draw(false); }

void GraphicsBaseline::draw(bool copy_out) {
  State& s = *s_;
  VkClearColorValue clear{};
  clear.float32[0] = s.f.background.r, clear.float32[1] = s.f.background.g, clear.float32[2] = s.f.background.b;
  clear.float32[3] = 1;
  submit_and_wait(s.ctx, [&](VkCommandBuffer c) {
    record_shadow_passes(s, c);
    record_pass(
        c, s.target, clear, [&](VkCommandBuffer cmd) { record_draws(s, cmd); }, copy_out ? s.image : nullptr, nullptr);
  });
}

std::vector<uint32_t> GraphicsBaseline::image() {
  draw(true);
  return read_rgba8(s_->ctx, s_->target, *s_->image);
}

}  // namespace vks
