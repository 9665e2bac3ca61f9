// The benchmark baseline: the same triangles drawn by Vulkan's graphics
// pipeline with the same Phong shading (textbook 18.1-18.2, lighting.h) in a
// fragment shader, the hardware depth test and an sRGB attachment; the same
// shadow maps (textbook 18.3) drawn by depth-only passes into the layers of a
// depth image and filtered with shadow.h's bias and PCF, the same textures
// (18.4) as mipmapped images through the hardware's trilinear sampler, the
// same procedural textures (texture.h) filtered over the hardware's derivatives.
#ifndef VKSCAN_BASELINE_H
#define VKSCAN_BASELINE_H
#include "bridge.h"
#include "lighting.h"

#define BASELINE_BINDING_MATERIALS 0
#define BASELINE_BINDING_LIGHTS 1
#define BASELINE_BINDING_TRI_MATERIAL 2
#define BASELINE_BINDING_SHADOW_MAPS 3
#define BASELINE_BINDING_SHADOW_DEPTH 4  // sampler2DArray: layer k is map k
#define BASELINE_BINDING_TEXTURE 5       // sampler2D: the texture of the draw's triangles
#define BASELINE_BINDING_COUNT 6
// The buffers read as texel buffers, as shade.comp reads them (an equal peer).
#define BASELINE_TEXEL_BINDINGS                                                               \
  (TEXEL_BINDING(BASELINE_BINDING_MATERIALS, 4) | TEXEL_BINDING(BASELINE_BINDING_LIGHTS, 4) | \
   TEXEL_BINDING(BASELINE_BINDING_TRI_MATERIAL, 1) | TEXEL_BINDING(BASELINE_BINDING_SHADOW_MAPS, 4))
#define BASELINE_IMAGE_BINDINGS ((1u << BASELINE_BINDING_SHADOW_DEPTH) | (1u << BASELINE_BINDING_TEXTURE))

// The fragment stage's specialization constants after the light groups'
// (constant_id 0-4): what the frame needs (SHADE_FEATURE_SHADOWS, _TEXTURE
// and the procedural kinds' bits, shade.h) and every shadow map's pcf.
#define BASELINE_CONSTANT_FEATURES 5
#define BASELINE_CONSTANT_PCF 6

struct BaselinePush {
  mat4 clip_from_world;
  float eye_x, eye_y, eye_z, eye_w;
  float exposure;
  uint tonemap;
  // The draw's first triangle (triangles are drawn grouped by texture, and
  // gl_PrimitiveID counts from 0 in each draw).
  uint first_triangle;
  uint pad0;
};
SHARED_STRUCT(BaselinePush, 96);

// A shadow map's depth-only pass.
struct BaselineShadowPush {
  mat4 clip_from_world;
};
SHARED_STRUCT(BaselineShadowPush, 64);

// The points' baseline (POINT_LIST): the same points as raster_points.comp
// draws, squares of `size` pixels, in their colors.
struct PointsBaselinePush {
  mat4 clip_from_world;
  float size;
  float exposure;
  uint tonemap;
  uint pad0;
};
SHARED_STRUCT(PointsBaselinePush, 80);

#endif
