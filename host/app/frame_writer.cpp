#include "app/frame_writer.h"

#include <cstdio>
#include <stdexcept>

namespace vks {

FrameWriter::FrameWriter(size_t in_flight) : in_flight_(in_flight < 1 ? 1 : in_flight) {}

FrameWriter::~FrameWriter() {
  for (auto& f : running_)
    if (f.valid()) f.wait();
}

void FrameWriter::add(Job job) {
  while (running_.size() >= in_flight_) finish_oldest();
  running_.push_back(std::async(std::launch::async, std::move(job)));
}

void FrameWriter::finish() {
  while (!running_.empty()) finish_oldest();
}

void FrameWriter::finish_oldest() {
  std::future<std::vector<unsigned char>> oldest = std::move(running_.front());
  running_.pop_front();
  const std::vector<unsigned char> bytes = oldest.get();  // rethrows the job's error
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0)
    throw std::runtime_error("-o -: cannot write to standard output");
}

}  // namespace vks
