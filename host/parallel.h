// The host stages' one tool for the CPU's cores: fn(i) for every i in [0, n),
// in contiguous blocks on up to hardware_concurrency() threads. Each i writes
// only its own results, so the output is the same for any thread count.
#pragma once
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace vks {

template <class Fn>
void parallel_for(size_t n, Fn&& fn) {
  constexpr size_t kMinPerThread = 4096;  // below this a thread costs more than it saves
  const size_t threads = std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()),
                                          (n + kMinPerThread - 1) / kMinPerThread);
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> pool;
  const size_t block = (n + threads - 1) / threads;
  for (size_t t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (size_t i = t * block; i < std::min(n, (t + 1) * block); ++i) fn(i);
    });
  for (size_t i = 0; i < std::min(n, block); ++i) fn(i);
  for (std::thread& th : pool) th.join();
}

}  // namespace vks
