// Intersection queries of lines, rays and segments with planes and solids, plane classification
// of solids, and the simple solid pairs collision needs — seed 002 §8 "Intersection queries"
// (picking = line–object intersection, culling = plane–object intersection, collision =
// object–object intersection; the *test* query says whether, the *find* query says where) and
// §9–11 (separating axes, which the slab and plane-projection tests below are instances of).
// The split follows Geometric Tools' TIQuery / FIQuery: `testIntersection` returns bool,
// `findIntersection` returns `std::optional` of a result.
//
// Linear components as parameter intervals. Every line, ray and segment query is a thin wrapper
// over one core routine that clips the interval form `LinearT {origin, direction, tmin, tmax}`:
//   line     origin + t·direction,  t ∈ (−∞, ∞)
//   ray      origin + t·direction,  t ∈ [0, ∞)
//   segment  p0 + t·(p1 − p0),      t ∈ [0, 1]
// A find result `LinearHit {t0, t1}` is the parameter interval of the intersection, clipped to
// the component's interval: t0 == t1 for a single point (plane), entry and exit for a solid.
// Solids are closed: touching counts as a hit (a tangent line gives t0 ≈ t1).
//
// Test and find agree exactly. Where the test is cheaper (sphere: no square root; plane and
// triangle: no division) the find first evaluates the *same* decision and then constructs the
// parameters, clamped into the component's interval — so `test == find.has_value()` holds bit
// for bit, and at tangency the interval may collapse to the closest-approach parameter. Where no
// cheaper decision exists (slabs, Cyrus–Beck, capsule) the test is `find(...).has_value()`.
//
// Degenerate inputs (each has a test in tests/geometry/intersect_linear_test.cpp):
//   - a non-finite origin, direction or interval bound (NaN, ±∞ coordinates): no hit;
//   - a zero direction (or p0 == p1) is the single point `origin`: against a solid, if that point
//     is inside, the hit is the whole interval (t0 = tmin, t1 = tmax, ±∞ for lines and rays),
//     else none; against a plane likewise when the point lies on the plane; a triangle is never
//     hit by a zero direction;
//   - empty solids (sphere radius < 0, AABB min > max, OBB extent < 0, polyhedron without
//     planes) are never hit; a zero-radius sphere or flat box is hit when the component touches it;
//   - a plane with a zero normal is never hit; a component lying in a plane hits it on its whole
//     interval;
//   - a degenerate triangle (collinear vertices) and a component parallel to a triangle's plane
//     (including one lying in it) give no hit;
//   - NaN anywhere in an object gives no hit and, for classify, kStraddling (never culled).
#pragma once

#include <limits>
#include <optional>

#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/capsule.h"
#include "tessera/geometry/contact.h"
#include "tessera/geometry/convex_polyhedron.h"
#include "tessera/geometry/frustum.h"
#include "tessera/geometry/obb.h"
#include "tessera/geometry/plane.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/sphere.h"
#include "tessera/geometry/triangle.h"

namespace tessera {

// The interval form all linear queries work on: origin + t·direction for t ∈ [tmin, tmax].
template <typename T>
struct LinearT {
  Vec3<T> origin{};
  Vec3<T> direction{0, 0, 1};
  T tmin = -std::numeric_limits<T>::infinity();
  T tmax = std::numeric_limits<T>::infinity();
  Vec3<T> at(T t) const { return origin + direction * t; }
  // Finite origin and direction and a non-empty interval with no NaN bound (±∞ bounds are
  // allowed): what every query needs before it answers anything but "no".
  bool isUsable() const { return isFinite(origin) && isFinite(direction) && tmin <= tmax; }
};

template <typename T>
LinearT<T> toLinear(const LineT<T>& l) {
  return {l.origin, l.direction, -std::numeric_limits<T>::infinity(),
          std::numeric_limits<T>::infinity()};
}
template <typename T>
LinearT<T> toLinear(const RayT<T>& r) {
  return {r.origin, r.direction, T(0), std::numeric_limits<T>::infinity()};
}
template <typename T>
LinearT<T> toLinear(const SegmentT<T>& s) {
  return {s.p0, s.p1 - s.p0, T(0), T(1)};
}

template <typename T>
struct LinearHit {
  T t0, t1;  // t0 ≤ t1, both inside the component's interval
};

// Hit of a linear component and a triangle: the point is at(t) = v[0] + (v[1]−v[0])·u +
// (v[2]−v[0])·v (TriangleT::at(u, v)); u, v ≥ 0, u + v ≤ 1.
template <typename T>
struct TriangleHit {
  T t;
  T u, v;
};

// Contact<T> of the solid pairs below: see contact.h.

// ---- Linear component vs object: core routines on the interval form ----------------------------

// Plane: the root of n·(o + t·d) − d = 0 (t0 == t1), or the whole interval when the component
// lies in the plane.
template <typename T>
bool testIntersection(const LinearT<T>& l, const PlaneT<T>& p);
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const PlaneT<T>& p);

// Sphere: test by the closest approach (no square root), find by the quadratic.
template <typename T>
bool testIntersection(const LinearT<T>& l, const SphereT<T>& s);
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const SphereT<T>& s);

// AABB: slab method (Kay–Kajiya).
template <typename T>
bool testIntersection(const LinearT<T>& l, const AabbT<T>& b);
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const AabbT<T>& b);

// OBB: the slab method in box coordinates (the map to them is a rigid motion, so t is kept).
template <typename T>
bool testIntersection(const LinearT<T>& l, const ObbT<T>& b);
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const ObbT<T>& b);

// Capsule: hull of the finite cylinder and the two end spheres.
template <typename T>
bool testIntersection(const LinearT<T>& l, const CapsuleT<T>& c);
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const CapsuleT<T>& c);

// Convex polyhedron: Cyrus–Beck clipping against the outward face planes.
template <typename T>
bool testIntersection(const LinearT<T>& l, const ConvexPolyhedronT<T>& c);
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const ConvexPolyhedronT<T>& c);

// Triangle (two-sided): Woop–Benthin–Wald watertight test.
template <typename T>
bool testIntersection(const LinearT<T>& l, const TriangleT<T>& t);
template <typename T>
std::optional<TriangleHit<T>> findIntersection(const LinearT<T>& l, const TriangleT<T>& t);

// Line, ray and segment versions: the interval form of the component, then the core routine.
template <typename C, typename Object>
concept LinearQuery = requires(const C& c, const Object& o) {
  findIntersection(toLinear(c), o);
};

template <typename C, typename Object>
requires LinearQuery<C, Object>
bool testIntersection(const C& component, const Object& object) {
  return testIntersection(toLinear(component), object);
}
template <typename C, typename Object>
requires LinearQuery<C, Object>
auto findIntersection(const C& component, const Object& object) {
  return findIntersection(toLinear(component), object);
}

// ---- Plane vs objects (culling) -----------------------------------------------------------------
//
// classify follows frustum.h's sphere and AABB versions: the positive side n·x − d ≥ 0 is the
// closed "inside". kInside when every point of the object has n·x − d ≥ 0 (so touching the plane
// from the positive side is still kInside), kOutside when every point has n·x − d < 0 (touching
// from the negative side is kStraddling), else kStraddling. An empty OBB is kOutside; NaN gives
// kStraddling (never culled).
template <typename T>
PlaneSide classify(const PlaneT<T>& p, const ObbT<T>& b);
template <typename T>
PlaneSide classify(const PlaneT<T>& p, const TriangleT<T>& t);

// Does the plane (the surface n·x = d) meet the closed object? True when touching. Empty objects
// and NaN: false.
template <typename T>
bool testIntersection(const PlaneT<T>& p, const SphereT<T>& s);
template <typename T>
bool testIntersection(const PlaneT<T>& p, const AabbT<T>& b);
template <typename T>
bool testIntersection(const PlaneT<T>& p, const ObbT<T>& b);
template <typename T>
bool testIntersection(const PlaneT<T>& p, const TriangleT<T>& t);

// ---- Solid pairs (collision) --------------------------------------------------------------------
//
// Closed solids: touching counts as intersecting (depth 0). Empty solids never intersect. A
// capsule with radius < 0 is empty; p0 == p1 makes it a sphere. Where the normal is not
// determined (coincident centres or segments that meet) it is the +z axis, or for a triangle
// its plane normal, flipped to point from A towards B where that is decidable.
template <typename T>
bool testIntersection(const SphereT<T>& a, const SphereT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& a, const SphereT<T>& b);

template <typename T>
bool testIntersection(const SphereT<T>& s, const AabbT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& s, const AabbT<T>& b);

template <typename T>
bool testIntersection(const SphereT<T>& s, const ObbT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& s, const ObbT<T>& b);

template <typename T>
bool testIntersection(const SphereT<T>& s, const TriangleT<T>& t);
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& s, const TriangleT<T>& t);

template <typename T>
bool testIntersection(const AabbT<T>& a, const AabbT<T>& b);
// Contact: the axis of least overlap, min over k of a.max_k − b.min_k (normal +e_k) and
// b.max_k − a.min_k (normal −e_k); ties go to the lower axis, then to +e_k. The three axes are
// all the face normals of the Minkowski difference of two boxes, so the depth is the exact
// penetration depth. Point: the centre of the intersection box, its coordinate along the
// normal set to the mid-plane (for +e_k halfway between a.max_k and b.min_k). Decided by the
// test, so test == find.has_value().
template <typename T>
std::optional<Contact<T>> findIntersection(const AabbT<T>& a, const AabbT<T>& b);

template <typename T>
bool testIntersection(const CapsuleT<T>& a, const CapsuleT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& a, const CapsuleT<T>& b);

template <typename T>
bool testIntersection(const CapsuleT<T>& a, const SphereT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& a, const SphereT<T>& b);

// Capsule against a box or a triangle B. Test: distance(segment, B) ≤ radius (distance.h); the
// find evaluates the same distance first, so test == find.has_value(). Find: the least overlap
// of the projections of capsule and B (the overlap along u being max_capsule u·x − min_B u·x)
// over the candidates
//   - the face normals of the polytope segment − B (the Minkowski difference without the
//     radius): for a box its 3 axes and direction × axis_i, for a triangle its normal and
//     direction × edge_i; cross products shorter than 16ε times the product of their factors'
//     lengths are skipped (the faces they stand for are that thin);
//   - when the segment misses B (distance d > 0), the direction from the segment's closest point
//     to B's, whose overlap is radius − d; a face normal within rounding of that overlap is
//     preferred (the contact is on that face, and the witness direction is ill-conditioned for
//     small d);
//   - with no candidate at all (a point, or a segment, against a point or collinear triangle)
//     a perpendicular of the longest of direction and edges, or +z when all are zero.
// Ties go to the earlier face axis (box axes, triangle normal first), then to +axis. The point
// is the midpoint of the two closest points (d > 0) or the midpoint of the part of the segment
// in B (distance.h's witness), moved along the normal onto the mid-plane of contact.h.
// This is the exact penetration depth: the Minkowski difference of capsule and B is that
// polytope grown by the radius, so the depth is radius − d when the segment misses B and
// radius + (distance from the origin to the polytope's nearest face) when it meets it; the two
// agree at d = 0. A zero-length segment reproduces the sphere–box and sphere–triangle contacts;
// a flat box and a zero-area triangle are handled as the sets they are.
template <typename T>
bool testIntersection(const CapsuleT<T>& c, const ObbT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& c, const ObbT<T>& b);

// The capsule–OBB queries on ObbT::fromAabb(b).
template <typename T>
bool testIntersection(const CapsuleT<T>& c, const AabbT<T>& b);
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& c, const AabbT<T>& b);

template <typename T>
bool testIntersection(const CapsuleT<T>& c, const TriangleT<T>& t);
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& c, const TriangleT<T>& t);

// Closest point of a triangle to p: distance(p, t).closest[1] (geometry/distance.h), here for
// the sphere–triangle queries; a degenerate triangle is treated as its edges.
template <typename T>
Vec3<T> closestPoint(const TriangleT<T>& t, const Vec3<T>& p);

}  // namespace tessera
