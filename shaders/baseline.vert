#version 460
// Baseline vertex stage: WC vertices to clip space (y flipped: Vulkan's
// framebuffer is y down like vkscan's images, vkscan's NDC is y up).
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;

layout(push_constant) uniform Push { BaselinePush pc; };

void main() {
  vec4 clip = pc.clip_from_world * vec4(position, 1.0);
  gl_Position = vec4(clip.x, -clip.y, clip.z, clip.w);
  world_position = position;
  world_normal = normal;
}
