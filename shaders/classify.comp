#version 460
// Before shading (seed 18.2): one invocation per run of RUN_PIXELS pixels of
// the band. It counts the covered pixels, writes the color and AOVs of the
// pixels with nothing to shade (the background; the image is filled with its
// color before), and appends the run to the list the shading pass walks if any
// pixel of it shows a triangle or a line.
#extension GL_GOOGLE_include_directive : require
#include "shared/shade.h"
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = SHADE_GROUP_SIZE) in;

layout(binding = CLASSIFY_BINDING_ZBUF) uniform usamplerBuffer zbuf_texels;
layout(binding = CLASSIFY_BINDING_LBUF) uniform usamplerBuffer lbuf_texels;
layout(std430, binding = CLASSIFY_BINDING_COLOR) writeonly buffer Color { vec4 color[]; };
layout(std430, binding = CLASSIFY_BINDING_AOVS) writeonly buffer Aovs { AovTexel aovs[]; };
layout(std430, binding = CLASSIFY_BINDING_COUNTERS) buffer Counters { uint covered; };
layout(std430, binding = CLASSIFY_BINDING_RUNS) buffer Runs { uint runs[]; };

#include "shared/shade_words.h"

layout(push_constant) uniform Push { ClassifyPush pc; };
layout(constant_id = 0) const uint kOutputs = SHADE_SHOW_SOLID;  // SHADE_WRITE_*, SHADE_SHOW_*

void main() {
  uint run = LINEAR_INVOCATION;
  bool inside = run * RUN_PIXELS < pc.pixels;
  vec3 bg = vec3(pc.bg_r, pc.bg_g, pc.bg_b);
  uint covered_here = 0u;
  bool any = false;
  for (uint k = 0u; k < RUN_PIXELS; ++k) {
    uint p = run * RUN_PIXELS + k;
    bool in_band = inside && p < pc.pixels;
    uint id = in_band ? key_id(zbuf_key(zbuf_texels, p)) : 0u;
    uint line = in_band && (kOutputs & SHADE_SHOW_LINES) != 0u ? texelFetch(lbuf_texels, int(p)).x : 0u;
    covered_here += subgroupBallotBitCount(subgroupBallot(id != 0u));
    if (!in_band) continue;
    if (needs_shading(id, line, kOutputs)) {
      any = true;
      continue;
    }
    if ((kOutputs & SHADE_WRITE_COLOR) != 0u) color[p] = vec4(bg, 1.0);
    if ((kOutputs & SHADE_WRITE_AOVS) != 0u) aovs[p] = AovTexel(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  }
  // One atomic per subgroup for the count (covered_here is the subgroup's).
  if (subgroupElect() && covered_here != 0u) atomicAdd(covered, covered_here);
  // One atomic per subgroup for the list too: the subgroup's runs that need
  // shading take consecutive slots from base on.
  uvec4 listed = subgroupBallot(any);
  uint count = subgroupBallotBitCount(listed);
  if (count == 0u) return;
  uint base = 0u;
  if (subgroupElect()) {
    base = atomicAdd(runs[RUN_LIST_COUNT], count);
    // Every RUNS_PER_GROUP-th slot opens a workgroup of the shading pass, up to
    // the dispatch limit; beyond it the shading groups loop over the list.
    uint opened = min((base + count + RUNS_PER_GROUP - 1u) / RUNS_PER_GROUP, RUN_LIST_MAX_GROUPS) -
                  min((base + RUNS_PER_GROUP - 1u) / RUNS_PER_GROUP, RUN_LIST_MAX_GROUPS);
    if (opened != 0u) atomicAdd(runs[0], opened);
  }
  base = subgroupBroadcastFirst(base);
  if (any) runs[RUN_LIST_HEADER + base + subgroupBallotExclusiveBitCount(listed)] = run;
}
