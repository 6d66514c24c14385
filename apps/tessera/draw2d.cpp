// tessera draw2d INPUT.json -o OUT.png — draws a JSON list of 2D shapes (lines by the line
// equation, DDA, Bresenham, Wu or area averaging; polygons by scanline fill under the even-odd
// or non-zero rule; flood fills; tessellated polygons) with the scan conversion of seed 004
// slides 1–12. Schema in src/tessera/raster/draw2d_json.h.
//
// The image size and background come from --size and --background, else from the document's
// "size" and "background", else 256x256 on white. Exit 1 when the document is bad (the message
// names the file and the JSON pointer) or the PNG cannot be written; exit 2 for bad flags.
#include <fmt/format.h>

#include <cstdio>
#include <string>

#include "command.h"
#include "tessera/core/image.h"
#include "tessera/raster/draw2d_json.h"

namespace tessera::cli {
namespace {

struct Draw2dOptions {
  std::string input;
  std::string output;
  std::string size;
  std::string background;
};

// "r,g,b" or "r,g,b,a", each 0..255.
Color8 parseColor(const std::string& s) {
  int c[4] = {0, 0, 0, 255};
  char rest = 0;
  if (s.size() > 15)
    throw UsageError{fmt::format("--background wants r,g,b with 0..255 each, not '{}'", s)};
  const int n = std::sscanf(s.c_str(), "%d,%d,%d,%d%c", &c[0], &c[1], &c[2], &c[3], &rest);
  bool ok = n == 3 || n == 4;
  for (int v : c) ok = ok && v >= 0 && v <= 255;
  // sscanf accepts "1, 2,3" and "1,2,3," (n == 3): insist on digits and commas only.
  ok = ok && s.find_first_not_of("0123456789,") == std::string::npos && s.back() != ',';
  if (!ok) throw UsageError{fmt::format("--background wants r,g,b with 0..255 each, not '{}'", s)};
  return {uint8_t(c[0]), uint8_t(c[1]), uint8_t(c[2]), uint8_t(c[3])};
}

int run(const Draw2dOptions& o) {
  const Draw2dLimits limits;
  // Flags first: a bad flag is a usage error whatever the file holds.
  std::optional<Vec2i> size;
  std::optional<Color8> background;
  if (!o.size.empty()) {
    const auto [w, h] = parseImageSize(o.size, limits.max_side);
    size = {w, h};
  }
  if (!o.background.empty()) background = parseColor(o.background);

  auto drawing = readDrawing2d(o.input, limits);
  if (!drawing) {
    fmt::print(stderr, "tessera draw2d: {}\n", drawing.error());
    return kExitBadInput;
  }
  const Vec2i wh = size ? *size : drawing->size.value_or(Vec2i{256, 256});
  const Color8 bg = background ? *background : drawing->background.value_or(Color8{255, 255, 255});
  Image image(wh.x, wh.y, 4);
  const uint8_t fill[4] = {bg.r, bg.g, bg.b, bg.a};
  image.fill(fill);
  if (Status s = renderDrawing2d(image, *drawing, o.input, limits); !s) {
    fmt::print(stderr, "tessera draw2d: {}\n", s.message());
    return kExitBadInput;
  }
  if (Status s = writePng(o.output, image); !s) {
    fmt::print(stderr, "tessera draw2d: {}\n", s.message());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

Action addDraw2d(CLI::App& app) {
  auto o = std::make_shared<Draw2dOptions>();
  CLI::App* sub = app.add_subcommand(
      "draw2d", "Draw 2D lines, filled and tessellated polygons and flood fills from JSON");
  sub->add_option("input", o->input, "Shapes (.json; see src/tessera/raster/draw2d_json.h)")
      ->required();
  sub->add_option("-o,--output", o->output, "Output image (.png)")->required();
  sub->add_option("--size", o->size, "Image size WxH (default: the document's, else 256x256)");
  sub->add_option("--background", o->background,
                  "Background r,g,b[,a] in 0..255 (default: the document's, else white)");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
