// Rectangle swept spheres (RSS): the set of points within `radius` of a rectangle — the
// bounding volume for distance queries between bounding-volume trees (seed 002 §10 builds the
// trees of boxes; for the minimum distance between two trees, a flat node is bounded much more
// tightly by the distance between two rectangles than by the gap between two boxes, whose
// corners and edges stick out in every direction but the one of closest approach).
//
// An RSS shares its frame with the node's oriented box: the rectangle lies in the plane of the
// box's first two axes through its centre, the third axis is its normal. The distance between
// two RSS is the distance between their rectangles less both radii: exact for the swept
// shapes, and a lower bound for anything they hold.
#pragma once

#include <span>

#include "tessera/core/mat.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/obb.h"

namespace tessera {

template <typename T>
struct RssT {
  Vec3<T> center{};
  Vec3<T> axis[3]{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // orthonormal; axis[2] is the normal
  T length[2]{0, 0};                                 // half-lengths along axis[0], axis[1]
  T radius = 0;
};

using Rss = RssT<float>;
using Rssd = RssT<double>;

// The RSS in the frame of `box` that holds `points` (which the box holds): its rectangle in
// the box's mid-plane, its radius the box's extent along the normal, each rectangle end
// pulled in from the box's side as far as the sphere's cap still covers the points (so the
// rectangle's centre may move off the box's). Every point lies within the RSS (to
// rounding). An empty box gives a zero RSS at the origin.
Rssd fitRss(const Obbd& box, std::span<const Vec3d> points);

// The squared distance between two rectangles (the RSS with radius 0): 0 when they touch or
// cross. Exact in real arithmetic (the minimum over the 16 edge pairs, the 8 corners against
// the other rectangle, and the edges crossing the other's face); in floating point, within a
// few ulps of the sizes involved.
template <typename T>
T rectangleDistanceSquared(const RssT<T>& a, const RssT<T>& b);
// The same for rectangles given in a's frame: a = [−a0, a0] × [−a1, a1] × {0}; b centred at c
// with half-lengths b0, b1 along the first two columns of r (r[i][j] = a.axis[i] · b.axis[j])
// and its normal the third — for callers that already hold the relative frame.
template <typename T>
T rectangleDistanceSquared(T a0, T a1, const Mat3<T>& r, const Vec3<T>& c, T b0, T b1);

// A lower bound on the distance between any point held by a and any point held by b: the
// rectangles' distance less both radii, never negative, and rounded down by a relative 4096ε
// (1e-12 in double) of the shapes' sizes and positions so that rounding in its evaluation can never
// make it exceed the truth.
template <typename T>
T distanceLowerBound(const RssT<T>& a, const RssT<T>& b);
// The same from a rectangle distance already computed; `scale` is the sum of the sizes and of
// the centres' distances from the origin.
template <typename T>
T distanceLowerBound(T rectangle_squared, T radius_a, T radius_b, T scale);

}  // namespace tessera
