// Distance queries — seed 002 §8 (find queries) and §11 (segment/triangle contact pieces); see
// distance.h for the contract. Each pair has one core routine below; the public overloads are
// thin wrappers, and the bigger pairs are built from the smaller ones (segment–triangle from
// point–triangle and segment–segment, triangle–triangle from segment–triangle, segment–box from
// point–box and segment–segment).
//
// Common frame: every query minimises the squared distance between two affinely parametrised
// convex sets, F(x, y) = |X(x) − Y(y)|², a convex quadratic over a product of intervals and
// simplices. Its minimiser is either the unconstrained critical point (when it lies inside the
// domain) or lies on a face of the domain, so each routine computes the interior candidate when
// it is well conditioned and otherwise takes the minimum over lower-dimensional faces, each of
// which is an exact, clamped 1D problem. Distances are always recomputed from the returned
// witness points, so the witnesses realise the distance by construction.
#include "tessera/geometry/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tessera/geometry/intersect_linear.h"

namespace tessera {
namespace {

template <typename T>
T clamp01(T x) {
  return x < T(0) ? T(0) : (x > T(1) ? T(1) : x);
}

// Squared sine below which two segment directions count as parallel: sinθ ≤ 16ε. Below that
// the 2×2 solve for the critical point loses all its digits; above it the solve is accurate
// enough (see segmentSegment).
template <typename T>
constexpr T kParallelSin2 =
    T(256) * std::numeric_limits<T>::epsilon() * std::numeric_limits<T>::epsilon();
// Squared flatness (height over the longest edge, h/l) below which a triangle is a sliver:
// h/l ≤ 4√ε.
template <typename T>
constexpr T kSliverFlatness2 = T(16) * std::numeric_limits<T>::epsilon();

template <typename T>
Vec3<T> pointOn(const Vec3<T>& p0, const Vec3<T>& p1, T s) {
  // Exact endpoints for s ∈ {0, 1}, so touching endpoints give exactly 0.
  return s == T(1) ? p1 : p0 + (p1 - p0) * s;
}

// Parameter u ∈ [0, 1] of the point of p0 + u·d closest to x. The convex quadratic
// |p0 + u·d − x|² has its minimum at u* = (x − p0)·d / d·d; clamping u* to [0, 1] is exact for
// a 1D convex function. A zero-length segment is its point: u = 0.
template <typename T>
T closestParam(const Vec3<T>& x, const Vec3<T>& p0, const Vec3<T>& p1) {
  const Vec3<T> d = p1 - p0;
  const T dd = dot(d, d);
  if (!(dd > T(0))) return T(0);
  return clamp01(dot(x - p0, d) / dd);
}

template <typename T>
void setDistanceFromWitnesses(DistanceResult<T>& r) {
  r.squared = lengthSquared(r.closest[0] - r.closest[1]);
  r.distance = std::sqrt(r.squared);
}

// ---------------------------------------------------------------------------------------------
// Segment–segment. F(s, t) = |r + s·d1 − t·d2|², r = a.p0 − b.p0, d1 = a.p1 − a.p0,
// d2 = b.p1 − b.p0. With a = d1·d1, b = d1·d2, e = d2·d2, c = d1·r, f = d2·r the gradient
// vanishes where
//     [ a  −b ] [s]   [−c]          s = (b·f − c·e) / (a·e − b²),
//     [ b  −e ] [t] = [−f]   ⇒      t = (a·f − b·c) / (a·e − b²).
// By the Binet–Cauchy identity (p×q)·(u×v) = (p·u)(q·v) − (p·v)(q·u), with n = d1 × d2:
//     a·e − b² = |n|²,   b·f − c·e = n·(d2 × r),   a·f − b·c = n·(d1 × r),
// which we evaluate instead: the cross product keeps the determinant's relative error at
// ~ε/sinθ instead of the ~ε/sin²θ of the cancelling difference a·e − b². The numerator
// n·(d2 × r) only sees the part of r across the line of b within the common plane, which is
// ≤ sinθ·L whenever the critical point lies inside the square; so s is off by ~ε/sinθ, and
// because F grows along the flat (common) direction only at the rate sinθ·L·|Δs|, the distance
// is off by ~ε·L however small θ is — down to the parallel threshold sinθ ≤ 16ε. That holds
// only for errors along the valley (Δs·|d1| = Δt·|d2|): t is therefore not taken from its own
// formula, whose error is independent of s's and would cross the valley (costing distance
// linearly), but from projecting a(s) onto the line of b.
//   - Not parallel and (s, t) ∈ [0, 1]²: the critical point is the minimiser.
//   - Not parallel, critical point outside: F is strictly convex, its minimum over the square
//     lies on the boundary; each of the four edges (s = 0, s = 1, t = 0, t = 1) is a clamped 1D
//     problem (point–segment), and we take the smallest of the four.
//   - Parallel (|n|² ≤ kParallelSin2·a·e, including zero-length segments where a·e = 0):
//     F depends on s and t only through the offset along the common direction, so the
//     minimisers form a segment of the (s, t) plane. We take s = 0, t = the best t for
//     a.p0, then s = the best s for b(t). If a.p0 projects inside b this pair is a minimiser
//     with s = 0; otherwise b(t) is the end of b nearest to a.p0, which is the point of the
//     overlap of the two parameter intervals nearest to a.p0 (or the nearest end if they do
//     not overlap), and s is then the smallest minimising parameter. A zero-length a gives
//     s = 0 and the best t; a zero-length b gives t = 0 and the best s.
// Nearly parallel segments inside the threshold get the same construction; its distance error
// is bounded by the drift of the lines across the segments, ~sinθ·L ≤ 16ε·L.
template <typename T>
DistanceResult<T> segmentSegment(const SegmentT<T>& sa, const SegmentT<T>& sb) {
  const Vec3<T> d1 = sa.p1 - sa.p0, d2 = sb.p1 - sb.p0, r = sa.p0 - sb.p0;
  const T a = dot(d1, d1), e = dot(d2, d2);
  const Vec3<T> n = cross(d1, d2);
  const T nn = dot(n, n);

  // Candidates compare by their squared distance; the square root is taken once.
  DistanceResult<T> best;
  auto take = [&](T s, T t, bool first) {
    const Vec3<T> x = pointOn(sa.p0, sa.p1, s), y = pointOn(sb.p0, sb.p1, t);
    const T squared = lengthSquared(x - y);
    if (!first && !(squared < best.squared)) return;
    best.param[0] = s;
    best.param[1] = t;
    best.closest[0] = x;
    best.closest[1] = y;
    best.squared = squared;
  };
  auto done = [&] {
    best.distance = std::sqrt(best.squared);
    return best;
  };

  if (nn <= kParallelSin2<T> * a * e) {
    const T t = closestParam(sa.p0, sb.p0, sb.p1);
    const T s = closestParam(pointOn(sb.p0, sb.p1, t), sa.p0, sa.p1);
    take(s, t, true);
    return done();
  }
  const T s = dot(n, cross(d2, r)) / nn;
  if (s >= T(0) && s <= T(1)) {
    const T t = dot(pointOn(sa.p0, sa.p1, s) - sb.p0, d2) / e;
    if (t >= T(0) && t <= T(1)) {
      take(s, t, true);
      return done();
    }
  }
  take(T(0), closestParam(sa.p0, sb.p0, sb.p1), true);
  take(T(1), closestParam(sa.p1, sb.p0, sb.p1), false);
  take(closestParam(sb.p0, sa.p0, sa.p1), T(0), false);
  take(closestParam(sb.p1, sa.p0, sa.p1), T(1), false);
  return done();
}

// ---------------------------------------------------------------------------------------------
// Triangle set-up shared by the triangle queries. e1 = v1 − v0, e2 = v2 − v0, n = e1 × e2.
// For any x, with w = x − v0, the barycentrics of x's projection onto the plane are
//     b1 = (w × e2)·n / |n|²,   b2 = (e1 × w)·n / |n|²,   b0 = 1 − b1 − b2:
// writing w = b1·e1 + b2·e2 + h·n̂, the h·n̂ part drops out of both triple products.
// |n| = l·h with l the longest edge and h the height over it, so |n|² ≤ kSliverFlatness2·l⁴
// means h/l ≤ 4√ε: such a sliver has a poorly defined plane (its normal is a cross product of
// nearly parallel edges), and its face is then only a candidate next to the edges rather than a
// final answer. A zero-area triangle (|n| = 0) has no face at all and is the union of its three
// edges.
template <typename T>
struct TriangleFrame {
  Vec3<T> e1, e2, n;
  T nn;
  bool hasFace;  // |n| > 0
  bool sliver;   // face not trusted on its own (includes zero area)
};

template <typename T>
TriangleFrame<T> frameOf(const TriangleT<T>& tri) {
  TriangleFrame<T> f;
  f.e1 = tri.v[1] - tri.v[0];
  f.e2 = tri.v[2] - tri.v[0];
  f.n = cross(f.e1, f.e2);
  f.nn = dot(f.n, f.n);
  const T l = std::max({dot(f.e1, f.e1), dot(f.e2, f.e2), lengthSquared(tri.v[2] - tri.v[1])});
  f.hasFace = f.nn > T(0);
  f.sliver = f.nn <= kSliverFlatness2<T> * l * l;
  return f;
}

template <typename T>
Vec3<T> planeBarycentrics(const TriangleT<T>& tri, const TriangleFrame<T>& f, const Vec3<T>& x) {
  const Vec3<T> w = x - tri.v[0];
  const T b1 = dot(cross(w, f.e2), f.n) / f.nn;
  const T b2 = dot(cross(f.e1, w), f.n) / f.nn;
  return {T(1) - b1 - b2, b1, b2};
}

template <typename T>
bool inside(const Vec3<T>& b) {
  return b.x >= T(0) && b.y >= T(0) && b.z >= T(0);
}

template <typename T>
struct TrianglePoint {
  Vec3<T> point, bary;
  T squared;  // to the query point
};

// Point–triangle. The closest point of the triangle to p is the closest point to p's projection
// p′ onto the plane. If p′ is inside (all barycentrics ≥ 0) it is the answer; otherwise the
// minimiser lies on the boundary, i.e. on one of the three edges, each a clamped point–segment
// problem; we take the smallest. Slivers evaluate the face (when p′ is inside) and the edges and
// keep the best; zero-area triangles are their edges (a segment, or a point when all coincide).
template <typename T>
TrianglePoint<T> pointTriangle(const Vec3<T>& p, const TriangleT<T>& tri,
                               const TriangleFrame<T>& f) {
  TrianglePoint<T> best;
  best.squared = std::numeric_limits<T>::infinity();
  if (f.hasFace) {
    const Vec3<T> b = planeBarycentrics(tri, f, p);
    if (inside(b)) {
      best.bary = b;
      best.point = tri.at(b.y, b.z);
      best.squared = lengthSquared(p - best.point);
      if (!f.sliver) return best;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const T u = closestParam(p, tri.v[i], tri.v[j]);
    const Vec3<T> x = pointOn(tri.v[i], tri.v[j], u);
    const T d2 = lengthSquared(p - x);
    if (d2 < best.squared) {
      best.point = x;
      best.squared = d2;
      best.bary = {};
      best.bary[i] = T(1) - u;
      best.bary[j] = u;
    }
  }
  return best;
}

// Segment–triangle. F(s, b) = |seg(s) − tri(b)|² over [0, 1] × simplex. A minimiser with s in
// (0, 1) and b in the open face either has F = 0 (the segment crosses the face) or, with F > 0,
// seg(s) − tri(b) is orthogonal to the face and to the segment: the segment is parallel to the
// plane, and sliding both points along the segment direction keeps F constant until the segment
// point reaches an endpoint or the triangle point reaches an edge. So the distance is
//     0                                          if the segment crosses the face,
//     min(endpoint–triangle ×2, segment–edge ×3) otherwise.
// The crossing is found from the signed heights h0, h1 of the endpoints (h = (p − v0)·n): a
// strict sign change gives the plane point at s = h0 / (h0 − h1), inside the triangle if its
// barycentrics are ≥ 0. Touching configurations (an endpoint on the face, a segment in the
// plane) need no crossing test — they are covered by the candidates with distance 0. For a
// sliver the crossing point is only a candidate (its triangle witness is recomputed from the
// barycentrics), since its plane is too ill-defined to declare a hit on its own.
template <typename T>
DistanceResult<T> segmentTriangle(const SegmentT<T>& seg, const TriangleT<T>& tri) {
  const TriangleFrame<T> f = frameOf(tri);
  DistanceResult<T> best;
  bool have = false;
  auto take = [&](const DistanceResult<T>& c) {
    if (!have || c.squared < best.squared) best = c;
    have = true;
  };

  if (f.hasFace) {
    const T h0 = dot(seg.p0 - tri.v[0], f.n), h1 = dot(seg.p1 - tri.v[0], f.n);
    if ((h0 > T(0) && h1 < T(0)) || (h0 < T(0) && h1 > T(0))) {
      const T s = clamp01(h0 / (h0 - h1));
      const Vec3<T> x = pointOn(seg.p0, seg.p1, s);
      const Vec3<T> b = planeBarycentrics(tri, f, x);
      if (inside(b)) {
        DistanceResult<T> c;
        c.param[0] = s;
        c.bary = b;
        c.closest[0] = x;
        if (!f.sliver) {
          c.closest[1] = x;  // distance and squared stay exactly 0
          return c;
        }
        c.closest[1] = tri.at(b.y, b.z);
        setDistanceFromWitnesses(c);
        take(c);
      }
    }
  }
  for (int k = 0; k < 2; ++k) {
    const Vec3<T>& p = k == 0 ? seg.p0 : seg.p1;
    const TrianglePoint<T> tp = pointTriangle(p, tri, f);
    DistanceResult<T> c;
    c.param[0] = T(k);
    c.closest[0] = p;
    c.closest[1] = tp.point;
    c.bary = tp.bary;
    setDistanceFromWitnesses(c);
    take(c);
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const DistanceResult<T> ss = segmentSegment(seg, SegmentT<T>{tri.v[i], tri.v[j]});
    DistanceResult<T> c = ss;
    c.param[1] = T(0);
    c.bary = {};
    c.bary[i] = T(1) - ss.param[1];
    c.bary[j] = ss.param[1];
    take(c);
  }
  return best;
}

// Triangle–triangle. A closest pair of two disjoint triangles has a point on an edge of one of
// them: if both were interior face points, x − y would be normal to both faces, the planes
// parallel, and sliding x and y together keeps |x − y| until one reaches an edge. The distance
// from an edge to the other triangle is, by the segment–triangle argument above, that of an
// end point to the triangle or of the edge to one of its edges, unless the edge crosses the
// face; and an end point's distance is that of its projection when it falls inside the face,
// else that to an edge. So the distance is the least of
//   - 0, when an edge of one crosses the face of the other (tried first) (their intersection, if
//   any, has an
//     extreme point on an edge of one lying in the other: a crossing, or a touch that a vertex
//     or edge candidate below finds at distance 0 — this covers coplanar overlaps too);
//   - the 9 edge–edge distances;
//   - the 6 vertex–face distances, for vertices projecting inside the other face.
// Candidates compare by squared distance; the square root is taken once. Slivers (and
// zero-area triangles, which have no face) are handled as in segment–triangle: a sliver's
// face only gives candidates, never a final 0 on its own.
template <typename T>
DistanceResult<T> triangleTriangle(const TriangleT<T>& ta, const TriangleT<T>& tb) {
  const TriangleT<T>* tri[2] = {&ta, &tb};
  const TriangleFrame<T> frame[2] = {frameOf(ta), frameOf(tb)};
  DistanceResult<T> best;
  best.squared = std::numeric_limits<T>::infinity();
  // A candidate pair: x on tri[side] with barycentrics bx, y on the other with by.
  auto take = [&](int side, const Vec3<T>& x, const Vec3<T>& bx, const Vec3<T>& y,
                  const Vec3<T>& by) {
    const T squared = lengthSquared(x - y);
    if (!(squared < best.squared)) return;
    best.squared = squared;
    best.closest[side] = x;
    best.closest[1 - side] = y;
    (side == 0 ? best.baryFirst : best.bary) = bx;
    (side == 0 ? best.bary : best.baryFirst) = by;
  };
  auto edgeBary = [](int i, int j, T s) {
    Vec3<T> b{};
    b[i] = T(1) - s;
    b[j] = s;
    return b;
  };
  for (int side = 0; side < 2; ++side) {
    const TriangleT<T>& x = *tri[side];
    const TriangleT<T>& y = *tri[1 - side];
    const TriangleFrame<T>& fy = frame[1 - side];
    if (!fy.hasFace) continue;
    T h[3];
    for (int k = 0; k < 3; ++k) h[k] = dot(x.v[k] - y.v[0], fy.n);
    // Edges of x crossing y's face.
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (!((h[i] > T(0) && h[j] < T(0)) || (h[i] < T(0) && h[j] > T(0)))) continue;
      const T s = clamp01(h[i] / (h[i] - h[j]));
      const Vec3<T> p = pointOn(x.v[i], x.v[j], s);
      const Vec3<T> b = planeBarycentrics(y, fy, p);
      if (!inside(b)) continue;
      if (!fy.sliver) {
        best.squared = T(0);
        best.closest[0] = best.closest[1] = p;
        (side == 0 ? best.baryFirst : best.bary) = edgeBary(i, j, s);
        (side == 0 ? best.bary : best.baryFirst) = b;
        best.distance = T(0);
        return best;
      }
      take(side, p, edgeBary(i, j, s), y.at(b.y, b.z), b);
    }
  }
  // Edge pairs.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3;
    const SegmentT<T> ea{ta.v[i], ta.v[i1]};
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const DistanceResult<T> ss = segmentSegment(ea, SegmentT<T>{tb.v[j], tb.v[j1]});
      if (!(ss.squared < best.squared)) continue;
      take(0, ss.closest[0], edgeBary(i, i1, ss.param[0]), ss.closest[1],
           edgeBary(j, j1, ss.param[1]));
    }
  }
  // Vertices projecting inside the other face (after the edge pairs: among equally close pairs
  // an edge pair is kept).
  for (int side = 0; side < 2; ++side) {
    const TriangleT<T>& x = *tri[side];
    const TriangleT<T>& y = *tri[1 - side];
    const TriangleFrame<T>& fy = frame[1 - side];
    if (!fy.hasFace) continue;
    // Vertices of x projecting inside y's face.
    for (int k = 0; k < 3; ++k) {
      const Vec3<T> b = planeBarycentrics(y, fy, x.v[k]);
      if (!inside(b)) continue;
      Vec3<T> bx{};
      bx[k] = T(1);
      take(side, x.v[k], bx, y.at(b.y, b.z), b);
    }
  }
  best.distance = std::sqrt(best.squared);
  return best;
}

// Point–box. In box coordinates q = Rᵀ(p − c) the box is [−e, e]³, a product of intervals, so
// the squared distance separates into independent 1D problems: the closest point clamps each
// coordinate. The witness is p − R·(q − clamp(q)), which is exactly p when p is inside.
template <typename T>
DistanceResult<T> pointBox(const Vec3<T>& p, const ObbT<T>& box) {
  DistanceResult<T> r;
  r.closest[0] = p;
  r.closest[1] = p;
  if (box.isEmpty()) {
    r.distance = r.squared = std::numeric_limits<T>::infinity();
    return r;
  }
  const Vec3<T> q = box.toLocal(p);
  const Vec3<T> out = q - min(max(q, -box.extent), box.extent);
  r.closest[1] = p - (box.axis[0] * out.x + box.axis[1] * out.y + box.axis[2] * out.z);
  setDistanceFromWitnesses(r);
  return r;
}

// Segment–box. F(s, y) = |seg(s) − y|² over [0, 1] × box.
//   - If the segment meets the box (the slab clip of intersect_linear.h on [0, 1] is not
//     empty) the distance is 0; the witness is the midpoint of the clipped chord, a point of
//     both (the box is convex).
//   - Otherwise take a minimiser (s, y). y is on the boundary. If y lies in the open interior of
//     a face and s in (0, 1), then seg(s) − y is along the face normal (y minimises over the
//     face) and orthogonal to the segment (s minimises over the segment): the segment is
//     parallel to the face, and sliding both points along the segment direction keeps F until
//     s reaches 0 or 1 or y reaches an edge of the face. So some minimiser has s ∈ {0, 1}
//     (an endpoint–box query, exact by clamping) or y on one of the 12 edges (a segment–segment
//     query), and the minimum over those 14 candidates is the distance.
// A flat box (zero extents) is covered: its faces, edges and corners coincide in pairs, which
// only repeats candidates.
template <typename T>
DistanceResult<T> segmentBox(const SegmentT<T>& seg, const ObbT<T>& box) {
  DistanceResult<T> best;
  if (box.isEmpty()) {
    best.closest[0] = best.closest[1] = seg.p0;
    best.distance = best.squared = std::numeric_limits<T>::infinity();
    return best;
  }
  if (const auto chord = findIntersection(toLinear(seg), box)) {
    const T s = (chord->t0 + chord->t1) / T(2);
    best.param[0] = s;
    best.closest[0] = best.closest[1] = pointOn(seg.p0, seg.p1, s);
    return best;
  }
  best = pointBox(seg.p0, box);
  const DistanceResult<T> end = pointBox(seg.p1, box);
  if (end.squared < best.squared) {
    best = end;
    best.param[0] = T(1);
  }
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 8; ++k) {
      if (k & (1 << i)) continue;
      DistanceResult<T> c =
          segmentSegment(seg, SegmentT<T>{box.corner(k), box.corner(k | (1 << i))});
      if (!(c.squared < best.squared)) continue;
      c.param[1] = T(0);
      best = c;
    }
  }
  return best;
}

}  // namespace

template <typename T>
DistanceResult<T> distance(const Vec3<T>& point, const TriangleT<T>& tri) {
  const TrianglePoint<T> tp = pointTriangle(point, tri, frameOf(tri));
  DistanceResult<T> r;
  r.closest[0] = point;
  r.closest[1] = tp.point;
  r.bary = tp.bary;
  setDistanceFromWitnesses(r);
  return r;
}

template <typename T>
DistanceResult<T> distance(const SegmentT<T>& a, const SegmentT<T>& b) {
  return segmentSegment(a, b);
}

template <typename T>
DistanceResult<T> distance(const SegmentT<T>& s, const TriangleT<T>& tri) {
  return segmentTriangle(s, tri);
}

template <typename T>
DistanceResult<T> distance(const TriangleT<T>& a, const TriangleT<T>& b) {
  return triangleTriangle(a, b);
}

template <typename T>
DistanceResult<T> distance(const Vec3<T>& point, const ObbT<T>& box) {
  return pointBox(point, box);
}

template <typename T>
DistanceResult<T> distance(const Vec3<T>& point, const AabbT<T>& box) {
  DistanceResult<T> r;
  r.closest[0] = r.closest[1] = point;
  if (box.isEmpty()) {
    r.distance = r.squared = std::numeric_limits<T>::infinity();
    return r;
  }
  r.closest[1] = min(max(point, box.min), box.max);
  setDistanceFromWitnesses(r);
  return r;
}

template <typename T>
DistanceResult<T> distance(const SegmentT<T>& s, const ObbT<T>& box) {
  return segmentBox(s, box);
}

template <typename T>
DistanceResult<T> distance(const SegmentT<T>& s, const AabbT<T>& box) {
  if (box.isEmpty()) return segmentBox(s, ObbT<T>{});
  return segmentBox(s, ObbT<T>::fromAabb(box));
}

template DistanceResult<float> distance(const Vec3<float>&, const TriangleT<float>&);
template DistanceResult<double> distance(const Vec3<double>&, const TriangleT<double>&);
template DistanceResult<float> distance(const SegmentT<float>&, const SegmentT<float>&);
template DistanceResult<double> distance(const SegmentT<double>&, const SegmentT<double>&);
template DistanceResult<float> distance(const SegmentT<float>&, const TriangleT<float>&);
template DistanceResult<double> distance(const SegmentT<double>&, const TriangleT<double>&);
template DistanceResult<float> distance(const TriangleT<float>&, const TriangleT<float>&);
template DistanceResult<double> distance(const TriangleT<double>&, const TriangleT<double>&);
template DistanceResult<float> distance(const Vec3<float>&, const ObbT<float>&);
template DistanceResult<double> distance(const Vec3<double>&, const ObbT<double>&);
template DistanceResult<float> distance(const Vec3<float>&, const AabbT<float>&);
template DistanceResult<double> distance(const Vec3<double>&, const AabbT<double>&);
template DistanceResult<float> distance(const SegmentT<float>&, const ObbT<float>&);
template DistanceResult<double> distance(const SegmentT<double>&, const ObbT<double>&);
template DistanceResult<float> distance(const SegmentT<float>&, const AabbT<float>&);
template DistanceResult<double> distance(const SegmentT<double>&, const AabbT<double>&);

}  // namespace tessera
