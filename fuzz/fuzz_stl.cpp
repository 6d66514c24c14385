// libFuzzer harness for the STL reader (src/tessera/mesh/io/stl.cpp), through the sniffing
// dispatcher too. A triangle file that reads must write (binary and ascii) and read back with the
// same corners, bit-exact for binary.
#include <cstdint>
#include <cstring>
#include <span>

#include "document_invariants.h"
#include "tessera/mesh/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera::io;
  const std::span<const uint8_t> in(data, size);
  auto sniffed = readMeshFromMemory(in, "fuzz.stl", Format::kStlBinary);
  if (sniffed) tessera::fuzz::checkDocument(*sniffed);
  auto doc = readStl(in, "fuzz.stl");
  if (!doc) return 0;
  tessera::fuzz::checkDocument(*doc);
  const tessera::PolygonMesh& a = doc->mesh;
  for (bool ascii : {false, true}) {
    auto bytes = writeStl(a, ascii);
    if (!bytes) __builtin_trap();
    auto back = readStl(*bytes, "fuzz-rt.stl");
    if (!back) __builtin_trap();
    if (!a.isTriangleMesh()) {
      if (back->mesh.faceCount() != a.triangleCount()) __builtin_trap();
      continue;
    }
    const tessera::PolygonMesh& b = back->mesh;
    if (a.offsets != b.offsets || a.indices != b.indices) __builtin_trap();
    for (size_t i = 0; i < a.positions.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        float x = a.positions[i][k], y = b.positions[i][k];
        if (ascii && x != x && y != y) continue;  // NaN payloads are not kept by text
        if (std::memcmp(&x, &y, 4) != 0) __builtin_trap();
      }
  }
  return 0;
}
