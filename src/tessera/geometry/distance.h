// Distance queries between points, segments, triangles and boxes — the "find" half of
// seed 002 §8 (test vs find queries; line–sphere decided by a centre distance) and the
// segment/triangle building blocks of §11's contact sets (SegSegIntersection,
// SegTriIntersection, CoplanarTriTriIntersection reduce to the closest-pair queries here when
// the objects touch). The formulations follow Eberly's distance methods for the same pairs
// (minimise a convex quadratic over a product of parameter domains, split by the face of the
// domain the minimiser lies on); the derivations and the degenerate cases are in distance.cpp.
//
// Every query returns the squared and plain distance and a witness pair realising it:
// |closest[0] − closest[1]| = distance, closest[0] on the first object, closest[1] on the
// second. Degenerate inputs are answered, not rejected:
//   - a zero-length segment is its point;
//   - (nearly) parallel segments: among the minimising pairs the one with the smallest
//     parameter on the first segment is returned;
//   - a zero-area triangle is the union of its edges (a segment or a point);
//   - intersecting segment/triangle and triangle/triangle pairs give distance 0 with
//     closest[0] == closest[1], a point of the intersection;
//   - an empty box (a negative extent, or min > max for an AABB) is infinitely far:
//     distance = +∞;
//   - a flat box (a zero extent) is its rectangle, segment or point;
//   - a segment that meets a box gives distance 0 with closest[0] == closest[1], the midpoint of
//     the part of the segment inside the box.
// Accuracy: distances are within a small multiple of ε·L (L the size of the configuration),
// including nearly parallel segments, whose witnesses may slide along the common direction
// (they are ill-defined there) without changing the distance beyond that bound.
#pragma once

#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/obb.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/triangle.h"

namespace tessera {

template <typename T>
struct DistanceResult {
  T distance = 0;  // |closest[0] − closest[1]|
  T squared = 0;   // distance²
  // closest[0] lies on the first argument, closest[1] on the second.
  Vec3<T> closest[2]{};
  // Segment parameters: param[i] = s ∈ [0, 1] with closest[i] = segment.at(s) when argument i
  // is a segment; 0 otherwise.
  T param[2] = {0, 0};
  // Barycentrics (b0, b1, b2) of closest[1] on the second argument when it is a triangle:
  // closest[1] = b0·v[0] + b1·v[1] + b2·v[2], bi ∈ [0, 1], b0 + b1 + b2 = 1. Zero otherwise.
  Vec3<T> bary{};
  // Barycentrics of closest[0] on the first argument when it is a triangle (triangle–triangle
  // only). Zero otherwise.
  Vec3<T> baryFirst{};
};

// O(1). Closest point of a triangle to a point (closest[0] = point).
template <typename T>
DistanceResult<T> distance(const Vec3<T>& point, const TriangleT<T>& tri);

// O(1). param[0] = s on a, param[1] = t on b.
template <typename T>
DistanceResult<T> distance(const SegmentT<T>& a, const SegmentT<T>& b);

// O(1). param[0] = s on the segment, bary on the triangle.
template <typename T>
DistanceResult<T> distance(const SegmentT<T>& s, const TriangleT<T>& tri);

// O(1): six edge–triangle queries. baryFirst on a, bary on b.
template <typename T>
DistanceResult<T> distance(const TriangleT<T>& a, const TriangleT<T>& b);

// O(1). Closest point of the solid box (closest[0] = point; 0 inside the box).
template <typename T>
DistanceResult<T> distance(const Vec3<T>& point, const ObbT<T>& box);

// O(1). Closest point of the solid axis-aligned box: the point clamped into [min, max].
template <typename T>
DistanceResult<T> distance(const Vec3<T>& point, const AabbT<T>& box);

// O(1): a slab clip, else 2 endpoint–box and 12 segment–edge queries. param[0] = s on the
// segment; closest[1] in the solid box.
template <typename T>
DistanceResult<T> distance(const SegmentT<T>& s, const ObbT<T>& box);

// The segment–OBB query on ObbT::fromAabb(box).
template <typename T>
DistanceResult<T> distance(const SegmentT<T>& s, const AabbT<T>& box);

}  // namespace tessera
