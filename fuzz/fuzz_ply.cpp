// libFuzzer harness for the PLY reader (src/tessera/mesh/io/ply.cpp). A file that reads must
// write as binary (both byte orders) and ascii and read back with the same topology and, for
// binary, the same position bits.
#include <cstdint>
#include <cstring>
#include <span>

#include "document_invariants.h"
#include "tessera/mesh/io/mesh_io.h"

namespace {
bool samePositions(const tessera::PolygonMesh& a, const tessera::PolygonMesh& b, bool text) {
  if (a.positions.size() != b.positions.size()) return false;
  for (size_t i = 0; i < a.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      float x = a.positions[i][k], y = b.positions[i][k];
      if (text && x != x && y != y) continue;  // NaN payloads are not kept by text
      if (std::memcmp(&x, &y, 4) != 0) return false;
    }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera::io;
  auto doc = readPly(std::span<const uint8_t>(data, size), "fuzz.ply");
  if (!doc) return 0;
  tessera::fuzz::checkDocument(*doc);
  for (Format f :
       {Format::kPlyBinaryLittleEndian, Format::kPlyBinaryBigEndian, Format::kPlyAscii}) {
    auto bytes = writePly(doc->mesh, f);
    if (!bytes) __builtin_trap();
    auto back = readPly(*bytes, "fuzz-rt.ply");
    if (!back) __builtin_trap();
    if (back->mesh.offsets != doc->mesh.offsets || back->mesh.indices != doc->mesh.indices)
      __builtin_trap();
    if (!samePositions(doc->mesh, back->mesh, f == Format::kPlyAscii)) __builtin_trap();
  }
  return 0;
}
