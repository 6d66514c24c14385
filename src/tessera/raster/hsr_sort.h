// Three object-order, sort-first hidden-surface methods over an HsrScene — seed 004 slide 22
// (the painter's method: sort back to front and paint like a painter), slides 30–31 (list
// priority: linearly separable clusters ordered per view, face priorities within a cluster
// computed once — "if a face can obscure another one, it has higher priority" — drawn in
// inverse priority order with back-face culling), slides 32–35 (BSP: draw the far side, the
// node, the near side) with seed 000 "Optimization structures" (BSP in Painter's Algorithm: a
// traversal instead of a sort), and the analysis of slides 42–47 (all three: object space and
// order, sort first; painter's and BSP handle transparency, BSP and painter's with splitting
// handle cycles and intersections, list priority does not).
//
// Common to the three. Each draws triangles (or pieces of them) back to front, writing every
// covered pixel with hsrBlendPixel — so transparency composites in the right order — and
// `visible` with the last opaque triangle drawn there; no depth buffer. A pixel is inside a
// triangle by the rasterizer's exact rule (hsrForEachPixel), so where a method's order is right
// it writes the z-buffer's byte. A piece of a split triangle is never re-rasterized from new
// corners (those would not be snapped like the triangle's and would leave cracks): it keeps the
// triangle's pixels that lie on its side of every plane that cut it. The side of a pixel is the
// sign of the cutting plane's value at the triangle's point under the pixel centre,
// Σ_k λ_k (1/w_k) d_k with λ_k the screen barycentrics and d_k the plane's value at corner k
// (perspective-correct: the point is Σ_k λ_k w_k⁻¹ P_k / Σ_k λ_k w_k⁻¹), > 0 front, else back.
// Two pieces from one cut take complementary sides of the same number, so the pieces of a
// triangle share out its pixels exactly: no pixel twice, none lost. The screen positions of new
// vertices (only for bounding boxes and overlap tests) follow from the same algebra: clip
// coordinates are affine in the world point, so a point with world barycentrics b_k has screen
// barycentrics λ_k ∝ b_k w_k, and a point at parameter t on a segment has screen position
// ((1−t) w_a s_a + t w_b s_b) / ((1−t) w_a + t w_b). HsrScene therefore needs no projection
// matrix.
//
// hsrPainter — Newell, Newell and Sancha. Polygons in camera space sorted by farthest depth;
// the farthest, P, is drawn when no polygon Q whose depth range overlaps P's could be hidden by
// it, by the tests in order of cost: screen bounding boxes disjoint; P wholly on the far side of
// Q's plane (as seen from the eye); Q wholly on the eye's side of P's plane; the projections do
// not overlap (separating axes of the two convex screen polygons). Otherwise, if Q could go
// first (Q wholly beyond P's plane, or P wholly on the eye's side of Q's plane), Q is moved in
// front of P and marked; a marked polygon that must move again means a cycle, and one polygon
// of the chain of moves is split by another one's plane (the first pair, in chain order, whose
// plane cuts the other). If neither can go first they interpenetrate (or are cyclic): Q is split
// by P's plane, or else P by Q's. Marks clear when a polygon is drawn. Plane-side decisions use
// a tolerance of 1e-9 of the scene's size, so vertices made on a plane count as on it. A split
// that would leave a sliver (under 1e-9 of the area) is not made; if no split is possible, or
// after 8n + 64 splits, P is drawn as it is (counted in `stats.splits` only when made). Cost:
// O(n log n) sort plus O(n·k) tests for k polygons overlapping in depth; O(n²) at worst.
//
// hsrBsp — a BSP tree (spatial/bsp.h, seed 004's "five candidates") over the triangles' world
// corners, built once and cached between frames (`preprocess_ms`), then a back-to-front
// traversal from the eye (along the view direction for an orthographic camera) and a scan of
// every fragment: O(n) per view, no sort, no depth buffer. The cache is valid while the
// triangles are the same: HsrScene holds only the triangles a view keeps (culled back faces and
// off-screen triangles are dropped, the near plane clips), so a scene built with CullMode::kNone
// from a view that sees everything can be reused from any eye; otherwise it is rebuilt.
//
// hsrListPriority — clusters are the draw calls (HsrTriangle::object). Within a cluster each
// triangle is a one-sided face whose front is the side it is seen from when front-facing; an
// object with a back-facing triangle in the scene is double-sided (not culled) and every
// triangle of it is two faces, one per side. Face A can obscure face B only if some vertex of B
// is strictly behind A's plane and some vertex of A strictly in front of B's (with both seen
// from their fronts, a ray meeting A and then B needs both; "strictly" with a tolerance of 1e-6
// of the scene's size, as the float corners of a planar face's triangles are not exactly
// coplanar); this relation is computed once, O(k²) for a cluster of k faces. Its
// strongly connected components are condensed, and a face's height is the longest chain of
// "can obscure" below it; the seed's priority is (levels − height), so faces that can obscure
// nothing get the highest number and are drawn first, and a closed convex object has one
// level. A component with a cycle (a non-convex cluster, e.g. a torus) is ordered per view:
// among its faces that are front-facing, the relation restricted to pairs whose screen boxes
// overlap is sorted topologically, and a remaining cycle is broken by drawing the farthest face
// first — the method's limitation (no splitting). Clusters are ordered per view by separating
// planes computed once for every pair (a gap between the bounding boxes, the line of centres,
// or a face plane of one with the other wholly in front of it and itself behind it): the
// cluster on the eye's side is drawn later. Pairs with no separating plane (interpenetrating
// clusters, like the torus dipping into the ground slab) are ordered by farthest depth only,
// which is wrong where they cross; a cycle among clusters is broken the same way. Back faces are
// culled (a face is drawn when its side is the one the view sees). Face priorities and
// separating planes are the cached `preprocess_ms`; the per-view order and drawing `draw_ms`.
#pragma once

#include <cstdint>
#include <vector>

#include "tessera/geometry/plane.h"
#include "tessera/raster/hsr.h"
#include "tessera/spatial/bsp.h"

namespace tessera {

// Painter's algorithm (Newell–Newell–Sancha) with splitting of cycles and intersections.
HsrResult hsrPainter(const HsrScene& scene);

// The BSP tree of a scene's triangles (world corners, payload = triangle index), kept between
// frames; rebuilt when the triangles change (`key` is a fingerprint of them).
struct HsrBspCache {
  BspTree tree;
  uint64_t key = 0;
  bool built = false;
  double build_ms = 0;
};

// BSP back-to-front traversal and scan of each fragment. With a cache, the tree is built on
// the first call (preprocess_ms) and reused while the triangles are the same (preprocess_ms 0).
HsrResult hsrBsp(const HsrScene& scene, HsrBspCache* cache = nullptr);

// The view-independent part of list priority, kept between frames.
struct HsrListPriorityCache {
  uint64_t key = 0;  // fingerprint of the triangles, their objects and sidedness
  bool built = false;
  double build_ms = 0;
  int winding_sign = 1;  // +1: front-facing ⇔ the eye on the side of (w1 − w0) × (w2 − w0)

  // Faces: a scene triangle seen from one side.
  std::vector<uint32_t> face_triangle;
  std::vector<int8_t> face_side;         // +1 the triangle's front facing, −1 its back
  std::vector<Planed> face_plane;        // world, unit normal towards the face's front
  std::vector<uint32_t> face_priority;   // the seed's number: 1 is drawn last
  std::vector<uint32_t> face_component;  // its cyclic component, or kNoTriangle if acyclic
  // A cyclic component's "can obscure" pairs (CSR over faces, targets in the same component).
  std::vector<uint32_t> cyclic_offsets, cyclic_targets;

  // Clusters: faces in draw order (descending priority), and the per-pair separating planes.
  std::vector<uint32_t> cluster_object;
  std::vector<uint32_t> cluster_offsets;  // cluster c: cluster_faces[offsets[c], offsets[c+1])
  std::vector<uint32_t> cluster_faces;
  std::vector<uint32_t> cluster_levels;  // number of priority levels
  std::vector<uint8_t> pair_separable;   // [i·clusters + j], i < j
  std::vector<Planed> pair_plane;        // cluster i on the negative side, j on the positive
};

// List priority: per-view cluster order, then faces by inverse priority, back faces culled.
HsrResult hsrListPriority(const HsrScene& scene, HsrListPriorityCache* cache = nullptr);

}  // namespace tessera
