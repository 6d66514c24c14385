// The input of `tessera draw2d`: a JSON list of 2D shapes drawn with the scan conversion of
// seed 004 slides 1–12 (raster/draw2d.h) and the tessellation of slide 12
// (geometry/polygon2d.h).
//
// The document is either an array of shapes or an object
//   {"size": [w, h], "background": [r, g, b(, a)], "shapes": [ ... ]}
// (size and background optional; the command line's --size and --background win). Shapes, each
// an object with exactly one of the keys line / polygon / fill / tessellate:
//   {"line": [x0, y0, x1, y1], "algorithm": "bresenham"|"dda"|"equation"|"wu"|"area",
//    "color": [r, g, b(, a)]}
//       endpoints are pixel positions (pixel (x, y) is centred on (x, y)); integers for the
//       integer algorithms (bresenham, the default; dda; equation), any number for wu and area;
//   {"polygon": [[x, y], ...] or [[[x, y], ...], ...], "rule": "evenodd"|"nonzero", "color": c}
//       one contour or a list of contours, in image coordinates (pixel (x, y) covers
//       [x, x + 1) × [y, y + 1)); at least 3 points a contour; rule default evenodd (GLU's);
//   {"fill": [x, y], "color": c, "connectivity": 4|8, "boundary": c}
//       flood fill from pixel (x, y) (integers) of the region of its colour, or with
//       "boundary", the slide's fill up to pixels of that colour; connectivity default 4;
//   {"tessellate": contours, "rule": r, "color": c, "edges": true|false, "edge_color": c}
//       the triangles of the polygon under the rule, filled, and with "edges" their outlines
//       drawn by Bresenham (edge_color default black).
// Colours are 0..255 integers, alpha default 255; shape colour default black. Coordinates are
// finite with |v| ≤ 2^29 (kMaxLineCoordinate).
//
// Errors name the file, the JSON pointer of the offending value and what was expected
// ("shapes.json: /2/line/3: expected an integer in -536870912..536870912, got 1.5"). Limits
// keep bad input from exhausting the machine: image sides ≤ 16384, ≤ 10⁶ vertices and 10⁵
// shapes a document, files ≤ 256 MiB, and a work budget in units of about a nanosecond (5·10⁹
// by default) that each shape's bound must fit in before it is drawn; a flood fill (at most
// one image's worth) is charged after it, a tessellation is stopped when it would overrun.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/geometry/polygon2d.h"
#include "tessera/raster/draw2d.h"

namespace tessera {

struct LineShape2d {
  Vec2d a, b;
  LineAlgorithm algorithm = LineAlgorithm::kBresenham;
  Color8 color;
};
struct PolygonShape2d {
  std::vector<Contour2d> contours;
  FillRule rule = FillRule::kEvenOdd;
  Color8 color;
};
struct FillShape2d {
  Vec2i seed;
  Connectivity connectivity = Connectivity::k4;
  std::optional<Color8> boundary;
  Color8 color;
};
struct TessellateShape2d {
  std::vector<Contour2d> contours;
  FillRule rule = FillRule::kEvenOdd;
  Color8 color;
  bool edges = false;
  Color8 edge_color;
};
using Shape2d = std::variant<LineShape2d, PolygonShape2d, FillShape2d, TessellateShape2d>;

struct Drawing2d {
  std::vector<Shape2d> shapes;
  std::vector<std::string> paths;  // JSON pointer of each shape, for messages
  std::optional<Vec2i> size;
  std::optional<Color8> background;
};

struct Draw2dLimits {
  int32_t max_side = 16384;
  uint64_t max_vertices = 1'000'000;
  uint64_t max_shapes = 100'000;
  uint64_t max_work = 5'000'000'000;  // work units of about a nanosecond
  uint64_t max_file_bytes = uint64_t(1) << 28;
};

// Parses a document; `name` (the file) starts every message.
Expected<Drawing2d> parseDrawing2d(std::string_view text, const std::string& name,
                                   const Draw2dLimits& limits = {});
Expected<Drawing2d> readDrawing2d(const std::string& path, const Draw2dLimits& limits = {});

// Draws the shapes in order into an RGBA image. Fails (naming the file and the shape's path)
// when the drawing would exceed limits.max_work; the image then holds the shapes before it.
Status renderDrawing2d(Image& image, const Drawing2d& drawing, const std::string& name,
                       const Draw2dLimits& limits = {});

}  // namespace tessera
