#version 460
// The points' baseline vertex stage: WC points to clip space (y flipped, as
// baseline.vert), each drawn as a square of pc.size pixels in its color.
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
layout(location = 0) out vec3 point_color;

layout(push_constant) uniform Push { PointsBaselinePush pc; };

void main() {
  vec4 clip = pc.clip_from_world * vec4(position, 1.0);
  gl_Position = vec4(clip.x, -clip.y, clip.z, clip.w);
  gl_PointSize = pc.size;
  point_color = color;
}
