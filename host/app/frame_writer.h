// A sequence's files written on other threads while the next frame renders:
// each frame's encoding and writing is one job; at most `in_flight` run at
// once (the images they hold are full frames), and a frame's bytes for
// standard output come back in frame order, so that a stream stays ordered.
#pragma once
#include <deque>
#include <functional>
#include <future>
#include <vector>

namespace vks {

class FrameWriter {
 public:
  // A job writes its files and returns the bytes for standard output (or none).
  using Job = std::function<std::vector<unsigned char>()>;
  explicit FrameWriter(size_t in_flight);
  ~FrameWriter();  // waits for the jobs still running (their errors are dropped: finish() reports them)
  // Starts `job`, after the oldest job finished if `in_flight` are running.
  void add(Job job);
  // Waits for every job; rethrows the first error.
  void finish();

 private:
  void finish_oldest();
  size_t in_flight_;
  std::deque<std::future<std::vector<unsigned char>>> running_;
};

}  // namespace vks
