// libFuzzer harness for JSON scene descriptions (src/tessera/scene/json_scene.cpp). File access
// is disabled (mesh and texture paths are refused), generators are capped at a few thousand
// vertices. A scene that loads must stream: save → load → save gives the same bytes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "tessera/scene/json_scene.h"
#include "tessera/scene/stream.h"

namespace {
void require(bool ok) {
  if (!ok) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  JsonSceneOptions options;
  options.allow_files = false;
  options.max_generated_vertices = 1 << 12;
  auto scene = loadJsonScene(std::string_view(reinterpret_cast<const char*>(data), size),
                             "fuzz.json", options);
  if (!scene) {
    require(!scene.error().empty());
    return 0;
  }
  scene->update(0.5);
  auto bytes = saveScene(*scene);
  require(bytes.hasValue());
  auto loaded = loadScene(*bytes, "fuzz.tsc");
  require(loaded.hasValue());
  auto again = saveScene(*loaded);
  require(again.hasValue() && *again == *bytes);
  return 0;
}
