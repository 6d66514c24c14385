// libFuzzer harness for the OFF reader (src/tessera/mesh/io/off.cpp). A file that reads must
// write and read back with the same topology and the same position bits.
#include <cstdint>
#include <cstring>
#include <span>

#include "document_invariants.h"
#include "tessera/mesh/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera::io;
  auto doc = readOff(std::span<const uint8_t>(data, size), "fuzz.off");
  if (!doc) return 0;
  tessera::fuzz::checkDocument(*doc);
  auto bytes = writeOff(doc->mesh);
  if (!bytes) __builtin_trap();  // a mesh the reader made must be writable
  auto back = readOff(*bytes, "fuzz-rt.off");
  if (!back) __builtin_trap();
  const tessera::PolygonMesh& a = doc->mesh;
  const tessera::PolygonMesh& b = back->mesh;
  if (a.offsets != b.offsets || a.indices != b.indices) __builtin_trap();
  if (a.positions.size() != b.positions.size() ||
      (!a.positions.empty() &&
       std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * 12) != 0)) {
    // NaN payloads are not kept by text; anything else must be bit-exact.
    for (size_t i = 0; i < a.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        float x = a.positions[i][k], y = b.positions[i][k];
        if (!(x != x && y != y) && std::memcmp(&x, &y, 4) != 0) __builtin_trap();
      }
  }
  return 0;
}
