// Moving triangles, first contact and contact set — seed 002 §11 (GetConfiguration, Update,
// GetFirstContact, TrianglesIntersect). See moving_triangles.h for the method, the
// configurations, the contact cases, the tolerance and the degenerate answers.
#include "tessera/geometry/moving_triangles.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tessera/core/assert.h"
#include "tessera/geometry/distance.h"
#include "tessera/geometry/separating_axis.h"

namespace tessera {
namespace {

template <typename T>
constexpr T kEps = std::numeric_limits<T>::epsilon();
// The tolerances are kTolFactor·ε·(|D|∞·R + δ_D·L) (classification) and kTolFactor·ε·|D|∞·R
// (times); see the header.
template <typename T>
constexpr T kTolFactor = T(32);

template <typename T>
T normInf(const Vec3<T>& a) {
  return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)});
}

template <typename T>
T scaleOf(const TriangleT<T>& u, const TriangleT<T>& v) {
  T r = 0;
  for (int i = 0; i < 3; ++i) r = std::max({r, normInf(u.v[i]), normInf(v.v[i])});
  return r;
}

template <typename T>
Vec3<T> edge(const TriangleT<T>& t, int i) {
  return t.v[(i + 1) % 3] - t.v[i];
}

template <typename T>
TriangleT<T> moved(const TriangleT<T>& t, const Vec3<T>& w, T time) {
  return {{t.v[0] + w * time, t.v[1] + w * time, t.v[2] + w * time}};
}

template <typename T>
int longestEdge(const TriangleT<T>& t) {
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (lengthSquared(edge(t, i)) > lengthSquared(edge(t, best))) best = i;
  return best;
}

// A vector ⊥ d: d crossed with the coordinate axis least aligned with it (zero iff d is).
template <typename T>
Vec3<T> perpendicular(const Vec3<T>& d) {
  const T ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  if (ax <= ay && ax <= az) return cross(d, Vec3<T>{1, 0, 0});
  if (ay <= az) return cross(d, Vec3<T>{0, 1, 0});
  return cross(d, Vec3<T>{0, 0, 1});
}

// ---- Axes ----

// A potential separating axis and δ, a bound (up to a constant, in units of ε) on its distance
// from the exact vector. For D = a × b with |a − â| ≲ ε·δ_a and |b − b̂| ≲ ε·δ_b,
// |D − â × b̂| ≲ ε(|a||b| + δ_a|b| + |a|δ_b); an edge (one subtraction of coordinates ≤ R) has
// δ = R. L∞ norms throughout: the √3 factors are in kTolFactor.
template <typename T>
struct Axis {
  Vec3<T> d{};
  T err = 0;
};

template <typename T>
Axis<T> crossAxis(const Vec3<T>& a, T err_a, const Vec3<T>& b, T err_b) {
  const T la = normInf(a), lb = normInf(b);
  return {cross(a, b), la * lb + err_a * lb + la * err_b};
}

constexpr int kMaxAxes = 20;

// The axes of the pair; the first 17 by the expressions of testIntersection(TriangleT,
// TriangleT), so that at t = 0 the two queries see the same intervals. r is the coordinate
// scale. Returns the count.
template <typename T>
int collectAxes(const TriangleT<T>& u, const TriangleT<T>& v, T r, Axis<T>* out) {
  Vec3<T> eu[3], ev[3];
  for (int i = 0; i < 3; ++i) eu[i] = edge(u, i), ev[i] = edge(v, i);
  int n = 0;
  const Axis<T> nu = crossAxis(u.v[1] - u.v[0], r, u.v[2] - u.v[0], r);  // normalTimesTwiceArea
  const Axis<T> nv = crossAxis(v.v[1] - v.v[0], r, v.v[2] - v.v[0], r);
  out[n++] = nu;
  out[n++] = nv;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[n++] = crossAxis(eu[i], r, ev[j], r);
  const Axis<T>& big = lengthSquared(nu.d) >= lengthSquared(nv.d) ? nu : nv;
  for (int i = 0; i < 3; ++i) {
    out[n++] = crossAxis(big.d, big.err, eu[i], r);
    out[n++] = crossAxis(big.d, big.err, ev[i], r);
  }
  if (lengthSquared(big.d) == T(0)) {
    // Both degenerate: the faces of the Minkowski difference of two segments / points.
    const Vec3<T> a = eu[longestEdge(u)], b = ev[longestEdge(v)];
    const Axis<T> m = crossAxis(a, r, b, r);
    if (lengthSquared(m.d) > T(0)) {  // a parallelogram: in-plane normals of its edges
      out[n++] = crossAxis(m.d, m.err, a, r);
      out[n++] = crossAxis(m.d, m.err, b, r);
    } else {
      const Vec3<T> d = lengthSquared(a) >= lengthSquared(b) ? a : b;
      if (lengthSquared(d) > T(0)) {  // a segment: its direction and two perpendiculars
        const Axis<T> p = {perpendicular(d), normInf(d) + r};
        out[n++] = {d, r};
        out[n++] = p;
        out[n++] = crossAxis(d, r, p.d, p.err);
      } else {  // a point
        out[n++] = {{1, 0, 0}, 0};
        out[n++] = {{0, 1, 0}, 0};
        out[n++] = {{0, 0, 1}, 0};
      }
    }
  }
  TESSERA_ASSERT(n <= kMaxAxes, "too many axes");
  return n;
}

template <typename T>
void interval(const TriangleT<T>& t, const Vec3<T>& d, T& lo, T& hi) {
  lo = hi = dot(d, t.v[0]);
  for (int i = 1; i < 3; ++i) {
    const T s = dot(d, t.v[i]);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

// ---- The separating-axis pass (seed's TrianglesIntersect with Update) ----

template <typename T>
struct Sweep {
  bool hit = false;
  T first = 0, last = std::numeric_limits<T>::infinity();
  ContactSide side = ContactSide::kOverlapping;
  T scale = 0;        // largest coordinate magnitude at t = 0
  int axisCount = 0;  // the axes, in the caller's array
};

// The classification tolerance of an axis, in projection units (see the header): the rounding
// of the dot products (values up to |D|·R) plus the rounding of D itself over the triangles'
// extent.
template <typename T>
T projectionTolerance(const Axis<T>& a, T scale, T extent) {
  return kTolFactor<T> * kEps<T> * (normInf(a.d) * scale + a.err * extent);
}

// The larger of the two triangles' extents (largest coordinate difference of two vertices).
template <typename T>
T extentOf(const TriangleT<T>& u, const TriangleT<T>& v) {
  T e = 0;
  for (int i = 0; i < 3; ++i) e = std::max({e, normInf(edge(u, i)), normInf(edge(v, i))});
  return e;
}

// The core of both queries: TFirst and TLast over the axes (left in `axes`).
template <typename T>
Sweep<T> sweep(const TriangleT<T>& u, const Vec3<T>& wu, const TriangleT<T>& v, const Vec3<T>& wv,
               T t_max, Axis<T> (&axes)[kMaxAxes]) {
  TESSERA_ASSERT(t_max >= T(0), "moving triangles: t_max must not be negative");
  Sweep<T> s;
  s.scale = scaleOf(u, v);
  s.axisCount = collectAxes(u, v, s.scale, axes);
  const Vec3<T> w = wv - wu;        // V's motion relative to U
  T firstSlack = 0, lastSlack = 0;  // time error bounds of the axes attaining first / last
  for (int k = 0; k < s.axisCount; ++k) {
    const Vec3<T>& d = axes[k].d;
    if (d.x == T(0) && d.y == T(0) && d.z == T(0)) continue;  // parallel edges: no axis
    T u0, u1, v0, v1;
    interval(u, d, u0, u1);
    interval(v, d, v0, v1);
    const T speed = dot(d, w);
    // The times are exact for this (valid) axis up to the rounding of the dot products.
    const T slack = kTolFactor<T> * kEps<T> * s.scale * normInf(d) / std::abs(speed);
    auto enter = [&](T time, ContactSide side) {
      if (s.side == ContactSide::kOverlapping || time > s.first)
        s.first = time, s.side = side, firstSlack = slack;
    };
    auto exit = [&](T time) {
      if (time < s.last) s.last = time, lastSlack = slack;
    };
    if (v1 < u0) {  // V on the left of U
      if (speed <= T(0)) return s;
      enter((u0 - v1) / speed, ContactSide::kLeft);
      exit((u1 - v0) / speed);
    } else if (u1 < v0) {  // V on the right of U
      if (speed >= T(0)) return s;
      enter((u1 - v0) / speed, ContactSide::kRight);
      exit((u0 - v1) / speed);
    } else if (speed > T(0)) {
      exit((u1 - v0) / speed);
    } else if (speed < T(0)) {
      exit((u0 - v1) / speed);
    }
    // The seed's quick outs. TFirst > TLast by no more than the two times' rounding is a touch
    // for an instant (e.g. parallel faces meeting flat), not a miss.
    if (s.first > t_max || s.first - s.last > firstSlack + lastSlack) return s;
  }
  s.last = std::max(s.last, s.first);
  s.hit = true;
  return s;
}

// ---- Contact set (seed's GetFirstContact) ----

// The part of a triangle at one end of its projection: 1 vertex, an edge or the face.
template <typename T>
struct Feature {
  Vec3<T> p[3];
  int n = 0;
};

template <typename T>
Feature<T> endFeature(const ProjectionConfig<T>& c, const TriangleT<T>& t, bool at_max) {
  Feature<T> f;
  auto add = [&](int i) { f.p[f.n++] = t.v[c.index[i]]; };
  switch (c.map) {
    case ProjectionMap::kM3:
      add(0), add(1), add(2);
      break;
    case ProjectionMap::kM21:  // two at the minimum
      if (at_max) {
        add(2);
      } else {
        add(0), add(1);
      }
      break;
    case ProjectionMap::kM12:  // two at the maximum
      if (at_max) {
        add(1), add(2);
      } else {
        add(0);
      }
      break;
    case ProjectionMap::kM11:
      add(at_max ? 2 : 0);
      break;
  }
  return f;
}

// Orthonormal frame (e1, e2, n) of the contact plane through `origin`; counter-clockwise in
// (e1, e2) is counter-clockwise about n.
template <typename T>
struct PlaneFrame {
  Vec3<T> n, e1, e2, origin;
  PlaneFrame(const Vec3<T>& normal, const Vec3<T>& o)
      : n(normalize(normal)), e1(normalize(perpendicular(n))), e2(cross(n, e1)), origin(o) {}
  Vec2<T> to2d(const Vec3<T>& x) const {
    const Vec3<T> r = x - origin;
    return {dot(e1, r), dot(e2, r)};
  }
  Vec3<T> lift(const Vec2<T>& p) const { return origin + e1 * p.x + e2 * p.y; }
};

// A feature in the plane, reduced to what it is there: a point, a segment or a
// counter-clockwise triangle (src: the 3D vertices, in the same order).
template <typename T>
struct Feature2 {
  Vec2<T> p[3];
  Vec3<T> src[3];
  int n = 0;
};

template <typename T>
Feature2<T> reduce(const Feature<T>& f, const PlaneFrame<T>& frame, T tol) {
  Feature2<T> r;
  r.n = f.n;
  for (int i = 0; i < f.n; ++i) r.p[i] = frame.to2d(f.p[i]), r.src[i] = f.p[i];
  if (r.n == 3) {
    int bi = 0;
    for (int i = 1; i < 3; ++i)
      if (lengthSquared(r.p[(i + 1) % 3] - r.p[i]) > lengthSquared(r.p[(bi + 1) % 3] - r.p[bi]))
        bi = i;
    const T area2 = cross(r.p[1] - r.p[0], r.p[2] - r.p[0]);
    if (std::abs(area2) <= tol * length(r.p[(bi + 1) % 3] - r.p[bi])) {
      // Height below tol: the longest edge.
      const int j = (bi + 1) % 3;
      const Vec2<T> p0 = r.p[bi], p1 = r.p[j];
      const Vec3<T> s0 = r.src[bi], s1 = r.src[j];
      r.p[0] = p0, r.p[1] = p1, r.src[0] = s0, r.src[1] = s1;
      r.n = 2;
    } else if (area2 < T(0)) {
      std::swap(r.p[1], r.p[2]);
      std::swap(r.src[1], r.src[2]);
    }
  }
  if (r.n == 2 && length(r.p[1] - r.p[0]) <= tol) r.n = 1;
  return r;
}

// A small 2D point list: a clipped polygon, a segment's ends or a point. Clipping a triangle by
// three half-planes gives at most 6 vertices in exact arithmetic; rounding can add sign changes
// along a nearly straight chain, at most n/2 per clip (3 → 4 → 6 → 9), hence 16.
template <typename T>
struct Points2 {
  Vec2<T> p[16];
  int n = 0;
  void push(const Vec2<T>& x) {
    TESSERA_ASSERT(n < 16, "contact polygon overflow");
    p[n++] = x;
  }
};

// Outward normal of the counter-clockwise edge q0 → q1.
template <typename T>
Vec2<T> outward(const Vec2<T>& q0, const Vec2<T>& q1) {
  const Vec2<T> e = q1 - q0;
  return {e.y, -e.x};
}

// Segment–segment in the plane (seed's SegSegIntersection): the crossing point, or the overlap
// of collinear segments (both ends of b within tol of a's line).
template <typename T>
Points2<T> segSeg(Vec2<T> a0, Vec2<T> a1, Vec2<T> b0, Vec2<T> b1, T tol) {
  Points2<T> out;
  if (lengthSquared(b1 - b0) > lengthSquared(a1 - a0)) std::swap(a0, b0), std::swap(a1, b1);
  const Vec2<T> r = a1 - a0, s = b1 - b0;
  const T lr = length(r), rr = lr * lr, slack = tol / lr;
  const T d0 = cross(r, b0 - a0) / lr, d1 = cross(r, b1 - a0) / lr;  // signed, from a's line
  if (std::abs(d0) <= tol && std::abs(d1) <= tol) {
    T t0 = dot(b0 - a0, r) / rr, t1 = dot(b1 - a0, r) / rr;
    if (t0 > t1) std::swap(t0, t1);
    T lo = std::max(T(0), t0), hi = std::min(T(1), t1);
    if (lo > hi + slack) return out;
    if (lo > hi) lo = hi = (lo + hi) / 2;
    out.push(a0 + r * lo);
    out.push(a0 + r * hi);
    return out;
  }
  if ((d0 > tol && d1 > tol) || (d0 < -tol && d1 < -tol)) return out;
  const T tb = std::clamp(d0 != d1 ? d0 / (d0 - d1) : T(0.5), T(0), T(1));
  const Vec2<T> x = b0 + s * tb;
  const T ta = dot(x - a0, r) / rr;
  if (ta < -slack || ta > T(1) + slack) return out;
  out.push(x);
  return out;
}

// Segment clipped to a counter-clockwise triangle grown by tol (Cyrus–Beck; seed's
// SegTriIntersection in the plane).
template <typename T>
Points2<T> segTri(const Vec2<T>& p0, const Vec2<T>& p1, const Vec2<T> (&q)[3], T tol) {
  Points2<T> out;
  T lo = 0, hi = 1;
  for (int j = 0; j < 3; ++j) {
    const Vec2<T> m = outward(q[j], q[(j + 1) % 3]);
    const T grow = tol * length(m);
    const T g0 = dot(m, p0 - q[j]) - grow, g1 = dot(m, p1 - q[j]) - grow;
    if (g0 <= T(0) && g1 <= T(0)) continue;
    if (g0 > T(0) && g1 > T(0)) return out;
    const T tc = g0 / (g0 - g1);
    if (g0 > T(0))
      lo = std::max(lo, tc);
    else
      hi = std::min(hi, tc);
  }
  if (lo > hi) return out;
  out.push(p0 + (p1 - p0) * lo);
  out.push(p0 + (p1 - p0) * hi);
  return out;
}

// Coplanar triangle–triangle (seed's CoplanarTriTriIntersection): Sutherland–Hodgman clipping
// of p by the three edges of q (both counter-clockwise), q grown by tol.
template <typename T>
Points2<T> triTri(const Vec2<T> (&p)[3], const Vec2<T> (&q)[3], T tol) {
  Points2<T> poly;
  for (int i = 0; i < 3; ++i) poly.push(p[i]);
  for (int j = 0; j < 3 && poly.n > 0; ++j) {
    const Vec2<T> m = outward(q[j], q[(j + 1) % 3]);
    const T grow = tol * length(m);
    Points2<T> next;
    for (int i = 0; i < poly.n; ++i) {
      const Vec2<T>& a = poly.p[i];
      const Vec2<T>& b = poly.p[(i + 1) % poly.n];
      const T ga = dot(m, a - q[j]) - grow, gb = dot(m, b - q[j]) - grow;
      if (ga <= T(0)) next.push(a);
      if ((ga < T(0) && gb > T(0)) || (ga > T(0) && gb < T(0)))
        next.push(a + (b - a) * (ga / (ga - gb)));
    }
    poly = next;
  }
  return poly;
}

template <typename T>
T distanceToLine(const Vec2<T>& x, const Vec2<T>& a, const Vec2<T>& b) {
  const T l = length(b - a);
  return l > T(0) ? std::abs(cross(b - a, x - a)) / l : length(x - a);
}

template <typename T>
void setPoint(TriangleContact<T>& c, const Vec3<T>& p) {
  c.kind = ContactKind::kPoint;
  c.count = 1;
  c.points[0] = p;
}

// Rounding emptied the clip although the axes report contact: the closest pair's midpoint.
template <typename T>
void setClosestPoint(TriangleContact<T>& c, const TriangleT<T>& u, const TriangleT<T>& v) {
  const DistanceResult<T> d = distance(u, v);
  setPoint(c, (d.closest[0] + d.closest[1]) * T(0.5));
}

// Merges points closer than 4·tol, drops vertices within 4·tol of their neighbours' line (the
// clips grow by tol, so touching features leave slivers up to that thick), keeps at most 6,
// and lifts the result into the contact.
template <typename T>
void finish(Points2<T> r, const PlaneFrame<T>& frame, T clipTol, TriangleContact<T>& c,
            const TriangleT<T>& u, const TriangleT<T>& v) {
  if (r.n == 0) return setClosestPoint(c, u, v);
  const T tol = T(4) * clipTol;
  Points2<T> q;
  for (int i = 0; i < r.n; ++i)
    if (q.n == 0 || length(r.p[i] - q.p[q.n - 1]) > tol) q.push(r.p[i]);
  while (q.n > 1 && length(q.p[q.n - 1] - q.p[0]) <= tol) --q.n;
  auto removeAt = [&](int i) {
    for (int k = i; k + 1 < q.n; ++k) q.p[k] = q.p[k + 1];
    --q.n;
  };
  for (bool changed = true; changed && q.n >= 3;) {
    changed = false;
    for (int i = 0; i < q.n && q.n >= 3; ++i) {
      const Vec2<T>& prev = q.p[(i + q.n - 1) % q.n];
      const Vec2<T>& next = q.p[(i + 1) % q.n];
      if (distanceToLine(q.p[i], prev, next) <= tol) {
        removeAt(i);
        changed = true;
        break;
      }
    }
  }
  while (q.n > 6) {  // not reached for convex input; keeps the bound if rounding bends a chain
    int best = 0;
    T bestD = std::numeric_limits<T>::infinity();
    for (int i = 0; i < q.n; ++i) {
      const T d = distanceToLine(q.p[i], q.p[(i + q.n - 1) % q.n], q.p[(i + 1) % q.n]);
      if (d < bestD) bestD = d, best = i;
    }
    removeAt(best);
  }
  c.count = q.n;
  c.kind = q.n == 1   ? ContactKind::kPoint
           : q.n == 2 ? ContactKind::kSegment
                      : ContactKind::kPolygon;
  for (int i = 0; i < q.n; ++i) c.points[i] = frame.lift(q.p[i]);
}

// The intersection of the touching parts fu (of U) and fv (of V), both within tol of the plane
// ⊥ normal (the seed's case analysis, on the reduced features).
template <typename T>
void contactOfFeatures(const Feature<T>& fu, const Feature<T>& fv, const Vec3<T>& normal, T tol,
                       TriangleContact<T>& c, const TriangleT<T>& u, const TriangleT<T>& v) {
  // The mid-plane between the two touching ends.
  const Vec3<T> nh = normalize(normal);
  T cu = 0, cv = 0;
  for (int i = 0; i < fu.n; ++i) cu += dot(nh, fu.p[i]);
  for (int i = 0; i < fv.n; ++i) cv += dot(nh, fv.p[i]);
  const T mid = (cu / T(fu.n) + cv / T(fv.n)) / T(2);
  const PlaneFrame<T> frame(nh, fu.p[0] + nh * (mid - dot(nh, fu.p[0])));
  const Feature2<T> a = reduce(fu, frame, tol), b = reduce(fv, frame, tol);
  if (a.n == 1) return setPoint(c, a.src[0]);  // vertex of U (vertex–anything)
  if (b.n == 1) return setPoint(c, b.src[0]);  // vertex of V
  Points2<T> r;
  if (a.n == 2 && b.n == 2) {
    r = segSeg(a.p[0], a.p[1], b.p[0], b.p[1], tol);  // edge–edge
  } else if (a.n == 2) {
    r = segTri(a.p[0], a.p[1], b.p, tol);  // edge of U on face of V
  } else if (b.n == 2) {
    r = segTri(b.p[0], b.p[1], a.p, tol);  // edge of V on face of U
  } else {
    r = triTri(a.p, b.p, tol);  // face–face
  }
  finish(r, frame, tol, c, u, v);
}

template <typename T>
Feature<T> wholeTriangle(const TriangleT<T>& t) {
  return {{t.v[0], t.v[1], t.v[2]}, 3};
}

// |n| / (longest edge)², a sine-like shape measure: 0 for a degenerate triangle.
template <typename T>
T fatness(const TriangleT<T>& t) {
  const T l = lengthSquared(edge(t, longestEdge(t)));
  return l > T(0) ? length(t.normalTimesTwiceArea()) / l : T(0);
}

// The contact set without a usable contact axis: triangles penetrating at t = 0 (seed's
// TriTriIntersection), or touching only along ill-conditioned axes.
template <typename T>
void directContact(const TriangleT<T>& u, const TriangleT<T>& v, T scale, TriangleContact<T>& c) {
  const T tol = kTolFactor<T> * kEps<T> * scale;
  if (!u.isDegenerate() || !v.isDegenerate()) {
    // findIntersection cuts its first triangle by the plane of the second: take the plane from
    // the better-shaped one, and check the answer (a sliver's plane may be rounding noise).
    const bool swapped = fatness(u) > fatness(v);
    bool coplanar = false;
    const std::optional<SegmentT<T>> s =
        swapped ? findIntersection(v, u, &coplanar) : findIntersection(u, v, &coplanar);
    const T check = std::sqrt(kEps<T>) * scale;
    auto onBoth = [&](const Vec3<T>& p) {
      return distance(p, u).distance <= check && distance(p, v).distance <= check;
    };
    if (s && onBoth(s->p0) && onBoth(s->p1)) {
      if (length(s->p1 - s->p0) <= tol) return setPoint(c, s->center());
      c.kind = ContactKind::kSegment;
      c.count = 2;
      c.points[0] = s->p0, c.points[1] = s->p1;
      return;
    }
    if (!coplanar) return setClosestPoint(c, u, v);
    // Coplanar as findIntersection computes it: the polygon about the fatter one's normal.
    c.axis = normalize(swapped ? u.normalTimesTwiceArea() : v.normalTimesTwiceArea());
    return contactOfFeatures(wholeTriangle(u), wholeTriangle(v), c.axis, tol, c, u, v);
  }
  // Both degenerate (findIntersection does not take them): a plane containing both segments.
  const Vec3<T> a = edge(u, longestEdge(u)), b = edge(v, longestEdge(v));
  Vec3<T> normal = cross(a, b);
  if (lengthSquared(normal) == T(0)) {
    const Vec3<T> d = lengthSquared(a) >= lengthSquared(b) ? a : b;
    normal = lengthSquared(d) > T(0) ? perpendicular(d) : Vec3<T>{0, 0, 1};
  }
  contactOfFeatures(wholeTriangle(u), wholeTriangle(v), normal, tol, c, u, v);
}

}  // namespace

template <typename T>
ProjectionConfig<T> projectionConfig(const Vec3<T>& axis, const TriangleT<T>& t, T tolerance) {
  T d[3];
  for (int i = 0; i < 3; ++i) d[i] = dot(axis, t.v[i]);
  int o[3] = {0, 1, 2};  // stable sort by d: ties stay in index order
  for (int i = 1; i < 3; ++i)
    for (int j = i; j > 0 && d[o[j]] < d[o[j - 1]]; --j) std::swap(o[j], o[j - 1]);
  ProjectionConfig<T> c;
  c.min = d[o[0]];
  c.max = d[o[2]];
  if (c.max - c.min <= tolerance) return c;  // M3, index {0, 1, 2}
  const T toMin = d[o[1]] - c.min, toMax = c.max - d[o[1]];
  c.map = toMin <= tolerance && toMin <= toMax ? ProjectionMap::kM21
          : toMax <= tolerance                 ? ProjectionMap::kM12
                                               : ProjectionMap::kM11;
  // Even permutations are the rotations of {0, 1, 2}; reorder a tied pair to get one.
  const bool even = o[1] == (o[0] + 1) % 3;
  if (!even && c.map == ProjectionMap::kM21) std::swap(o[0], o[1]);
  if (!even && c.map == ProjectionMap::kM12) std::swap(o[1], o[2]);
  for (int i = 0; i < 3; ++i) c.index[i] = o[i];
  return c;
}

template <typename T>
MovingContact<T> testFirstContact(const TriangleT<T>& u, const Vec3<T>& velocity_u,
                                  const TriangleT<T>& v, const Vec3<T>& velocity_v, T t_max) {
  Axis<T> axes[kMaxAxes];
  const Sweep<T> s = sweep(u, velocity_u, v, velocity_v, t_max, axes);
  MovingContact<T> m;
  m.intersects = s.hit;
  m.t_first = s.first;
  m.t_last = s.last;
  return m;
}

template <typename T>
std::optional<TriangleContact<T>> findFirstContact(const TriangleT<T>& u, const Vec3<T>& velocity_u,
                                                   const TriangleT<T>& v, const Vec3<T>& velocity_v,
                                                   T t_max) {
  Axis<T> axes[kMaxAxes];
  const Sweep<T> s = sweep(u, velocity_u, v, velocity_v, t_max, axes);
  if (!s.hit) return std::nullopt;
  TriangleContact<T> c;
  c.t_first = s.first;
  c.t_last = s.last;
  c.side = s.side;
  const TriangleT<T> um = moved(u, velocity_u, s.first), vm = moved(v, velocity_v, s.first);
  const T scale = std::max(s.scale, scaleOf(um, vm)), extent = extentOf(u, v);
  // The contact axis: of the axes along which the moved triangles touch (intervals overlapping
  // by at most the classification tolerance — the axis of TFirst and any tied with it within
  // rounding), the one with the smallest tolerance in distance units, i.e. the best
  // conditioned. Axes worse than √ε·R (e.g. the normal of a nearly degenerate triangle, or
  // e × f for edges within ~√ε of parallel) say nothing about the shape of the contact.
  const Vec3<T> w = velocity_v - velocity_u;
  int best = -1;
  bool right = false;
  T bestTol = std::sqrt(kEps<T>) * scale;
  for (int k = 0; k < s.axisCount; ++k) {
    const Vec3<T>& d = axes[k].d;
    if (d.x == T(0) && d.y == T(0) && d.z == T(0)) continue;
    T u0, u1, v0, v1;
    interval(u, d, u0, u1);
    interval(v, d, v0, v1);
    const T shift = s.first * dot(d, w);
    const T overlapRight = u1 - (v0 + shift), overlapLeft = (v1 + shift) - u0;
    const T tol = projectionTolerance(axes[k], scale, extent);
    if (std::min(overlapRight, overlapLeft) > tol) continue;
    const T tolDist = tol / length(d);
    if (tolDist < bestTol) best = k, bestTol = tolDist, right = overlapRight <= overlapLeft;
  }
  if (best < 0) {  // penetrating at t = 0, or no well-conditioned axis touches
    directContact(um, vm, scale, c);
    return c;
  }
  c.axis = normalize(right ? axes[best].d : -axes[best].d);
  c.config_u = projectionConfig(c.axis, um, bestTol);
  c.config_v = projectionConfig(c.axis, vm, bestTol);
  const T tol = std::max(bestTol, kTolFactor<T> * kEps<T> * scale);
  // Along the axis (U → V), U's maximum end meets V's minimum end.
  contactOfFeatures(endFeature(c.config_u, um, true), endFeature(c.config_v, vm, false), c.axis,
                    tol, c, um, vm);
  return c;
}

#define TESSERA_MOVING_TRIANGLES_INSTANTIATE(T)                                          \
  template ProjectionConfig<T> projectionConfig(const Vec3<T>&, const TriangleT<T>&, T); \
  template MovingContact<T> testFirstContact(const TriangleT<T>&, const Vec3<T>&,        \
                                             const TriangleT<T>&, const Vec3<T>&, T);    \
  template std::optional<TriangleContact<T>> findFirstContact(                           \
      const TriangleT<T>&, const Vec3<T>&, const TriangleT<T>&, const Vec3<T>&, T);
TESSERA_MOVING_TRIANGLES_INSTANTIATE(float)
TESSERA_MOVING_TRIANGLES_INSTANTIATE(double)
#undef TESSERA_MOVING_TRIANGLES_INSTANTIATE

}  // namespace tessera
