// `vkscan radiosity --save-gltf FILE.glb|FILE.gltf`: the solved scene as a
// glTF 2.0 file other tools open: the display mesh with each vertex's
// radiosity as COLOR_0 (linear, the values the renderer interpolates,
// before the exposure) and an unlit material (KHR_materials_unlit), and the
// camera, so that any glTF viewer shows the baked lighting.
#pragma once
#include <string>

#include "frame/camera.h"
#include "scene/mesh.h"

namespace vks {

// `mesh`: positions in world coordinates, `colors` the displayed vertex
// radiosities (times the exposure). glTF's colors lie in [0, 1]: each
// triangle is cut where a channel crosses 1, so that the clamped colors,
// interpolated, are the clamped interpolation the renderer shows.
// .glb: one binary file; .gltf: JSON with the buffer embedded as base64.
void save_gltf(const std::string& path, const Mesh& mesh, const Camera& camera, double aspect);

// The cut (exposed for the tests): every triangle split along the lines where
// a color channel is 1, each piece fanned, its colors clamped to [0, 1].
Mesh clamped_colors(const Mesh& mesh);

}  // namespace vks
