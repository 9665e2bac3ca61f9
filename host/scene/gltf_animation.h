// A glTF file's animations (its channels of node translation, rotation and
// scale) as vkscan animations; see gltf_animation.cpp.
#pragma once
#include <vector>

#include "scene/animation.h"
#include "scene/gltf_accessors.h"

namespace vks {

// `rig_node`: for each of the file's nodes its index in the NodeRig, or -1
// for a node outside the scene drawn. Every message names the JSON path.
std::vector<Animation> gltf_animations(const GltfAccessors& r, const std::vector<int>& rig_node);

}  // namespace vks
