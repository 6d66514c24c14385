// Two image-order hidden-surface methods over an HsrScene — seed 004 slide 27 (the scanline
// algorithm: "scan conversion without z-buffering", spans sorted within a scanline, visibility
// changing only at span ends and intersections, each pixel touched once) and slides 38–41
// (Warnock's area subdivision: the four cases of a polygon against an area, what to paint in
// each, and the alternative of splitting at vertices), placed in the analysis of slides 42–47
// (both image space and image order; scanline sorts last in x and first in y, Warnock sorts last).
//
// Both decide coverage by the rasterizer's rule (hsrCovers: exact fixed-point edge functions at
// the pixel centre, top-left rule) and depth by hsrDepthAt at the pixel centre, with the
// z-buffer's tie rule (the earlier triangle wins an exact tie), so where they evaluate a pixel
// they give the z-buffer's answer. They differ from it only where they do not evaluate:
//
// Scanline. The edge table buckets the triangles by the first row of their pixel box; the
// active polygon table gains them there and drops them after their last row. A row's spans are
// the exact covered x-ranges of the active triangles (from their edge functions), sorted by
// start. Between two events the set of spans over the pixel is constant and the visible polygon
// is kept without looking at depth; events are span starts, span ends and the predicted depth
// crossings of the visible polygon with the others over it. z′ is affine over the screen for
// each triangle (z′ = z_ndc, linear after the perspective divide), so along a row the
// difference of two planes is linear and its zero x* is found in closed form (in double). A
// crossing falls between pixel centres: the z-buffer sees the new order at the first centre
// past it, and so does this walk, which re-evaluates depth at the centres from ⌊x*⌋ − 1 on
// until the order has changed (a margin for hsrDepthAt's float rounding). A pixel can still
// differ from the z-buffer where that rounding disagrees with the exact order away from x* —
// two nearly coincident planes whose float depths flip back and forth (z-fighting), which span
// coherence smooths into one switch.
// Transparent triangles are not part of visibility (`visible` is the nearest opaque triangle);
// on pixels they cover they are composited per pixel, back to front, over the opaque winner
// (the z-buffer blends them in draw order instead: the two agree where they do not overlap each
// other), and each covered pixel is still written once.
//
// Warnock. An area is an inclusive pixel rectangle; a triangle is classified against the pixel
// centres in it, exactly: surrounding when all three edge functions are ≥ 0 at the four corner
// centres (each is linear, so then at every centre inside), disjoint when its pixel box misses
// the area or one edge function is < 0 at all four corners, else contained (its pixel box lies
// in the area) or intersecting. (A triangle with no covered centre in the area may still be
// classed intersecting; that only costs a subdivision.) The cases, in the seed's order: only
// disjoint → background; one non-disjoint, not surrounding → background, then that triangle
// scan-converted clipped to the area; a single surrounding → fill; a surrounding one nearer than
// every other over the whole area → fill. "Nearer over the whole area" compares the planes at
// the four corner centres (the difference of two affine functions is ≥ its minimum at a
// corner) with a margin of a few float ulps, so it holds at every centre for the float
// hsrDepthAt the z-buffer uses too; else the area is split, and a 1 × 1 area is resolved by
// depth at its centre. kQuadrants splits at the midpoint; kVertices at the vertex of a triangle
// in the middle half of the area closest to its centre (the slide's "split at vertices instead
// of predetermined spots"), at the midpoint when there is none. At pixel resolution the splits
// are dominated by the edges between surfaces, which need 1-pixel areas along their length
// either way: vertex splits save only where area borders can come to lie on polygon edges
// (screen-aligned sides), and on meshes of small triangles they split a little more often.
// Transparent triangles are not Warnock's (slide 47: it does not handle them): they are blended
// afterwards, in draw order, where they are nearer than the visible surface, as hsrZBuffer does.
//
// Stats: draw_ms (all of it is per view), memory_bytes (peak working arrays), pixels_written
// (frame-buffer writes: covered pixels for scanline; for Warnock one per covered opaque pixel
// plus the transparent blends), splits (areas subdivided, Warnock).
#pragma once

#include "tessera/raster/hsr.h"

namespace tessera {

// Scanline with an edge table and an active polygon table, no depth buffer.
// O(Σ rows (a log a + e·a)) for a active spans and e events per row, plus one write per pixel.
HsrResult hsrScanline(const HsrScene& scene);

enum class WarnockSplit { kQuadrants, kVertices };

// Warnock's recursive area subdivision with an explicit stack.
HsrResult hsrWarnock(const HsrScene& scene, WarnockSplit split = WarnockSplit::kQuadrants);

}  // namespace tessera
