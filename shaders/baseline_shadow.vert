#version 460
// The baseline's shadow maps: a depth-only pass per map, WC vertices through
// the map's projection (y flipped as in baseline.vert: row 0 of a map is its
// top, as shadow.h's shadow_project counts).
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"

layout(location = 0) in vec3 position;
layout(push_constant) uniform Push { BaselineShadowPush pc; };

void main() {
  vec4 clip = pc.clip_from_world * vec4(position, 1.0);
  gl_Position = vec4(clip.x, -clip.y, clip.z, clip.w);
}
