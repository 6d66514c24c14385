// Stationary intersection tests by the method of separating axes — seed 002 §8 (test versus
// find queries), §9 (the method; 2D convex polygons, direct and with the O(log n)
// GetExtremeIndex bisection), §10 (the potential axes of convex polyhedra: face normals and
// edge–edge cross products) and §11 (triangles: normals, edge crosses, coplanar configurations);
// Eberly, "3D Game Engine Design", and his MethodOfSeparatingAxes notes.
//
// Two convex sets are disjoint iff some line separates their projections: for a direction D the
// projections are intervals [min0, max0], [min1, max1] and D separates when max0 < min1 or
// max1 < min0. Any D is a valid witness (not necessarily unit, the sign does not matter), so
// extra axes never cause a false separation; completeness needs the finite candidate set of the
// pair, the face normals of the Minkowski difference A − B: the face normals of each and the
// cross products of one edge direction of each.
//
// Convention: every shape is a CLOSED set. Shapes that share only a point, an edge or a face
// intersect (the comparisons are strict: equal interval ends do not separate).
//
// Numerics: every axis test here projects both shapes onto the same computed vector L, so L
// need not be exactly the ideal cross product — rounding in L only picks another (valid) axis.
// A zero L (parallel edges) gives [0, 0] for both and never separates. What rounding can do is
// misorder interval ends whose true gap is within a few ulps of the coordinates' magnitude: for
// shapes at distance within ~1e−15 (double) or ~1e−6 (float) of their size, from either side,
// the answer may go either way. The OBB–OBB test does NOT project the same vector (see below)
// and uses an epsilon instead.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

#include "tessera/core/vec.h"
#include "tessera/geometry/contact.h"
#include "tessera/geometry/convex_polyhedron.h"
#include "tessera/geometry/obb.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/triangle.h"

namespace tessera {

// ---- 2D convex polygons (seed 002 §9) ----
//
// Polygons are convex, counter-clockwise (y up), with at least one vertex and no two equal
// consecutive vertices; the last vertex joins the first. The candidate axes are the outward edge
// normals perp(e) = (e.y, −e.x) of both. A polygon of zero area (collinear vertices) is a segment:
// its normals are still complete against a polygon of positive area, but two zero-area polygons
// that lie on one line need the line's direction, which neither test tries — they must not both
// be degenerate.

// Direct version: all edge normals of both, each interval by a full scan. O(n·m).
bool testIntersection(std::span<const Vec2d> a, std::span<const Vec2d> b);

// O(log n): index of a vertex of the convex CCW polygon maximising dot(d, v), by bisection over
// the edge directions (seed's GetExtremeIndex). Needs strict convexity only in the sense that no
// edge has zero length; collinear consecutive vertices are fine. d = 0 returns any vertex.
size_t extremeIndex(std::span<const Vec2d> polygon, Vec2d d);

// Seed's faster version: for each edge of one polygon (outward normal D, the polygon's interval
// is [m, D·V(i1)]) only the other polygon's minimum along D matters, found by extremeIndex along
// −D. O(n log m + m log n). Same answers as the direct version up to rounding (exact for
// integer-valued coordinates below 2^24 in magnitude).
bool testIntersectionLog(std::span<const Vec2d> a, std::span<const Vec2d> b);

// ---- 3D (seed 002 §10–11) ----

// OBB–OBB, 15 axes: A's 3 axes, B's 3 axes, the 9 products A_i × B_j. In A's frame with
// R_ij = A_i·B_j and t = A-coordinates of B.center − A.center the test along L is
// |t·L| > r_A(L) + r_B(L), with r_A = Σ a_i |A_i·L| and r_B = Σ b_j |B_j·L|; for L = A_i × B_j
// those dot products are read off R by the identities of orthonormal frames (e.g. for
// L = A_0 × B_0: |t·L| = |t_2 R_10 − t_1 R_20|, r_A = a_1|R_20| + a_2|R_10|,
// r_B = b_1|R_02| + b_2|R_01|). Those identities hold only for exactly orthonormal axes, so the
// two sides do not come from one projected vector: when A_i ∥ B_j both sides are rounding noise
// and could report a false separation. Hence |R| + ε with ε = 64·machine epsilon (≈7.6e−6 for
// float, 1.4e−14 for double), which widens every radius by at most ε·Σ extents: boxes closer
// than that may be reported intersecting. Empty boxes (a negative extent) intersect nothing.
template <typename T>
bool testIntersection(const ObbT<T>& a, const ObbT<T>& b);

// OBB–OBB contact (contact.h), decided by the test above, so test == find.has_value(). Each
// of the 15 axes is projected as an actual unit vector u (the 9 cross products normalised, those
// with |A_i × B_j| ≤ 16ε skipped — parallel edges, whose face of the Minkowski difference is
// that thin): overlap(u) = r_A(u) + r_B(u) − |u·(c_B − c_A)|. The normal is the u of least
// overlap, signed towards B (+u when u·(c_B − c_A) = 0), the depth that overlap clamped at 0
// (boxes the test's ε lets touch may have all overlaps slightly negative). The 15 axes hold
// every face normal of the Minkowski difference of two boxes, so this is the exact penetration
// depth. Ties go to the earlier axis: A's, then B's, then A_i × B_j in row order; an edge axis
// must be smaller than the best face axis by 8ε·(Σ extents + |c_B − c_A|₁), since for (nearly)
// parallel frames A_i × B_j is a face axis up to rounding.
// Point, on the mid-plane of contact.h, through the deepest feature:
//   - normal ±A_i: B's support feature along −normal (a vertex; an edge or face where B's axes
//     are within 64ε of orthogonal to the normal), at its point nearest A's centre;
//   - normal ±B_j: likewise A's support feature along +normal, nearest B's centre;
//   - normal ∥ A_i × B_j: the midpoint of the closest points of A's support edge (∥ A_i) and
//     B's (∥ B_j).
template <typename T>
std::optional<Contact<T>> findIntersection(const ObbT<T>& a, const ObbT<T>& b);

// Triangle–triangle. Axes: both normals, the 9 edge crosses e_i × f_j, and the 6 in-plane edge
// normals n × e_i, n × f_j (n the normal of larger magnitude). The first 11 are complete for
// non-parallel planes; for coplanar triangles all 9 crosses are ∥ n and the in-plane normals
// decide (the 2D test). The 6 extra axes are tried always, not only when the planes are
// parallel, because any axis is valid and they keep nearly coplanar pairs robust; they cost only
// when no earlier axis separated. Degenerate (zero-area) triangles are segments or points: a
// degenerate one against a proper one is complete (its missing normal is replaced by the other's
// n in the in-plane axes); two degenerate triangles are not supported (collinear segments need
// their common direction).
template <typename T>
bool testIntersection(const TriangleT<T>& a, const TriangleT<T>& b);

// Find query: the segment where two triangles meet (p0 == p1 when they touch at one point),
// nullopt when they do not meet or when they are coplanar (every vertex of one on the other's
// plane as computed); then *coplanar (if given) is set to true exactly when the coplanar
// triangles intersect, and the overlap is a polygon this query does not compute.
// Existence is decided by testIntersection(a, b), so the two always agree:
//   testIntersection(a, b) == (findIntersection(a, b, &c).has_value() || c).
// Geometry: S = (a ∩ plane of b), from the signed distances of a's vertices (vertices on the
// plane and crossings of edges whose ends have opposite signs), clipped (Cyrus–Beck) to b's
// prism, the half-spaces (n_b × f_j)·(x − f_j0) ≤ 0. The ends are on a (interpolated along its
// edges), inside b's prism, and on b's plane up to the rounding of the distances. When the test
// says "touching" but the clip is empty by rounding, the nearest parameter is returned (a point
// within rounding of both). The roles of a and b are swapped when a is the better-conditioned
// triangle (larger height over its longest edge; a degenerate one has none), so that the plane
// never comes from a sliver when the other triangle has a sound one.
template <typename T>
std::optional<SegmentT<T>> findIntersection(const TriangleT<T>& a, const TriangleT<T>& b,
                                            bool* coplanar = nullptr);

// Triangle–OBB, 13 axes: the box's 3 axes, the triangle's normal, the 9 crosses e_i × A_j; the
// box's radius along L is Σ a_j |A_j·L|. Complete also for degenerate triangles.
template <typename T>
bool testIntersection(const TriangleT<T>& t, const ObbT<T>& b);

// Convex polyhedra: the face normals of both (planes[], see ConvexPolyhedronT::derive) and the
// cross products of every edge of a with every edge of b; intervals by full scans of the
// vertices. O((F_a + F_b + E_a·E_b)·(V_a + V_b)). Polyhedra without vertices intersect nothing.
template <typename T>
bool testIntersection(const ConvexPolyhedronT<T>& a, const ConvexPolyhedronT<T>& b);

}  // namespace tessera
