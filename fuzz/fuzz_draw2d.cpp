// libFuzzer harness for the JSON input of `tessera draw2d` (src/tessera/raster/draw2d_json.cpp,
// seed 004 slides 1–12). Limits are small (4096 vertices, 256 shapes, 2^22 operations) so each
// input runs fast. A document that fails names the file; one that parses has a path per shape
// and is drawn into a small image twice, which must give the same pixels (or fail the work
// limit with a message naming a shape).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tessera/core/image.h"
#include "tessera/raster/draw2d_json.h"

namespace {
void require(bool ok) {
  if (!ok) __builtin_trap();
}

bool startsWith(const std::string& s, std::string_view prefix) {
  return s.size() >= prefix.size() && std::string_view(s).substr(0, prefix.size()) == prefix;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  Draw2dLimits limits;
  limits.max_vertices = 1 << 12;
  limits.max_shapes = 256;
  limits.max_work = 1 << 22;
  auto drawing = parseDrawing2d(std::string_view(reinterpret_cast<const char*>(data), size),
                                "fuzz.json", limits);
  if (!drawing) {
    require(startsWith(drawing.error(), "fuzz.json: "));
    return 0;
  }
  require(drawing->paths.size() == drawing->shapes.size());
  Image first;
  for (int run = 0; run < 2; ++run) {
    Image image(48, 32, 4);
    const uint8_t white[4] = {255, 255, 255, 255};
    image.fill(white);
    Status s = renderDrawing2d(image, *drawing, "fuzz.json", limits);
    require(s.isOk() || startsWith(s.message(), "fuzz.json: /"));
    if (run == 0)
      first = std::move(image);
    else
      require(image == first);
  }
  return 0;
}
