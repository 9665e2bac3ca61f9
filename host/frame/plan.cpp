#include "frame/plan.h"

#include <algorithm>

namespace vks {

FramePlan plan_frame(const Frame& f, const PlanLimits& limits) {
  FramePlan plan;
  plan.band_rows = band_rows(f.width, f.height, limits.pixel_bytes,
                             std::min(limits.binding, limits.pixel_bytes * limits.band_pixels));
  for (int row0 = 0; row0 < f.height; row0 += plan.band_rows)
    plan.bands.push_back({row0, std::min(plan.band_rows, f.height - row0)});
  // The tile path has no raster jobs: its buffers fit one binding each with none.
  const bool has_lists = !f.tiles.empty();
  if (limits.tile_path && has_lists && plan.bands.size() == 1 && fits_one_binding(f, 0, limits.binding)) {
    plan.path = RenderPath::tiles;
    return plan;
  }
  if (has_lists) {
    make_raster_jobs(f, plan.made);
    plan.jobs = plan.made;
  } else {
    plan.jobs = f.jobs;
  }
  plan.chunks = split_into_chunks(f, plan.jobs, limits.binding);
  return plan;
}

}  // namespace vks
