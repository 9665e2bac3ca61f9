#version 460
// Baseline vertex stage: WC vertices to clip space (y flipped: Vulkan's
// framebuffer is y down like vkscan's images, vkscan's NDC is y up).
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 st;     // texture coordinates
layout(location = 3) in vec3 model;  // MC, where solid procedural textures live
layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec2 texture_st;
layout(location = 3) out vec3 model_position;

layout(push_constant) uniform Push { BaselinePush pc; };

void main() {
  vec4 clip = pc.clip_from_world * vec4(position, 1.0);
  gl_Position = vec4(clip.x, -clip.y, clip.z, clip.w);
  world_position = position;
  world_normal = normal;
  texture_st = st;
  model_position = model;
}
