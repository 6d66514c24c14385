#include "tessera/core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <optional>

namespace tessera {

void parallelFor(size_t count, size_t grain, const std::function<void(size_t, size_t)>& body) {
  if (count == 0) return;
  grain = std::max<size_t>(grain, 1);
  size_t chunks = chunkCount(count, grain);
  if (chunks == 1) {
    body(0, count);
    return;
  }
  // Iterate over chunk indices with a simple partitioner of grain 1, so every call of body sees
  // exactly one fixed chunk whatever the scheduler does.
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<size_t>& r) {
        for (size_t c = r.begin(); c != r.end(); ++c)
          body(c * grain, std::min(count, (c + 1) * grain));
      },
      tbb::simple_partitioner());
}

struct ThreadLimit::Impl {
  std::optional<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0)
    impl_->control.emplace(tbb::global_control::max_allowed_parallelism,
                           static_cast<size_t>(threads));
}
ThreadLimit::~ThreadLimit() = default;

int hardwareThreads() {
  return tbb::info::default_concurrency();
}

}  // namespace tessera
