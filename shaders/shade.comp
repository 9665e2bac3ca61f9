#version 460
// Shading from the visibility buffer (textbook 18.2): each pixel looks up the
// triangle that won its z-buffer entry, recomputes that triangle's
// perspective-correct barycentrics, applies its texture, procedural and bump
// maps (textbook 18.4), shades it flat, Gouraud or Phong, and writes the 8-bit
// sRGB pixel (after exposure and tone map) and, if asked, the linear color
// and the normal and albedo AOVs.
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(binding = SHADE_BINDING_ZBUF) uniform usamplerBuffer zbuf_texels;
layout(std430, binding = SHADE_BINDING_RUNS) readonly buffer Runs { uint runs[]; };
layout(binding = SHADE_BINDING_LBUF) uniform usamplerBuffer lbuf_texels;
layout(push_constant) uniform Push { ShadePush push; };
ShadePush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)
#include "shared/shade_kernel.h"

// p / width without an integer division (lavapipe divides lane by lane): a
// band holds at most 2^24 pixels (GpuRenderer::prepare), so float(p) is exact
// and the float quotient is within 1 of the row, which one step corrects.
uint row_of(uint p) {
  uint y = uint((float(p) + 0.5) / float(pc.width));
  return y * pc.width > p ? y - 1u : (y + 1u) * pc.width <= p ? y + 1u : y;
}

// Pixel p of the band holds a triangle or a line (classify.comp).
void shade_pixel(uint p) {
  uint id = key_id(zbuf_key(zbuf_texels, p));
  if (id < pc.id_begin || id >= pc.id_end) return;  // another chunk's (host/frame/bands.h)
  uint line = (kOutputs & SHADE_SHOW_LINES) != 0u ? texelFetch(lbuf_texels, int(p)).x : 0u;
  if (!needs_shading(id, line, kOutputs)) return;
  uint y = row_of(p);
  AovTexel aov;
  vec3 c = shade_visible(p - y * pc.width, y, id, line, aov);
  image[p] = pack_srgb8(tone_map(c, pc.exposure, pc.tonemap));
  if ((kOutputs & SHADE_WRITE_COLOR) != 0u) color[p] = vec4(c, 1.0);
  if ((kOutputs & SHADE_WRITE_AOVS) != 0u) aovs[p] = aov;
}

// Each group of RUNS_PER_PASS x RUN_PIXELS invocations takes kPasses x
// RUNS_PER_PASS consecutive runs of the list, RUNS_PER_PASS at a time, and the
// next ones a dispatch further on while the list is longer than the dispatch
// (RUN_LIST_MAX_GROUPS).
void main() {
  pc = push;
  load_frame_constants();
  uint lane = gl_LocalInvocationID.x % RUN_PIXELS;
  const uint per_group = kPasses * RUNS_PER_PASS;
  uint next_chunk = gl_NumWorkGroups.x * per_group - (kPasses - 1u) * RUNS_PER_PASS;
  uint pass = 0u;
  for (uint slot = gl_WorkGroupID.x * per_group + gl_LocalInvocationID.x / RUN_PIXELS; slot < runs[RUN_LIST_COUNT];) {
    uint p = runs[RUN_LIST_HEADER + slot] * RUN_PIXELS + lane;
    if (p < pc.width * pc.rows) shade_pixel(p);
    pass = pass + 1u == kPasses ? 0u : pass + 1u;
    slot += pass == 0u ? next_chunk : RUNS_PER_PASS;
  }
}
