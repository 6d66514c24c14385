#include "tessera/core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace tessera {

bool Progress::stderrIsTerminal() {
  return isatty(STDERR_FILENO) == 1;
}

Progress::Progress(std::string label, uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled) {}

Progress::~Progress() {
  finish();
}

void Progress::advance(uint64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(false);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(true);
}

void Progress::draw(bool final) {
  uint64_t d = done_.load(std::memory_order_relaxed);
  if (total_ > 0)
    std::fprintf(stderr, "\r%s: %3d%% (%llu/%llu)", label_.c_str(),
                 int(d > total_ ? 100 : d * 100 / total_), (unsigned long long)d,
                 (unsigned long long)total_);
  else
    std::fprintf(stderr, "\r%s: %llu", label_.c_str(), (unsigned long long)d);
  if (final) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace tessera
