// 2D scan conversion into an Image — seed 004 slides 1–12: lines by the line equation (slide 2),
// DDA (3), Bresenham (4–6), antialiased lines by area averaging (7–8) and Xiaolin Wu's method;
// polygons by flood fill (9) and by scanline fill with the crossing and winding rules (10–12).
//
// Coordinates. Lines join pixel locations (slide 1): pixel (x, y) is centred on the point
// (x, y), so the integer algorithms take Vec2i and the antialiased ones take Vec2d in the same
// frame. Polygon vertices are continuous image coordinates in which pixel (x, y) covers
// [x, x + 1) × [y, y + 1) and is filled when its centre (x + ½, y + ½) is inside: a polygon
// with integer corners covers exactly the pixels inside it. y points down (image rows).
//
// Lines, all from a to b including both endpoints (the slides' loops stop one short) and all
// 8-connected with one pixel per step of the major axis (the one of larger |Δ|), except the
// seed's literal line-equation form:
//   - line equation: minor = round(m·major + b) per major step, m and b as on slide 2. Its
//     kAlwaysX form steps x whatever the slope, as the slide does, and so leaves gaps when
//     |m| > 1 (the slide's "what's the problem?"); kMajor swaps x and y as slide 3 says.
//   - DDA: the same rounding with the minor coordinate accumulated by adding Δminor/Δmajor per
//     step, so long lines drift by the accumulated rounding (a drawing clipped to the image
//     restarts the sum where it enters).
//   - Bresenham, integer only: minor(major) = round(ideal), ties rounded towards +∞ on the minor
//     axis, in every octant and in both directions (a–b and b–a give the same pixels). The
//     decision variable is slide 6's d = F(midpoint) = 2Δminor(i + 1) − Δmajor(2k + 1) after i
//     steps and k minor steps; a minor step is taken when d ≥ 0, or d ≥ 1 when the minor
//     coordinate decreases, which keeps ties on the +∞ side. Clipped drawing starts where the
//     line enters the image with d computed in closed form, so the drawn pixels are exactly the
//     unclipped line's. |coordinates| ≤ kMaxLineCoordinate keeps 2Δ² within int64.
//   - area averaging (slide 8): the ideal line is a rectangle of width 1 around the segment (no
//     end caps); each pixel's coverage is the area of its unit square inside the rectangle,
//     found by clipping the rectangle to the square. The coverages sum to the segment's length.
//   - Wu: per column c of the major axis, the ideal line's height y at c is split between the
//     two pixels floor(y) and floor(y) + 1 in proportion to closeness, scaled by the part of the
//     column's [c − ½, c + ½) the segment spans. The coverages of a column sum to that part, so
//     the total is the major extent |Δmajor| (= length · cos θ: Wu's known dimming of diagonals).
// Drawing clips to the image; cost O(min(length, image side)) per line.
//
// Polygons:
//   - scanline fill with an edge table (edges bucketed by first scanline) and an active edge
//     table; per scanline the active edges' crossings at the pixel-centre height are sorted and
//     walked with the even-odd or the non-zero rule. The crossings are computed as the point
//     tests of geometry/polygon2d.h compute them (edgeCrossingX, the half-open rule), so a pixel
//     is filled exactly when pointInPolygon(its centre) is true. Any number of contours,
//     self-intersecting or not. Cost O(n + Σ_rows a log a), a = edges active on a row.
//   - flood fill (slide 9) without recursion: a span fill with an explicit stack. Each popped
//     seed is extended left and right to a run, which is painted; the rows above and below are
//     scanned under the run (one pixel wider each side for 8-connectivity) and one seed pushed
//     per run found there. O(pixels filled + their neighbours) time; the stack holds at most
//     one entry per run waiting. floodFill replaces the connected region of the seed's colour;
//     boundaryFill is the slide's version, which paints everything connected to the seed up to
//     pixels of a boundary colour.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/polygon2d.h"

namespace tessera {

struct Color8 {
  uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Color8&, const Color8&) = default;
};

// A pixel with the fraction of it an antialiased line covers, in (0, 1].
struct CoveragePixel {
  int32_t x, y;
  double coverage;
};

// Pixels x0 ≤ x < x1 of row y.
struct PixelSpan {
  int32_t y, x0, x1;
  friend bool operator==(const PixelSpan&, const PixelSpan&) = default;
};

enum class LineAlgorithm : uint8_t { kEquation, kDda, kBresenham, kArea, kWu };
enum class LineEquationAxis : uint8_t { kMajor, kAlwaysX };
enum class Connectivity : uint8_t { k4 = 4, k8 = 8 };

// Largest |coordinate| of a line endpoint (Bresenham's products stay within int64).
inline constexpr int32_t kMaxLineCoordinate = 1 << 29;

// Pixel lists, unclipped, in order from a to b (area and Wu: by increasing major coordinate).
std::vector<Vec2i> lineEquationPixels(Vec2i a, Vec2i b,
                                      LineEquationAxis axis = LineEquationAxis::kMajor);
std::vector<Vec2i> ddaPixels(Vec2i a, Vec2i b);
std::vector<Vec2i> bresenhamPixels(Vec2i a, Vec2i b);
std::vector<CoveragePixel> areaLinePixels(Vec2d a, Vec2d b);
std::vector<CoveragePixel> wuLinePixels(Vec2d a, Vec2d b);
// Filled spans of the polygon on a width × height image, row by row, left to right.
std::vector<PixelSpan> polygonSpans(std::span<const Contour2d> contours, FillRule rule, int width,
                                    int height);

// Drawing into an RGBA image (channels == 4), clipped to it. Antialiased pixels are blended
// over the image with alpha = coverage · color.a / 255; the others are written.
void drawLineEquation(Image& image, Vec2i a, Vec2i b, Color8 color,
                      LineEquationAxis axis = LineEquationAxis::kMajor);
void drawDda(Image& image, Vec2i a, Vec2i b, Color8 color);
void drawBresenham(Image& image, Vec2i a, Vec2i b, Color8 color);
void drawAreaLine(Image& image, Vec2d a, Vec2d b, Color8 color);
void drawWuLine(Image& image, Vec2d a, Vec2d b, Color8 color);
// Any algorithm; the integer ones round the endpoints to the nearest pixel.
void drawLine(Image& image, Vec2d a, Vec2d b, LineAlgorithm algorithm, Color8 color);
void fillPolygon(Image& image, std::span<const Contour2d> contours, FillRule rule, Color8 color);
// Return the number of pixels painted; a seed outside the image paints nothing.
size_t floodFill(Image& image, Vec2i seed, Color8 color, Connectivity connectivity);
size_t boundaryFill(Image& image, Vec2i seed, Color8 color, Color8 boundary,
                    Connectivity connectivity);

}  // namespace tessera
