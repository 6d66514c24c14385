// libFuzzer harness for the VRML 2.0 reader (src/tessera/mesh/io/vrml.cpp). Input without the
// "#VRML V2.0" header is read a second time with the header prepended, so that mutations that
// break the first line still reach the parser.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "document_invariants.h"
#include "tessera/mesh/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  auto doc = io::readVrml(std::span<const uint8_t>(data, size), "fuzz.wrl");
  if (doc) fuzz::checkDocument(*doc);
  static const char kHeader[] = "#VRML V2.0 utf8\n";
  if (size < 10 || std::memcmp(data, kHeader, 10) != 0) {
    std::vector<uint8_t> with(kHeader, kHeader + sizeof(kHeader) - 1);
    with.insert(with.end(), data, data + size);
    auto doc2 = io::readVrml(with, "fuzz.wrl");
    if (doc2) fuzz::checkDocument(*doc2);
  }
  return 0;
}
