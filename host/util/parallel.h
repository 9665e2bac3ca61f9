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
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vks {

// hardware_concurrency() - 1 threads started on first use and kept: starting a
// thread per call cost 60-80 us on this project's virtual machines, a fifth of
// a small stage. The calling thread works too. Every thread claims the next
// block when it finishes one, so a slower core does fewer (one of these
// machines' two cores ran the same block 1.6x slower than the other). A thread
// that ran out of work spins for kSpin before it sleeps: a frame's stages
// call run() a few microseconds apart, and waking a sleeping thread cost 27 us
// a call here. One call has the pool at a time: a call made while another
// thread's has it, or from inside a block, runs its blocks one after another
// on its own thread (several Renderers on several threads each build their
// frames alone rather than wait; the same blocks, so the same results).
class WorkerPool {
 public:
  static WorkerPool& get() {
    static WorkerPool pool;
    return pool;
  }
  size_t workers() const { return threads_.size(); }
  // block(b) for every b in [0, blocks); returns when all are done, rethrowing
  // the first exception a block threw.
  void run(size_t blocks, const std::function<void(size_t)>& block) {
    std::unique_lock<std::mutex> one_call(calls_, std::defer_lock);
    if (in_block || !one_call.try_lock()) {
      for (size_t b = 0; b < blocks; ++b) block(b);
      return;
    }
    run_held(blocks, block);
  }
  // fn() once on every thread of the pool, the caller's included, all at
  // the same time: for work whose point is where it runs (each core's caches
  // warmed), not what it returns. Each waits until every thread has taken
  // one, so that no thread takes two. Where the pool is another call's, fn()
  // runs once, on the caller's thread.
  void on_every_thread(const std::function<void()>& fn) {
    std::unique_lock<std::mutex> one_call(calls_, std::defer_lock);
    if (in_block || !one_call.try_lock()) return fn();
    const size_t threads = workers() + 1;
    std::atomic<size_t> arrived = 0;
    run_held(threads, [&](size_t) {
      arrived.fetch_add(1, std::memory_order_acq_rel);
      while (arrived.load(std::memory_order_acquire) < threads) std::this_thread::yield();
      fn();
    });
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
  static inline thread_local bool in_block = false;  // this thread runs a block of some call

  // run() with calls_ held.
  void run_held(size_t blocks, const std::function<void(size_t)>& block) {
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &block, blocks_ = blocks, failed_ = nullptr;
      next_.store(0), left_.store(blocks);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    claim_blocks(block, blocks);
    spin_while([&] { return left_.load(std::memory_order_acquire) != 0; });
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return left_ == 0 && joined_ == 0; });  // no worker still holds `block`
    job_ = nullptr;
    if (failed_) std::rethrow_exception(failed_);
  }
  template <class Busy>
  static void spin_while(Busy&& busy) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    while (busy() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  }
  WorkerPool() {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency()) - 1;
    for (unsigned i = 0; i < n; ++i) threads_.emplace_back([this] { work(); });
  }
  void claim_blocks(const std::function<void(size_t)>& block, size_t blocks) {
    for (size_t b; (b = next_.fetch_add(1)) < blocks;) {
      try {
        in_block = true;
        block(b);
        in_block = false;
      } catch (...) {
        in_block = false;
        std::lock_guard<std::mutex> lock(m_);
        if (!failed_) failed_ = std::current_exception();
      }
      if (left_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(m_);
        done_.notify_all();
      }
    }
  }
  void work() {
    uint64_t seen = 0;
    for (;;) {
      spin_while([&] { return generation_.load(std::memory_order_acquire) == seen; });
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (!job_) continue;  // that call is over
      const std::function<void(size_t)>& job = *job_;
      const size_t blocks = blocks_;
      ++joined_;
      lock.unlock();
      claim_blocks(job, blocks);
      lock.lock();
      if (--joined_ == 0) done_.notify_all();
    }
  }
  std::mutex calls_;  // held by the call that has the pool
  std::mutex m_;
  std::condition_variable wake_, done_;
  // The call in progress (under m_): its blocks, and the workers working on it.
  const std::function<void(size_t)>* job_ = nullptr;
  size_t blocks_ = 0, joined_ = 0;
  std::exception_ptr failed_;
  std::atomic<size_t> next_ = 0, left_ = 0;  // the next block to claim; blocks not yet done
  std::atomic<uint64_t> generation_ = 0;     // one more for each run() (and for the stop)
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// fn(b, begin, end) for block b of [0, n): contiguous blocks in order,
// kBlocksPerThread of them for each thread used (up to
// hardware_concurrency()); returns how many blocks. `min_per_thread`: the
// fewest i worth a thread of their own (4096 suits a few dozen instructions
// per i; below that a thread costs more than it saves).
constexpr size_t kBlocksPerThread = 4;
inline size_t max_blocks() { return (WorkerPool::get().workers() + 1) * kBlocksPerThread; }

template <class Fn>
size_t parallel_blocks(size_t n, Fn&& fn, size_t min_per_thread = 4096) {
  WorkerPool& pool = WorkerPool::get();
  const size_t threads = std::min<size_t>(pool.workers() + 1, (n + min_per_thread - 1) / min_per_thread);
  if (threads <= 1) {
    fn(size_t(0), size_t(0), n);
    return 1;
  }
  const size_t blocks = threads * kBlocksPerThread, per_block = (n + blocks - 1) / blocks;
  pool.run(blocks, [&](size_t b) { fn(b, std::min(n, b * per_block), std::min(n, (b + 1) * per_block)); });
  return blocks;
}

// fn(i) for every i in [0, n), in parallel_blocks' blocks. fn is inlined
// into the block's loop (flatten): called per i, it reloaded every capture
// per i (a transform of the bunny's vertices took 1.2x as long).
template <class Fn>
void parallel_for(size_t n, Fn&& fn, size_t min_per_thread = 4096) {
  parallel_blocks(
      n,
      [&](size_t, size_t begin, size_t end) __attribute__((flatten)) {
        for (size_t i = begin; i < end; ++i) fn(i);
      },
      min_per_thread);
}

// memcpy in blocks of at least 64 KiB on the pool's threads. For a frame's
// uploads and read-backs: one thread's memcpy of a 1080p frame's 8 MB of
// records left them dirty in one core's cache, and the kernels reading them
// on every core ran 1.3 ms slower than on records already in the caches;
// split, the whole frame took 0.6 ms less (bench/python_frames.py).
inline void parallel_copy(void* to, const void* from, size_t bytes) {
  parallel_blocks(
      bytes,
      [&](size_t, size_t begin, size_t end) {
        std::memcpy(static_cast<char*>(to) + begin, static_cast<const char*>(from) + begin, end - begin);
      },
      size_t(1) << 16);
}

}  // namespace vks
