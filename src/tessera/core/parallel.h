// One small parallel-for over index ranges (DESIGN.md "Speed"), oneTBB underneath.
//
// Work is split into fixed-size chunks that do not depend on the thread count, so a caller that
// writes each chunk's result to its own slot and reduces the slots in index order gets the same
// answer on 1 or 64 threads (DESIGN.md "Determinism").
#pragma once

#include <cstddef>
#include <functional>
#include <memory>

namespace tessera {

// Calls body(begin, end) over [0, count) in chunks of `grain` (the last may be shorter).
void parallelFor(size_t count, size_t grain, const std::function<void(size_t, size_t)>& body);

// Number of chunks parallelFor makes for (count, grain): for per-chunk result slots.
constexpr size_t chunkCount(size_t count, size_t grain) {
  return grain == 0 ? 0 : (count + grain - 1) / grain;
}

// Limits the threads parallelFor uses while the object lives (the CLI's --threads N).
// 0 means all hardware threads.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

int hardwareThreads();

}  // namespace tessera
