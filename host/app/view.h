// `vkscan view SCENE [the render flags]`: the frames `vkscan render` writes,
// in a window, with an orbit camera and keys for the modes (docs/rendering.md).
#pragma once
#include "app/render.h"

namespace vks {

// Returns the exit code: 0 after q or Esc, 2 without a display or a device
// that can present. Throws std::invalid_argument for flags a window has no use for.
int run_view(const RenderOptions& o);

}  // namespace vks
