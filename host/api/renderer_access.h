// What the command line's window (`vkscan view`) needs of a Renderer beyond
// the public API: its Vulkan device, to present the frames it renders.
#pragma once
#include "vkscan/vkscan.h"

namespace vkscan {

// The renderer's device, or null for the CPU reference.
vks::Gpu* gpu_of(Renderer& renderer);

}  // namespace vkscan
