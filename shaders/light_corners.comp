#version 460
// Flat and Gouraud shading light the three vertices of each triangle in WC
// with the Phong reflection model (textbook 18.2); one invocation per triangle.
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(std430, binding = CORNERS_BINDING_TRIS) readonly buffer Tris { TriShade tris[]; };
layout(std430, binding = CORNERS_BINDING_VERTICES) readonly buffer Vertices { Vertex vertices[]; };
layout(std430, binding = CORNERS_BINDING_MATERIALS) readonly buffer Materials { Material materials[]; };
layout(std430, binding = CORNERS_BINDING_LIGHTS) readonly buffer Lights { Light lights[]; };
#define LIGHT_SSBO(i) lights[i]
layout(std430, binding = CORNERS_BINDING_CORNERS) writeonly buffer CornerColors { Corners corners[]; };

layout(push_constant) uniform Push { CornersPush push; };
CornersPush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)
LIGHT_GROUP_CONSTANTS(0)  // constant_id 0-4: kLightGroups

void main() {
  pc = push;
  uint t = LINEAR_INVOCATION;
  if (t >= pc.tri_count) return;
  TriShade tri = tris[t];
  if (tri.shading == SHADING_PHONG || tri.shading == SHADING_GIVEN) return;
  uint b = pc.vertex_base;
  Vertex v[3] = Vertex[3](vertices[tri.v0 - b], vertices[tri.v1 - b], vertices[tri.v2 - b]);
  Material m = corner_material(materials[tri.material]);
  vec3 face = face_normal(v[0], v[1], v[2]);
  vec4 eye = vec4(pc.eye_x, pc.eye_y, pc.eye_z, pc.eye_w);
  Corners out_c;
  for (int i = 0; i < 3; ++i) {
    vec3 p = vertex_position(v[i]);
    vec3 a = direction_to_eye(eye, p);
    Material mi = tri.vertex_od != 0u ? with_vertex_od(m, vertex_od(v[i])) : m;  // vertex colors
    vec3 n = facing_normal(mi, vertex_normal(v[i], face), a);
    vec3 c;
    SUM_LIGHTS(c, LIGHT_SSBO, kLightGroups, mi, p, n, a);
    out_c.c[3 * i] = c.x;
    out_c.c[3 * i + 1] = c.y;
    out_c.c[3 * i + 2] = c.z;
  }
  corners[t] = out_c;
}
