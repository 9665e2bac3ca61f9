// What a vkscan::Scene holds, for the API's own files.
#pragma once
#include "scene/scene.h"
#include "vkscan/vkscan.h"

namespace vkscan {

struct Scene::Impl {
  vks::Scene scene;
};

}  // namespace vkscan
