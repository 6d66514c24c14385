// Lines, rays and segments against the capped cylinder, the capped cone and the torus
// (quadrics.h) — seed 002 §8: picking is the intersection of a line with a (solid) object; the
// test query says whether, the find query where. Same split and interval form as
// intersect_linear.h: the core routines take LinearT {origin, direction, tmin, tmax}, and lines,
// rays and segments reach them through intersect_linear.h's toLinear wrappers
// (findIntersection(Ray, Cylinder) works as is).
//
// What is found: the FIRST POINT OF THE SURFACE on the component, the smallest t ∈ [tmin, tmax]
// with at(t) on the boundary of the closed solid — the picking answer. A component that starts
// inside the solid hits where it leaves; one wholly inside misses. Touching counts (a tangent
// component hits at the point of contact, to rounding). The normal is the OUTWARD unit normal of
// the surface at the hit, whichever side the component comes from (the normalised gradient of the
// implicit function that is negative inside). Where the surface has no normal the piece that gave
// the hit decides: on a rim the piece whose bound is active (the side when both are), at the
// cone's apex −axis, on the axis of a spindle torus ±axis by the side of the centre plane, on a
// zero-radius cylinder crossed sideways the direction facing the component.
//
// Test and find agree exactly: the test is find(...).has_value() (no cheaper decision exists).
// All three are computed in double, also for float input (converted exactly; t is rounded and
// clamped into [tmin, tmax] on the way out).
//
// Degenerate inputs: a non-finite origin or direction, a NaN or empty interval (tmin > tmax) and a
// zero direction give no hit (infinite interval ends are the line's and the ray's); empty solids
// and a zero axis (see quadrics.h) are never hit. A direction along the cylinder's axis makes its
// side quadratic a constant (inside for all t or none), one along a cone's generator makes the
// cone's linear; both are solved as such, as is a direction orthogonal to the axis for the caps'
// slab.
#pragma once

#include <optional>

#include "tessera/core/vec.h"
#include "tessera/geometry/intersect_linear.h"
#include "tessera/geometry/quadrics.h"

namespace tessera {

template <typename T>
struct SurfaceHit {
  T t;             // parameter on the component, in [tmin, tmax]
  Vec3<T> point;   // at(t)
  Vec3<T> normal;  // outward unit normal of the surface at point
};

// Cylinder: the chord of the convex solid along the whole line is the infinite cylinder's
// interval (a quadratic, solved from the closest approach to the axis like the sphere) clipped
// to the slab of the caps; its ends are the only surface points on the line.
template <typename T>
bool testIntersection(const LinearT<T>& l, const CylinderT<T>& c);
template <typename T>
std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>& l, const CylinderT<T>& c);

// Cone: the chord of the convex solid is the double cone's quadratic set restricted to the
// nappe w ≥ 0, clipped to the slab 0 ≤ w ≤ height; its ends are the surface points.
template <typename T>
bool testIntersection(const LinearT<T>& l, const ConeT<T>& c);
template <typename T>
std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>& l, const ConeT<T>& c);

// Torus: the first root of the quartic on the chord of the bounding sphere (radius R + r),
// isolated by its derivatives (the roots of p'' in closed form bracket those of p', which
// bracket those of p) and each refined by safeguarded Newton, the hit polished by Newton on the
// distance to the centre circle; a local minimum of p within rounding of 0 is a tangent touch.
template <typename T>
bool testIntersection(const LinearT<T>& l, const TorusT<T>& t);
template <typename T>
std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>& l, const TorusT<T>& t);

}  // namespace tessera
