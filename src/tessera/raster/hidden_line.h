// Appel's visible-line algorithm — seed 004 slides 36–37: the quantitative invisibility (QI) of
// a point is the number of front faces in front of it; along an edge it rises by 1 where the
// edge passes behind a contour line and falls by 1 where it comes out; a contour line is an edge
// shared by a front- and a back-facing polygon, or an unshared front-facing edge; QI is found by
// brute force at a seed and propagated along the edges to the next vertex, where it is
// recomputed, because an incident face may hide an edge leaving the vertex (the slide's KJ = 0,
// KL = 1); the visible lines are those of QI 0. In the analysis of slides 42–47 it is the one
// object-space, object-order method of the set (its result is resolution-independent).
//
// Input: an HsrScene. Connectivity is rebuilt from it: within each object (draw call), corners
// with equal world positions are welded into one vertex, and triangles sharing two welded
// vertices share an edge. The occluders are the front-facing triangles (in a closed solid every
// back face is hidden by a front face of the same solid), or every triangle with
// HiddenLineOptions::two_sided (open surfaces seen from both sides). Back faces the scene culled
// (CullMode::kBack) are simply absent, which turns the silhouette into unshared front-facing
// edges: contours still. Back faces, when present, carry QI for their edges so hidden edges can
// be shown (QI ≥ 1).
//
// The method, in screen space (the HsrScene's unsnapped positions) with the depth proxy
// q = 1/z_view (perspective) or −z_view (orthographic), which is affine in screen space over
// any plane, so it interpolates linearly along a projected edge and over a projected triangle:
//   1. edges: sorted half-edges grouped by their welded endpoints. Crossing behind an edge onto
//      side σ of it (on the screen) changes QI by (occluders adjacent on σ) − (on −σ) = σ·net;
//      a contour is an edge with net ≠ 0 — exactly the slide's definition for one-sided
//      manifolds (net = ±1), while a two-sided fold hides by 2 and a front/front edge by 0.
//   2. per connected component of the edge graph inside the image, the QI of its nearest vertex
//      by brute force: the occluders not incident to it whose projection contains it strictly
//      and whose q there is nearer by more than the tolerance.
//   3. breadth-first over the edges: QI just after a vertex v along edge e = QI(v) + the
//      occluders incident to v (not containing e) whose corner at v contains e's direction
//      strictly and which are nearer along it (compared by the derivative of q along e, since
//      both start at v's depth); along e, QI changes by σ·net at every crossing with a contour
//      not sharing a vertex with e where the contour is nearer, and by ±1 where e pierces an
//      occluder (interpenetrating objects: e goes behind the face or comes out in front without
//      crossing a contour — an event Appel's solids never have), judged by step 2's predicate,
//      tolerance included, so an end lying in the face's plane (an object resting on the
//      ground) is not behind it, along the edge as at the vertex; at the far end the incident
//      occluders there are taken off again to give QI of the next vertex.
// Crossings are half-open on the contour edge (u ∈ [0, 1)) so a line through a contour vertex
// counts once. Propagation runs only through the image [0, W] × [0, H]: edges are cut to it
// (Liang–Barsky) and link only vertices inside it; an edge crossing the image with both ends
// outside is seeded by brute force at the middle of its part inside. This keeps the far
// off-screen coordinates of near-plane cuts out of the arithmetic, and the pieces are the
// on-screen parts. Contours and occluders are bucketed in grids over the image (cells of about
// two items' share of it, 4–64 pixels), so an edge tests only those in the cells its on-screen
// part's box overlaps:
// O(V log V + Σ_edges items met) plus O(T) per brute-force seed.
//
// Limitations. Triangles the HsrScene dropped (wholly outside the view volume, or of zero
// snapped area) are missing: their neighbours' edges become contours of the scene that is
// left, which is still a consistent scene — the same on-screen visibility for the first kind,
// a sliver hole for the second. Exact 3D coincidences (an edge running through a contour edge
// or along a face's plane) have no defined crossing; a vertex then reached twice with
// different QI is counted in stats.inconsistencies (0 on generic input) and keeps its first
// value; a negative QI is impossible and re-seeds that vertex by brute force. Transparency is
// ignored: a transparent face hides like an opaque one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/vec.h"
#include "tessera/raster/draw2d.h"
#include "tessera/raster/hsr.h"

namespace tessera {

struct HiddenLineOptions {
  // An edge between two triangles facing the same way whose normals differ by less than this
  // angle is not drawn (the diagonals of triangulated flat faces). It still carries QI.
  float crease_degrees = 1.0f;
  // Draw edges that only non-occluding (back) faces have: hidden in a closed solid (QI ≥ 1).
  bool back_edges = true;
  // Every triangle occludes, whichever way it faces: for open surfaces seen from both sides
  // (CullMode::kNone). A fold between a front and a back face then hides by 2.
  bool two_sided = false;
  // A surface occludes a point only when its q is larger by more than this fraction.
  double depth_tolerance = 1e-6;
};

// One edge of the welded scene.
struct HiddenLineEdge {
  uint32_t v0 = 0, v1 = 0;                          // welded vertices, v0 < v1
  uint32_t tri0 = kNoTriangle, tri1 = kNoTriangle;  // two adjacent HsrScene triangles, if any
  uint32_t object = 0;
  Vec2f a, b;  // screen positions of v0 and v1 (pixel (i, j) centred at (i + ½, j + ½))
  Vec3f world_a, world_b;
  bool contour = false;  // exactly one adjacent triangle faces front
  bool drawn = false;    // not a flat-face diagonal, and front-facing or (back_edges) back-facing
};

// A piece of a drawn edge between two changes of its QI, from parameter t0 to t1 (0 at a).
struct HiddenLineSegment {
  Vec2f a, b;
  float t0 = 0, t1 = 1;
  uint32_t edge = 0;  // into HiddenLineResult::edges
  int32_t qi = 0;     // front faces in front of it
};

struct HiddenLineStats {
  uint64_t vertices = 0, edges = 0, contour_edges = 0, drawn_edges = 0;
  uint64_t seeds = 0;            // brute-force QI evaluations (components and re-seeds)
  uint64_t crossings = 0;        // QI changes found along edges
  uint64_t inconsistencies = 0;  // vertices reached with two different QI
  double ms = 0;
};

struct HiddenLineResult {
  std::vector<HiddenLineEdge> edges;
  std::vector<HiddenLineSegment> pieces;   // every drawn edge cut where its QI changes, in order
  std::vector<HiddenLineSegment> visible;  // the QI-0 pieces, neighbours on an edge merged
  HiddenLineStats stats;
};

HiddenLineResult appelHiddenLines(const HsrScene& scene, const HiddenLineOptions& options = {});

struct HiddenLineDrawOptions {
  Color8 visible{0, 0, 0, 255};
  Color8 background{255, 255, 255, 255};
  bool show_hidden = false;  // also the QI ≥ 1 pieces: in `hidden` (image), dashed (SVG)
  Color8 hidden{180, 180, 180, 255};
  LineAlgorithm algorithm = LineAlgorithm::kBresenham;
  double stroke_width = 1.0;  // SVG
};

// The visible lines on a width × height RGBA image, with draw2d's line drawing (its pixel
// (x, y) is centred on (x, y), so the screen positions are shifted by −½).
Image drawHiddenLines(const HiddenLineResult& lines, int width, int height,
                      const HiddenLineDrawOptions& options = {});
// The same drawing as an SVG document in pixel units.
std::string hiddenLinesSvg(const HiddenLineResult& lines, int width, int height,
                           const HiddenLineDrawOptions& options = {});

}  // namespace tessera
