// libFuzzer harness for the glTF reader (src/tessera/mesh/io/gltf.cpp) and flattenDocument.
// The input is read as it is (JSON, or GLB when it starts with "glTF"), and also wrapped in a
// GLB container: the first byte chooses where the rest splits into the JSON chunk and the BIN
// chunk, so the binary path sees well-formed containers with fuzzed contents. External URIs are
// refused (no resource loader): the fuzzer never touches the filesystem.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "document_invariants.h"
#include "tessera/mesh/io/mesh_io.h"

namespace {

void check(const tessera::Expected<tessera::io::MeshDocument>& doc) {
  using namespace tessera;
  if (!doc) return;
  fuzz::checkDocument(*doc);
  // Flatten only when the instanced size stays small (instancing is quadratic by design).
  uint64_t instanced = 0;
  for (const auto& n : doc->nodes)
    for (int32_t p : n.parts) instanced += doc->parts[size_t(p)].face_count;
  if (instanced > (1u << 20)) return;
  auto flat = io::flattenDocument(*doc);
  if (flat) {
    fuzz::checkDocument(*flat);
    fuzz::require(flat->nodes.empty());
  }
}

void put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  check(io::readGltf(std::span<const uint8_t>(data, size), "fuzz.gltf"));
  if (size < 1 || (size >= 4 && std::memcmp(data, "glTF", 4) == 0)) return 0;

  const uint8_t* rest = data + 1;
  const size_t n = size - 1;
  const size_t json_size = data[0] == 255 ? n : n * data[0] / 255;
  std::vector<uint8_t> json(rest, rest + json_size), bin(rest + json_size, rest + n);
  while (json.size() % 4) json.push_back(' ');
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> glb;
  const size_t total = 20 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
  glb.reserve(total);
  put32(glb, 0x46546C67);  // "glTF"
  put32(glb, 2);
  put32(glb, uint32_t(total));
  put32(glb, uint32_t(json.size()));
  put32(glb, 0x4E4F534A);  // "JSON"
  glb.insert(glb.end(), json.begin(), json.end());
  if (!bin.empty()) {
    put32(glb, uint32_t(bin.size()));
    put32(glb, 0x004E4942);  // "BIN\0"
    glb.insert(glb.end(), bin.begin(), bin.end());
  }
  check(io::readGltf(glb, "fuzz.glb"));
  return 0;
}
