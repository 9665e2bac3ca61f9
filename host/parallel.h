// The host stages' one tool for the CPU's cores: fn(i) for every i in [0, n),
// or fn(block, begin, end), in contiguous blocks on up to
// hardware_concurrency() threads. Each i writes only its own results, and
// blocks' results are joined in block order, so the output is the same for
// any thread count.
#pragma once
#include <algorithm>
#include <atomic>
#include <chrono>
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
// a small stage. The calling thread runs block 0 itself. A thread that ran out
// of work spins for kSpin before it sleeps: a frame's stages call run() a few
// microseconds apart, and waking a sleeping thread cost 27 us a call here.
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
      job_ = &block, next_ = 1, blocks_ = blocks, busy_ = blocks - 1;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    std::exception_ptr failed;
    try {
      block(0);
    } catch (...) {
      failed = std::current_exception();  // rethrown once the workers are done with `block`
    }
    spin_while([&] { return busy_.load(std::memory_order_acquire) != 0; });
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return busy_ == 0; });
    job_ = nullptr;
    if (failed) std::rethrow_exception(failed);
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

 private:
  static constexpr std::chrono::microseconds kSpin{50};

  template <class Busy>
  static void spin_while(Busy&& busy) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (busy() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  }
  WorkerPool() {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency()) - 1;
    for (unsigned i = 0; i < n; ++i) threads_.emplace_back([this] { work(); });
  }
  void work() {
    uint64_t seen = 0;
    for (;;) {
      spin_while([&] { return generation_.load(std::memory_order_acquire) == seen; });
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && next_ < blocks_); });
      if (stop_) return;
      const size_t b = next_++;
      if (next_ == blocks_) seen = generation_;  // this call's blocks are all taken
      const std::function<void(size_t)>* job = job_;
      lock.unlock();
      (*job)(b);
      lock.lock();
      if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) done_.notify_one();
    }
  }
  std::mutex m_;
  std::condition_variable wake_, done_;
  const std::function<void(size_t)>* job_ = nullptr;
  size_t next_ = 0, blocks_ = 0;
  std::atomic<size_t> busy_ = 0;
  std::atomic<uint64_t> generation_ = 0;  // one more for each run() (and for the stop)
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// fn(b, begin, end) for block b of [0, n): contiguous blocks in order, one per
// thread, on up to hardware_concurrency() threads; returns how many blocks.
// `min_per_thread`: the fewest i worth a thread of their own (4096 suits a
// few dozen instructions per i; below that a thread costs more than it saves).
template <class Fn>
size_t parallel_blocks(size_t n, Fn&& fn, size_t min_per_thread = 4096) {
  WorkerPool& pool = WorkerPool::get();
  const size_t threads = std::min<size_t>(pool.workers() + 1, (n + min_per_thread - 1) / min_per_thread);
  if (threads <= 1) {
    fn(size_t(0), size_t(0), n);
    return 1;
  }
  const size_t block = (n + threads - 1) / threads;
  pool.run(threads, [&](size_t t) { fn(t, std::min(n, t * block), std::min(n, (t + 1) * block)); });
  return threads;
}

// fn(i) for every i in [0, n), in parallel_blocks' blocks.
template <class Fn>
void parallel_for(size_t n, Fn&& fn, size_t min_per_thread = 4096) {
  parallel_blocks(n, [&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) fn(i);
  }, min_per_thread);
}

}  // namespace vks
