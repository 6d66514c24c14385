// See rss.h.
//
// Rectangle–rectangle distance. Take a closest pair (x, y) of two disjoint rectangles A and B.
//   - If both are interior face points, x − y is normal to both faces: the planes are parallel,
//     and sliding x and y together in the plane keeps |x − y| until one reaches an edge.
//   - If x is on an edge of A and y is interior to B's face, the distance from the edge to B's
//     plane is linear along the edge, so it is smallest at an end (a corner of A against B), or
//     constant (the edge parallel to the plane: a corner also realises it); a crossing of B's
//     plane would be inside B (an intersection) or outside it (then y is on an edge of B).
// So for disjoint rectangles the distance is the least of the 16 edge–edge distances and the
// 8 corner–rectangle distances. When they intersect without being coplanar, an end of their
// common segment lies on an edge of one rectangle inside the other: that edge crosses the
// other's face (found by the sign change of its corners' heights), touches it at a corner
// (a corner–rectangle distance of 0) or lies in its plane, crossing its boundary (an edge–edge
// distance of 0); coplanar overlaps are covered by the edge–edge and corner candidates too.
#include "tessera/geometry/rss.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera {
namespace {

template <typename T>
inline T clamp01(T x) {
  return x < T(0) ? T(0) : (x > T(1) ? T(1) : x);
}

// Squared sine below which two edge directions count as parallel (sinθ ≤ 16ε).
template <typename T>
constexpr T kParallelSin2 =
    T(256) * std::numeric_limits<T>::epsilon() * std::numeric_limits<T>::epsilon();

// Squared distance between the segments p + s·d1 and q + t·d2, s, t ∈ [0, 1]. The critical
// point's s comes from the cross-product form s = n·(d2 × r) / |n|² (n = d1 × d2, r = p − q),
// accurate to ~ε/sinθ where a·e − b² would give ~ε/sin²θ; t is then the best t for that s,
// and a clamped t gets the best s for its end. Parallel edges start from s = 0, which for
// parallel lines reaches a minimiser by the same two clamped steps; a zero-length second edge
// is a point and gets the best s directly.
template <typename T>
inline T segmentDistanceSquared(const Vec3<T>& p, const Vec3<T>& d1, const Vec3<T>& q,
                                const Vec3<T>& d2) {
  const Vec3<T> r = p - q;
  const T a = dot(d1, d1), e = dot(d2, d2), b = dot(d1, d2), c = dot(d1, r), f = dot(d2, r);
  const Vec3<T> n = cross(d1, d2);
  const T nn = dot(n, n);
  if (!(e > T(0))) {  // the second is a point: the best s for it
    const T s = a > T(0) ? clamp01(-c / a) : T(0);
    return lengthSquared(r + d1 * s);
  }
  T s = T(0);
  if (nn > kParallelSin2<T> * a * e) s = clamp01(dot(n, cross(d2, r)) / nn);
  T t = (b * s + f) / e;
  if (t < T(0)) {
    t = T(0);
    s = a > T(0) ? clamp01(-c / a) : T(0);
  } else if (t > T(1)) {
    t = T(1);
    s = a > T(0) ? clamp01((b - c) / a) : T(0);
  }
  return lengthSquared(r + d1 * s - d2 * t);
}

// Squared distance from a point in a rectangle's frame to the rectangle [−l0, l0] × [−l1, l1].
template <typename T>
inline T pointRectangleSquared(const Vec3<T>& x, T l0, T l1) {
  const T dx = std::max(T(0), std::abs(x.x) - l0), dy = std::max(T(0), std::abs(x.y) - l1);
  return dx * dx + dy * dy + x.z * x.z;
}

// Does the edge x → y (in a rectangle's frame) cross the rectangle's face strictly through its
// plane?
template <typename T>
inline bool crossesFace(const Vec3<T>& x, const Vec3<T>& y, T l0, T l1) {
  if (!((x.z > T(0) && y.z < T(0)) || (x.z < T(0) && y.z > T(0)))) return false;
  const T s = x.z / (x.z - y.z);
  return std::abs(x.x + (y.x - x.x) * s) <= l0 && std::abs(x.y + (y.y - x.y) * s) <= l1;
}

// Corner k of a rectangle in its own frame, counter-clockwise from (−l0, −l1).
template <typename T>
inline Vec3<T> corner(int k, T l0, T l1) {
  return {(k == 1 || k == 2) ? l0 : -l0, k >= 2 ? l1 : -l1, T(0)};
}

// Which edge of a rectangle [−l0, l0] × [−l1, l1] (edge k from corner k to corner k + 1) holds
// its point of a closest pair with the convex hull of `other` (four points in its frame): that
// edge when the hull lies beyond its line, the corner when beyond two lines, else any (−1).
struct ClosestEdges {
  int edge = -1;
  int corner = -1;
};
template <typename T>
inline ClosestEdges closestEdges(const Vec3<T> other[4], T l0, T l1) {
  bool xp = true, xm = true, yp = true, ym = true;
  for (int k = 0; k < 4; ++k) {
    xp &= other[k].x >= l0, xm &= other[k].x <= -l0;
    yp &= other[k].y >= l1, ym &= other[k].y <= -l1;
  }
  ClosestEdges e;
  const int sx = xp ? 1 : (xm ? -1 : 0), sy = yp ? 1 : (ym ? -1 : 0);
  if (sx != 0 && sy != 0) {
    e.corner = sy < 0 ? (sx < 0 ? 0 : 1) : (sx > 0 ? 2 : 3);
  } else if (sx != 0) {
    e.edge = sx > 0 ? 1 : 3;
  } else if (sy != 0) {
    e.edge = sy > 0 ? 2 : 0;
  }
  return e;
}

// The relative margin of distanceLowerBound: 4096ε, about 1e-12 in double.
template <typename T>
constexpr T kMargin = T(4096) * std::numeric_limits<T>::epsilon();

}  // namespace

Rssd fitRss(const Obbd& box, std::span<const Vec3d> points) {
  Rssd rss;
  for (int i = 0; i < 3; ++i) rss.axis[i] = box.axis[i];
  if (box.isEmpty()) return rss;
  rss.radius = box.extent.z;
  // A point at height z above the rectangle's plane is covered by the swept sphere while its
  // in-plane overhang (dx, dy) has dx² + dy² ≤ r² − z²; dx, dy ≤ cap = √((r² − z²) / 2) is
  // enough. So along each axis the rectangle must reach from max(x − cap) down to min(x + cap)
  // over the points (when that range is empty, any place in it is covered: a zero length at
  // its middle). The cap is at most r/√2, so the ends start from the box's less r/√2 and only
  // points beyond them are looked at.
  const double max_cap = rss.radius * std::sqrt(0.5);
  double hi[2] = {box.extent.x - max_cap, box.extent.y - max_cap};
  double lo[2] = {-hi[0], -hi[1]};
  for (const Vec3d& p : points) {
    const Vec3d d = p - box.center;
    const double x[2] = {dot(box.axis[0], d), dot(box.axis[1], d)};
    if (x[0] <= hi[0] && x[0] >= lo[0] && x[1] <= hi[1] && x[1] >= lo[1]) continue;
    const double z = dot(box.axis[2], d);
    const double cap = std::sqrt(std::max(0.0, (rss.radius * rss.radius - z * z) * 0.5));
    for (int i = 0; i < 2; ++i) {
      hi[i] = std::max(hi[i], x[i] - cap);
      lo[i] = std::min(lo[i], x[i] + cap);
    }
  }
  Vec3d offset{0, 0, 0};
  for (int i = 0; i < 2; ++i) {
    offset[i] = 0.5 * (hi[i] + lo[i]);
    rss.length[i] = std::max(0.0, 0.5 * (hi[i] - lo[i]));
  }
  rss.center = box.toWorld(offset);
  return rss;
}

template <typename T>
T rectangleDistanceSquared(T a0, T a1, const Mat3<T>& r, const Vec3<T>& c, T b0, T b1) {
  // Corners of b in a's frame (q) and corners of a in b's frame (p), both counter-clockwise.
  // Edge k of a runs from its corner k to corner k + 1; likewise for b. When all of b lies
  // beyond the line of one of a's edges (all its corners at x ≥ a0, say), a's point of a
  // closest pair is on that edge, since moving any other point of a towards the line brings it
  // closer to every point of b; beyond two lines, it is their corner. The same holds for b.
  // The cheapest case that applies is taken; the general one is the least of all candidates.
  const Vec3<T> u0 = r.column(0), u1 = r.column(1), u2 = r.column(2);
  auto inB = [&](const Vec3<T>& x) {
    const Vec3<T> w = x - c;
    return Vec3<T>{dot(w, u0), dot(w, u1), dot(w, u2)};
  };
  Vec3<T> q[4], p[4];
  for (int k = 0; k < 4; ++k) {
    const Vec3<T> kb = corner(k, b0, b1);
    q[k] = c + u0 * kb.x + u1 * kb.y;
  }
  const ClosestEdges edges_a = closestEdges(q, a0, a1);
  if (edges_a.corner >= 0)
    return pointRectangleSquared(inB(corner(edges_a.corner, a0, a1)), b0, b1);
  for (int k = 0; k < 4; ++k) p[k] = inB(corner(k, a0, a1));
  const ClosestEdges edges_b = closestEdges(p, b0, b1);
  if (edges_b.corner >= 0) return pointRectangleSquared(q[edges_b.corner], a0, a1);
  auto edgePair = [&](int k, int j) {
    const Vec3<T> pa = corner(k, a0, a1);
    return segmentDistanceSquared(pa, corner((k + 1) % 4, a0, a1) - pa, q[j],
                                  q[(j + 1) % 4] - q[j]);
  };
  if (edges_a.edge >= 0 && edges_b.edge >= 0) return edgePair(edges_a.edge, edges_b.edge);
  // One edge of a against all of b (a segment against a rectangle): its ends against b, its
  // crossing of b's face, and b's edges.
  if (edges_a.edge >= 0) {
    const int k = edges_a.edge, k1 = (k + 1) % 4;
    if (crossesFace(p[k], p[k1], b0, b1)) return T(0);
    T best = std::min(pointRectangleSquared(p[k], b0, b1), pointRectangleSquared(p[k1], b0, b1));
    for (int j = 0; j < 4; ++j) best = std::min(best, edgePair(k, j));
    return best;
  }
  if (edges_b.edge >= 0) {
    const int j = edges_b.edge, j1 = (j + 1) % 4;
    if (crossesFace(q[j], q[j1], a0, a1)) return T(0);
    T best = std::min(pointRectangleSquared(q[j], a0, a1), pointRectangleSquared(q[j1], a0, a1));
    for (int k = 0; k < 4; ++k) best = std::min(best, edgePair(k, j));
    return best;
  }
  T best = std::numeric_limits<T>::infinity();
  for (int k = 0; k < 4; ++k) {
    best = std::min(best, pointRectangleSquared(q[k], a0, a1));
    best = std::min(best, pointRectangleSquared(p[k], b0, b1));
  }
  if (best == T(0)) return best;
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    if (crossesFace(q[k], q[j], a0, a1) || crossesFace(p[k], p[j], b0, b1)) return T(0);
  }
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j) best = std::min(best, edgePair(k, j));
  return best;
}

template <typename T>
T rectangleDistanceSquared(const RssT<T>& a, const RssT<T>& b) {
  const Vec3<T> d = b.center - a.center;
  Mat3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = dot(a.axis[i], b.axis[j]);
  return rectangleDistanceSquared(a.length[0], a.length[1], r,
                                  {dot(a.axis[0], d), dot(a.axis[1], d), dot(a.axis[2], d)},
                                  b.length[0], b.length[1]);
}

template <typename T>
T distanceLowerBound(T rectangle_squared, T radius_a, T radius_b, T scale) {
  return std::max(T(0), std::sqrt(rectangle_squared) - radius_a - radius_b - kMargin<T> * scale);
}

template <typename T>
T distanceLowerBound(const RssT<T>& a, const RssT<T>& b) {
  const T scale = length(a.center) + length(b.center) + a.length[0] + a.length[1] + b.length[0] +
                  b.length[1] + a.radius + b.radius;
  return distanceLowerBound(rectangleDistanceSquared(a, b), a.radius, b.radius, scale);
}

template float rectangleDistanceSquared(float, float, const Mat3<float>&, const Vec3<float>&, float,
                                        float);
template double rectangleDistanceSquared(double, double, const Mat3<double>&, const Vec3<double>&,
                                         double, double);
template float rectangleDistanceSquared(const Rss&, const Rss&);
template double rectangleDistanceSquared(const Rssd&, const Rssd&);
template float distanceLowerBound(float, float, float, float);
template double distanceLowerBound(double, double, double, double);
template float distanceLowerBound(const Rss&, const Rss&);
template double distanceLowerBound(const Rssd&, const Rssd&);

}  // namespace tessera
