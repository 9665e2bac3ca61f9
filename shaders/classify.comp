#version 460
// Before shading (textbook 18.2): one invocation per CLASSIFY_RUNS runs of
// RUN_PIXELS pixels of the band. It counts the covered pixels, writes the color
// and AOVs of the pixels with nothing to shade (the background; the image is
// filled with its color before), and appends each run to the list the shading
// pass walks if any pixel of it shows a triangle or a line.
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_arithmetic : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(binding = CLASSIFY_BINDING_ZBUF) uniform usamplerBuffer zbuf_texels;
layout(binding = CLASSIFY_BINDING_LBUF) uniform usamplerBuffer lbuf_texels;
layout(std430, binding = CLASSIFY_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, binding = CLASSIFY_BINDING_AOVS) writeonly buffer Aovs { AovTexel aovs[]; };
layout(std430, binding = CLASSIFY_BINDING_COUNTERS) buffer Counters { uint covered; };
layout(std430, binding = CLASSIFY_BINDING_RUNS) buffer Runs { uint runs[]; };

#include "shared/shade_words.h"

layout(push_constant) uniform Push { ClassifyPush push; };
ClassifyPush pc;  // = push, read at the top of main() (bridge.h: PUSH_ONCE)
layout(constant_id = 0) const uint kOutputs = SHADE_SHOW_SOLID;  // SHADE_WRITE_*, SHADE_SHOW_*
layout(constant_id = 1) const uint kPasses = 1u;  // of a shading group (shade.h)

void main() {
  pc = push;
  uint first = LINEAR_INVOCATION * CLASSIFY_RUNS;  // the invocation's first run
  vec3 bg = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
  uint covered_here = 0u;
  uint any = 0u;  // bit r: run first + r needs shading
  uvec4 pair = uvec4(0u);
  for (uint r = 0u; r < CLASSIFY_RUNS; ++r) {
    for (uint k = 0u; k < RUN_PIXELS; ++k) {
      uint p = (first + r) * RUN_PIXELS + k;
      bool in_band = p < pc.pixels;
      // Two pixels' entries per fetch (RUN_PIXELS is even; the z-buffer is padded
      // to an even count), none beyond the band.
      if (k % 2u == 0u) pair = texelFetch(zbuf_texels, int(min(p, pc.pixels - 1u) / 2u));
      uint id = in_band ? key_id(packUint2x32(k % 2u == 0u ? pair.xy : pair.zw)) : 0u;
      uint line = in_band && (kOutputs & SHADE_SHOW_LINES) != 0u ? texelFetch(lbuf_texels, int(p)).x : 0u;
      covered_here += id != 0u ? 1u : 0u;
      if (!in_band) continue;
      if (needs_shading(id, line, kOutputs)) {
        any |= 1u << r;
        continue;
      }
      if ((kOutputs & SHADE_WRITE_COLOR) != 0u) color[p] = vec4(bg, 1.0);
      if ((kOutputs & SHADE_WRITE_AOVS) != 0u) aovs[p] = AovTexel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    }
  }
  // One sum and one atomic per subgroup for the count (covered_here is the
  // lane's; a ballot per pixel cost more: lavapipe builds one lane by lane).
  uint covered_by_subgroup = subgroupAdd(covered_here);
  if (subgroupElect() && covered_by_subgroup != 0u) atomicAdd(covered, covered_by_subgroup);
  // One atomic per subgroup for the list too: the subgroup's runs that need
  // shading take consecutive slots from base on, in pixel order (lane by lane,
  // each lane's runs in turn): a lane's runs start after all runs of the lanes
  // before it.
  uint count = subgroupAdd(uint(bitCount(any))), before = subgroupExclusiveAdd(uint(bitCount(any)));
  if (count == 0u) return;
  uint base = 0u;
  if (subgroupElect()) {
    base = atomicAdd(runs[RUN_LIST_COUNT], count);
    // Every (kPasses x RUNS_PER_PASS)-th slot opens a workgroup of the shading
    // pass, up to the dispatch limit; beyond it the shading groups loop over the list.
    const uint per_group = kPasses * RUNS_PER_PASS;
    uint opened = min((base + count + per_group - 1u) / per_group, RUN_LIST_MAX_GROUPS) -
                  min((base + per_group - 1u) / per_group, RUN_LIST_MAX_GROUPS);
    if (opened != 0u) atomicAdd(runs[0], opened);
  }
  uint slot = RUN_LIST_HEADER + subgroupBroadcastFirst(base) + before;
  for (uint r = 0u; r < CLASSIFY_RUNS; ++r)
    if ((any & (1u << r)) != 0u) runs[slot + bitCount(any & ((1u << r) - 1u))] = first + r;
}
