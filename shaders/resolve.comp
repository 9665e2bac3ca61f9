#version 460
// Linear color -> exposure and tone map -> 8-bit sRGB image.
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = RESOLVE_BINDING_COLOR) readonly buffer Color { vec4 color[]; };
layout(std430, binding = RESOLVE_BINDING_IMAGE) writeonly buffer Image { uint image[]; };

layout(push_constant) uniform Push { ResolvePush pc; };

void main() {
  uint p = LINEAR_INVOCATION;
  if (p >= pc.width * pc.height) return;
  image[p] = pack_srgb8(tone_map(color[p].rgb, pc.exposure, pc.tonemap));
}
