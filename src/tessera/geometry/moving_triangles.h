// Moving triangles: first time of contact and the contact set — seed 002 §11 ("Finding the
// contact set": ProjectionMap { M3, M21, M12, M11 }, Config, GetConfiguration, Update,
// GetFirstContact, TrianglesIntersect) on top of §10's moving separating axes (see
// moving_separating_axis.h for the entry/exit times of one axis).
//
// Triangles U and V translate with constant velocities w_U, w_V over [0, t_max] (only the
// relative velocity w = w_V − w_U matters). For every potential separating axis D, U projects
// to [u0, u1] and V to [v0, v1] at t = 0 and V's interval moves by s = D·w per unit time:
//   V left of U  (v1 < u0): they meet at (u0 − v1)/s and part at (u1 − v0)/s when s > 0; never
//                           when s ≤ 0;
//   V right of U (u1 < v0): meet at (u1 − v0)/s, part at (u0 − v1)/s when s < 0; never if s ≥ 0;
//   overlapping:            part at (u1 − v0)/s (s > 0), (u0 − v1)/s (s < 0), never (s = 0).
// TFirst is the latest meeting time, TLast the earliest parting time; U(t) and V(t) intersect
// exactly for t ∈ [TFirst, TLast] when the axes are complete for the pair. The axes are those
// of the stationary test in separating_axis.h, computed by the same expressions (so at t = 0
// both queries agree exactly): the normals n_U, n_V, the 9 crosses e_i × f_j, and the 6 in-plane
// normals n × e_i, n × f_j (n the larger normal), which are needed when the planes are parallel
// (all 9 crosses are then ∥ n, and for coplanar motion nothing else separates). A zero axis
// (parallel edges) never separates and is skipped.
//
// Configurations. GetConfiguration sorts a triangle's vertices by their projections d_i onto
// an axis: M3 (all three at one value: the face is perpendicular to it), M21 (two at the
// minimum, one at the maximum), M12 (one at the minimum, two at the maximum), M11 (one at each
// end, the third strictly between). index[] lists the vertices in increasing d (index[0] a
// minimum, index[2] a maximum); for M21 and M12 the tied pair is ordered so that index[] is an
// even permutation of {0, 1, 2}, which keeps the edges it names in the triangle's winding —
// exactly the seed's table.
//
// GetFirstContact. At TFirst the triangles touch along the axis that attained it: the seed
// takes U's maximum end and V's minimum end when V was on the right of U, the other ends when
// on the left. Here the contact axis is oriented from U to V, so U's maximum end always meets
// V's minimum end along it. The touching part of each triangle is a vertex (one vertex at that
// end), an edge (two) or the face (M3), and the contact set is their intersection in the
// contact plane:
//   vertex–anything: that vertex (U's if U touches with a vertex, else V's);
//   edge–edge: segment–segment intersection in the plane (a point, or the overlap segment of
//              collinear edges, e.g. parallel edges sliding onto each other);
//   edge–face: the edge clipped to the triangle in the plane (a segment or a point);
//   face–face: the coplanar triangle–triangle intersection, a convex polygon of 3 to 6
//              vertices (or a segment / point when the overlap is that thin).
// The 2D work is done in an orthonormal frame of the contact plane and lifted back onto the
// plane halfway between the two touching ends.
//
// Which axis. Several axes can attain TFirst (a face landing flat: n_V and every e_i × f_j ∥
// n_V); rounding picks one of them, possibly a badly conditioned cross product. So the
// contact axis is, of all the axes along which the moved triangles touch at t_first (their
// intervals overlap by at most the axis's tolerance below), the one with the smallest
// tolerance in distance units — the best conditioned; axes whose tolerance exceeds √ε·R (the
// normal of a nearly degenerate triangle, the cross of edges within ~√ε of parallel) are never
// used. The same rule covers t_first = 0: triangles that only touch at t = 0 (resting contact,
// coplanar triangles, an edge lying on a face) get their full contact set. Triangles that
// penetrate at t = 0 (no axis touches) get findIntersection's segment (a point when its ends
// coincide; the triangle with the better shape supplies the plane, and a result off either
// triangle is replaced by the closest-pair point below), or the coplanar polygon. The choice
// affects only the contact set, never the times (nor the test query).
//
// Numerics. Axes, interval ends and times are computed exactly as written, except:
//   - TFirst > TLast by no more than the rounding of the two times (32·ε·R·|D|∞ over the speed
//     along each axis) is a contact at the instant TFirst (t_last is set to t_first): faces
//     meeting flat, or two segments crossing, touch for one instant only.
//   - A vertex counts as at an end of a triangle's interval when its projection is within the
//     axis's tolerance 32·ε·(|D|∞·R + δ_D·L) of it (R the largest coordinate magnitude, L the
//     triangles' extent, δ_D a bound on the rounding of D from the edges it was built from):
//     e × f is perpendicular to e only up to rounding. In distance units that is ~2e−14·R
//     (double), ~1e−5·R (float) for a well-conditioned axis, growing like 1/sinθ for edges at
//     an angle θ.
//   - The 2D clips grow the clipping triangle by that tolerance (so touching features meet),
//     merge points closer than 4 tolerances and drop vertices that close to their neighbours'
//     line (so a polygon that thin is a segment). If rounding still leaves the intersection
//     empty, the contact is the midpoint of the closest pair of the moved triangles
//     (distance.h), as a point.
// Every returned point lies on both triangles moved to t_first up to that tolerance plus the
// rounding of t_first; t_first is exact up to the rounding of the interval ends divided by the
// approach speed, so nearly tangential (grazing) contacts have ill-conditioned times, not
// misplaced points. Touching at t = 0 within rounding while moving apart may be reported as
// no contact, exactly when the stationary test says the triangles are apart at t = 0.
//
// Degenerate inputs:
//   - zero-area triangles are their segment or point. Against a proper triangle the 17 axes are
//     still complete (the Minkowski difference is a prism, or flat in the proper triangle's
//     plane). When both are degenerate up to 3 more axes make them complete: with longest edges
//     a, b and m = a × b ≠ 0, the axes m × a, m × b (the parallelogram a ⊕ b); for parallel
//     segments or a segment and a point, the common direction and two perpendiculars; for two
//     points, the coordinate axes. A degenerate "face" (M3) is reduced to its segment or point.
//     Nearly degenerate triangles (slivers) are proper ones for the axes; their normal is too
//     ill-conditioned to serve as the contact axis (see "Which axis").
//   - zero relative velocity: intersecting at t = 0 gives t_first = 0, t_last = +∞, otherwise
//     no contact.
//   - motion parallel to a separating axis (e.g. sliding past in a parallel plane): that axis
//     has speed 0 and separates forever, so no contact.
//   - t_max = 0 is the stationary test; t_max < 0 is a programmer error (asserted).
//   - touching counts (closed sets): a contact at the single instant TFirst = TLast is a contact.
// Cost: O(1). The test: at most 20 axes of 6 dot products each. The find: that, a second pass
// over the axes at t_first, and one 2D clip of at most 3 edges (a few distance queries only on
// the fallbacks).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "tessera/core/vec.h"
#include "tessera/geometry/moving_separating_axis.h"
#include "tessera/geometry/triangle.h"

namespace tessera {

// How a triangle's vertices project onto an axis (seed's ProjectionMap).
enum class ProjectionMap : uint8_t { kM3, kM21, kM12, kM11 };

// Seed's Config: the map, the vertices in increasing projection, and the interval.
template <typename T>
struct ProjectionConfig {
  ProjectionMap map = ProjectionMap::kM3;
  int index[3] = {0, 1, 2};
  T min = 0, max = 0;
};

// Seed's GetConfiguration, with projections within `tolerance` of an end counted as at it (the
// seed's exact comparisons for tolerance = 0). A vertex within tolerance of both ends goes to
// the nearer one; max − min ≤ tolerance is M3.
template <typename T>
ProjectionConfig<T> projectionConfig(const Vec3<T>& axis, const TriangleT<T>& t, T tolerance = 0);

// Where V's interval lay at t = 0 along the axis that attained TFirst (seed's Side).
enum class ContactSide : uint8_t {
  kOverlapping,  // no axis separated at t = 0: the triangles intersect already (t_first = 0)
  kLeft,         // V below U along that axis
  kRight,        // V above U
};

enum class ContactKind : uint8_t { kPoint, kSegment, kPolygon };

template <typename T>
struct TriangleContact {
  T t_first = 0;  // first contact time (0 when intersecting at the start)
  T t_last = 0;   // last contact time (may exceed t_max; +∞ when they never part)
  ContactSide side = ContactSide::kOverlapping;
  // Unit contact normal from U towards V at t_first (the contact axis above, oriented); zero
  // when they penetrate at t = 0 (and for two degenerate triangles intersecting there).
  Vec3<T> axis{};
  // Configurations of the moved U and V on `axis` (U's maximum end meets V's minimum end);
  // default values when `axis` came from no axis of the sweep.
  ProjectionConfig<T> config_u, config_v;
  // The contact set at t_first: 1 point, 2 segment ends, or 3–6 polygon vertices in order,
  // counter-clockwise about `axis`.
  ContactKind kind = ContactKind::kPoint;
  int count = 0;
  std::array<Vec3<T>, 6> points{};
};

// Test query: whether U and V meet during [0, t_max], and TFirst / TLast (meaningful only when
// they do). The same separating-axis pass as findFirstContact, without the contact set.
template <typename T>
MovingContact<T> testFirstContact(const TriangleT<T>& u, const Vec3<T>& velocity_u,
                                  const TriangleT<T>& v, const Vec3<T>& velocity_v, T t_max);

// Find query: the first contact in [0, t_max] and the contact set there; nullopt when they do
// not meet in [0, t_max]. Agrees with testFirstContact: has_value() == intersects, same times.
template <typename T>
std::optional<TriangleContact<T>> findFirstContact(const TriangleT<T>& u, const Vec3<T>& velocity_u,
                                                   const TriangleT<T>& v, const Vec3<T>& velocity_v,
                                                   T t_max);

}  // namespace tessera
