// The host stages' one tool for the CPU's cores: fn(i) for every i in [0, n),
// in contiguous blocks on up to hardware_concurrency() threads. Each i writes
// only its own results, so the output is the same for any thread count.
#pragma once
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vks {

// hardware_concurrency() - 1 threads started on first use and kept: starting a
// thread per call cost 60-80 us on this project's virtual machines, a fifth of
// a small stage. The calling thread runs block 0 itself.
class WorkerPool {
 public:
  static WorkerPool& get() {
    static WorkerPool pool;
    return pool;
  }
  size_t workers() const { return threads_.size(); }
  // block(b) for b in [0, blocks), blocks <= workers() + 1; returns when all are done.
  void run(size_t blocks, const std::function<void(size_t)>& block) {
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &block, next_ = 1, blocks_ = blocks, busy_ = blocks - 1, ++generation_;
    }
    wake_.notify_all();
    std::exception_ptr failed;
    try {
      block(0);
    } catch (...) {
      failed = std::current_exception();  // rethrown once the workers are done with `block`
    }
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return busy_ == 0; });
    job_ = nullptr;
    if (failed) std::rethrow_exception(failed);
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

 private:
  WorkerPool() {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency()) - 1;
    for (unsigned i = 0; i < n; ++i) threads_.emplace_back([this] { work(); });
  }
  void work() {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && next_ < blocks_); });
      if (stop_) return;
      const size_t b = next_++;
      if (next_ == blocks_) seen = generation_;  // this call's blocks are all taken
      const std::function<void(size_t)>* job = job_;
      lock.unlock();
      (*job)(b);
      lock.lock();
      if (--busy_ == 0) done_.notify_one();
    }
  }
  std::mutex m_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t)>* job_ = nullptr;
  size_t next_ = 0, blocks_ = 0, busy_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// `min_per_thread`: the fewest i worth a thread of their own (4096 suits a
// few dozen instructions per i; below that a thread costs more than it saves).
template <class Fn>
void parallel_for(size_t n, Fn&& fn, size_t min_per_thread = 4096) {
  WorkerPool& pool = WorkerPool::get();
  const size_t threads = std::min<size_t>(pool.workers() + 1, (n + min_per_thread - 1) / min_per_thread);
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  const size_t block = (n + threads - 1) / threads;
  pool.run(threads, [&](size_t t) {
    for (size_t i = t * block; i < std::min(n, (t + 1) * block); ++i) fn(i);
  });
}

}  // namespace vks
