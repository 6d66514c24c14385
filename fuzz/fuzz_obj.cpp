// libFuzzer harness for the OBJ reader (src/tessera/mesh/io/obj.cpp). mtllib lines cannot
// reach the disk: readObj from memory has no resource loader. Every document read must pass
// the structural checks of document_invariants.h.
#include <cstddef>
#include <cstdint>
#include <span>

#include "document_invariants.h"
#include "tessera/mesh/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  std::span<const uint8_t> bytes(data, size);
  io::ReadOptions options;
  options.strict = size > 0 && (data[0] & 1);
  auto doc = io::readObj(bytes, "fuzz.obj", options);
  if (doc) fuzz::checkDocument(*doc);
  return 0;
}
