// 2D polygons — seed 004 slides 10–12: the crossing (odd-even) test, the winding test, and
// tessellation of non-convex polygons with holes into triangles under a winding rule (GLU's
// tessellator, "CCW is the positive direction").
//
// A polygon is one or more closed contours (the last vertex joins the first); holes are just
// further contours. Coordinates are double and must be finite. Orientation is the mathematical
// one: a contour is counter-clockwise (positive signed area, winding +1 inside) when the y axis
// points up; drawn on an image, whose y points down, such a contour looks clockwise.
//
// Point in polygon. Both tests shoot the half-ray from p towards +x. An edge crosses it when
// exactly one of its endpoints lies strictly above the ray's line (y > p.y) and its crossing
// abscissa (edgeCrossingX) lies strictly right of p. This "half-open" rule settles the seed's
// vertex cases without special code:
//   - the ray passes through a vertex where the boundary goes on across the ray (slide 10's red
//     case): of the two edges at the vertex exactly one has an endpoint above, so the vertex is
//     counted once;
//   - the ray touches a vertex where the boundary turns back (the blue case, a local extremum):
//     both edges lie on the same side, the vertex is counted twice or not at all — either way an
//     even number, the "double intersection" the slide asks for;
//   - horizontal edges never cross (both endpoints on the same side); the edges before and after
//     them are decided as above, so a ray along a horizontal edge counts it once when the
//     boundary passes across and not at all when it turns back.
// Points on the boundary are inside on left and bottom (low-y) edges and outside on right and
// top edges, so two polygons sharing an edge never both contain a point of it. The crossing
// number is the count; the winding number (slide 11) adds +1 for a crossing edge going up (+y)
// and −1 for one going down, so it equals how often the boundary turns around p
// counter-clockwise, and its parity is the crossing number's. Cost: O(n) per point.
//
// Fill rules: even-odd is inside where the crossing number is odd, non-zero where the winding
// number is not 0. The raster module's scanline fill uses edgeCrossingX and the same half-open
// rule at pixel centres, so it fills exactly the pixels these tests call inside.
//
// Tessellation (tessellate): a trapezoidal decomposition by a sweep in y. The events are the
// vertices' y; between two events the active (non-horizontal) edges are ordered by x at the
// slab's bottom (ties by slope). Only edges adjacent in that order can meet first, so checking
// neighbours for an exchange of order by the slab's top finds the lowest crossing, which ends
// the slab early (Bentley–Ottmann without an event queue for crossings). Inside a slab edges
// neither cross nor end, so every gap between two consecutive edges has one winding number,
// accumulated left to right; maximal runs of gaps inside under the rule are trapezoids bounded
// by two edges and two horizontal lines. A trapezoid that continues into the next slab with the
// same two edges is extended rather than cut, and each trapezoid becomes two triangles (one
// when a side has zero width). Self-intersections, holes, overlapping contours and both rules
// need no special case; the triangles are counter-clockwise and never overlap, and their union
// is the filled region. Cost: O((n + k) · a log a) for n edges, k crossings and at most a edges
// crossing one horizontal line; O(n log n) for an ordinary polygon, O(n² log n) at worst for a
// simple one, and k ≤ n²/2. The output has O(n + k) triangles (up to about twice as many as
// ear clipping would give; each is a piece of a trapezoid between sweep events).
//
// Numerics: decisions are in double. At the bottom of a slab that begins at a crossing the two
// edges' x are equal up to rounding, so their order there is not trusted: neighbours that are
// out of order at the slab's top and whose crossing lies within 10⁻¹² of the slab's height
// above its bottom are swapped first (a bubble pass that removes inversions of the order at
// the top, so it ends). The area this can misplace is that fraction of a slab; triangles whose
// computed area is not positive are dropped. Every slab ends strictly above where it began,
// and between two vertex events at most a(a − 1)/2 + a crossing stops are made (the most
// that straight edges allow), so the sweep ends on any finite input.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"

namespace tessera {

using Contour2d = std::vector<Vec2d>;

enum class FillRule : uint8_t { kEvenOdd, kNonZero };
enum class Orientation : int8_t { kClockwise = -1, kDegenerate = 0, kCounterClockwise = 1 };

// Shoelace area: positive for counter-clockwise contours (y up); several contours add up.
double signedArea(std::span<const Vec2d> contour);
double signedArea(std::span<const Contour2d> contours);
// Sign of the signed area (kDegenerate when it is 0, e.g. fewer than 3 vertices or collinear).
Orientation orientation(std::span<const Vec2d> contour);

// Where the edge lo–hi (lo.y < hi.y) meets the line at height y:
// lo.x + (y − lo.y)·(hi.x − lo.x)/(hi.y − lo.y), evaluated in exactly this order. The point tests
// and the scanline fill both use it, so they agree to the bit.
inline double edgeCrossingX(Vec2d lo, Vec2d hi, double y) {
  return lo.x + (y - lo.y) * (hi.x - lo.x) / (hi.y - lo.y);
}

// The half-ray from p towards +x against the contour(s): how many edges it crosses and the
// winding number (+1 per upward crossing, −1 per downward), by the half-open rule above.
struct RayCrossings {
  int64_t crossings = 0;
  int64_t winding = 0;
};
RayCrossings rayCrossings(std::span<const Vec2d> contour, Vec2d p);
RayCrossings rayCrossings(std::span<const Contour2d> contours, Vec2d p);

// Crossing test (slide 10) and winding test (slide 11).
inline int64_t crossingNumber(std::span<const Contour2d> contours, Vec2d p) {
  return rayCrossings(contours, p).crossings;
}
inline int64_t windingNumber(std::span<const Contour2d> contours, Vec2d p) {
  return rayCrossings(contours, p).winding;
}
inline bool insideByRule(const RayCrossings& c, FillRule rule) {
  return rule == FillRule::kEvenOdd ? (c.crossings & 1) != 0 : c.winding != 0;
}
inline bool pointInPolygon(std::span<const Contour2d> contours, Vec2d p, FillRule rule) {
  return insideByRule(rayCrossings(contours, p), rule);
}

// Counter-clockwise triangle (positive signed area).
struct Triangle2d {
  Vec2d a, b, c;
};

struct TessellateOptions {
  // Stop with an error after this many edge visits of the sweep (about (n + k)·a); 0: no limit.
  // For inputs from outside, whose crossings may number n²/2.
  uint64_t max_work = 0;
};

struct TessellateStats {
  uint64_t edges = 0;       // non-horizontal edges
  uint64_t slabs = 0;       // sweep steps
  uint64_t crossings = 0;   // slabs ended by a crossing of two edges
  uint64_t trapezoids = 0;  // after joining the slabs' pieces
  uint64_t work = 0;        // edge visits
};

// Appends the triangles of the region filled under `rule` to `out`. Fails only when
// options.max_work is exceeded (out then holds what was made so far). Coordinates must be
// finite.
Status tessellate(std::span<const Contour2d> contours, FillRule rule, std::vector<Triangle2d>& out,
                  const TessellateOptions& options = {}, TessellateStats* stats = nullptr);
// Convenience: no work limit.
std::vector<Triangle2d> tessellate(std::span<const Contour2d> contours, FillRule rule);

}  // namespace tessera
