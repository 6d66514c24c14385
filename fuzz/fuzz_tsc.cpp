// libFuzzer harness for the .tsc scene reader (src/tessera/scene/stream.cpp) — seed 002 §7.
// Loads the input as it is (so CRC and header checks are fuzzed), then a copy whose section
// and header CRCs are recomputed, so that mutations reach the section parsers instead of all
// stopping at a CRC mismatch. When a file loads it is saved, loaded and saved again: the two
// saves must be equal bytes (save ∘ load is idempotent), and a file the library wrote must
// always load. A failure of either is a finding like a crash.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/scene/detail/tsc_bytes.h"
#include "tessera/scene/detail/tsc_container.h"
#include "tessera/scene/stream.h"

namespace {
void require(bool ok) {
  if (!ok) __builtin_trap();
}

uint32_t get32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 |
         uint32_t(b[at + 3]) << 24;
}
void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// Recomputes every CRC the table can locate; leaves everything else as the fuzzer made it.
std::vector<uint8_t> fixCrcs(const uint8_t* data, size_t size) {
  using namespace tessera::detail;
  std::vector<uint8_t> b(data, data + size);
  if (size < kTscHeaderSize) return b;
  uint32_t n = get32(b, 12);
  if (n > kMaxSections || kTscHeaderSize + kTscTableEntrySize * n + 4 > size) return b;
  for (uint32_t i = 0; i < n; ++i) {
    size_t e = kTscHeaderSize + kTscTableEntrySize * i;
    uint64_t off = get32(b, e + 4), len = get32(b, e + 8);
    if (off + len <= size) put32(b, e + 12, crc32(std::span<const uint8_t>(b).subspan(off, len)));
  }
  size_t table_end = kTscHeaderSize + kTscTableEntrySize * n;
  put32(b, table_end, crc32(std::span<const uint8_t>(b).first(table_end)));
  return b;
}

void check(std::span<const uint8_t> data) {
  using namespace tessera;
  auto scene = loadScene(data, "fuzz.tsc");
  if (!scene) {
    require(!scene.error().empty());
    return;
  }
  auto bytes1 = saveScene(*scene);
  require(bytes1.hasValue());
  auto again = loadScene(*bytes1, "fuzz-resaved.tsc");
  require(again.hasValue());
  auto bytes2 = saveScene(*again);
  require(bytes2.hasValue() && *bytes1 == *bytes2);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  check(std::span<const uint8_t>(data, size));
  auto fixed = fixCrcs(data, size);
  check(fixed);
  return 0;
}
