// Wall-clock timing of host stages: one clock and one conversion to ms.
#pragma once
#include <chrono>

namespace vks {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace vks
