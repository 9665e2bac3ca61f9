#version 460
// The points' baseline fragment stage: the point's color, unlit, as shade.comp shows points.
#extension GL_GOOGLE_include_directive : require
#include "shared/baseline.h"
#include "shared/shade.h"

layout(location = 0) in vec3 point_color;
layout(location = 0) out vec4 color;

layout(push_constant) uniform Push { PointsBaselinePush pc; };

void main() { color = vec4(tone_map(point_color, pc.exposure, pc.tonemap), 1.0); }  // the sRGB attachment encodes
