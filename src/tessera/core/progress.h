// Progress reporting for long work (mesh loading, simplification, rendering).
//
// Draws a single updating line on stderr when stderr is a terminal and says nothing otherwise,
// so logs and CI output stay clean. Updates are throttled (at most ~10 per second) and
// thread-safe; `advance` may be called from parallel workers.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace tessera {

class Progress {
 public:
  // `total` 0 means unknown (a spinner-style count is shown).
  Progress(std::string label, uint64_t total, bool enabled = stderrIsTerminal());
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(uint64_t n = 1);
  void finish();
  bool enabled() const { return enabled_; }
  uint64_t done() const { return done_.load(std::memory_order_relaxed); }

  static bool stderrIsTerminal();

 private:
  void draw(bool final);

  std::string label_;
  uint64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<uint64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace tessera
