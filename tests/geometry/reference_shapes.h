// Seeded random shapes and double-precision reference functions shared by the tests of the
// segment–box distances, the capsule pairs, the box contacts and the quadric picking queries
// (seed 002 §8–9). Nothing here calls the code under test: distances to boxes and triangles are
// the textbook per-feature formulas, segment distances minimise them by golden-section search
// (the distance from a point of a segment to a convex set is convex along the segment).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/capsule.h"
#include "tessera/geometry/obb.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/triangle.h"

namespace tessera::reference {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline Vec3d toD(const Vec3f& v) {
  return vecCast<double>(v);
}
inline Vec3d toD(const Vec3d& v) {
  return v;
}

template <typename T>
struct Rng {
  explicit Rng(uint64_t seed) : g(seed) {}
  std::mt19937_64 g;
  // Through a volatile: GCC 12's SLP vectoriser was seen to fold double → float → double round
  // trips to the identity, which would hand the double references unrounded values.
  T uni(double a, double b) {
    volatile T x = T(std::uniform_real_distribution<double>(a, b)(g));
    return x;
  }
  Vec3<T> vec(double a, double b) { return {uni(a, b), uni(a, b), uni(a, b)}; }
  Vec3<T> unit() {
    for (;;) {
      const Vec3<T> v = vec(-1, 1);
      const T l2 = lengthSquared(v);
      if (l2 > T(0.01) && l2 <= 1) return normalize(v);
    }
  }
  int index(int n) { return std::uniform_int_distribution<int>(0, n - 1)(g); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(g) < p; }
};

// Orthonormal right-handed frame with a[0] = u (unit).
template <typename T>
void frameFrom(const Vec3<T>& u, Rng<T>& rng, Vec3<T> (&a)[3]) {
  Vec3<T> v = rng.unit();
  while (lengthSquared(cross(u, v)) < T(0.01)) v = rng.unit();
  a[0] = u;
  a[1] = normalize(v - u * dot(u, v));
  a[2] = cross(a[0], a[1]);
}

// A box near the origin; with `flatChance` one extent (sometimes two) is exactly zero.
template <typename T>
ObbT<T> randomObb(Rng<T>& rng, double flatChance = 0.1) {
  ObbT<T> b;
  b.center = rng.vec(-1, 1);
  frameFrom(rng.unit(), rng, b.axis);
  b.extent = rng.vec(0.05, 1.2);
  if (rng.chance(flatChance)) {
    b.extent[rng.index(3)] = 0;
    if (rng.chance(0.2)) b.extent[rng.index(3)] = 0;
  }
  return b;
}

template <typename T>
AabbT<T> randomAabb(Rng<T>& rng, double flatChance = 0.1) {
  const Vec3<T> c = rng.vec(-1, 1);
  Vec3<T> e = rng.vec(0.05, 1.2);
  if (rng.chance(flatChance)) e[rng.index(3)] = 0;
  return {c - e, c + e};
}

// A segment of length up to ~3 near the origin; with `pointChance` of zero length.
template <typename T>
SegmentT<T> randomSegment(Rng<T>& rng, double pointChance = 0.1) {
  const Vec3<T> c = rng.vec(-1.5, 1.5);
  if (rng.chance(pointChance)) return {c, c};
  const Vec3<T> h = rng.unit() * rng.uni(0.01, 1.5);
  return {c - h, c + h};
}

// A triangle near the origin; with `degenerateChance` its vertices are collinear (exactly, by
// placing the third at a representable fraction of the first edge) or two coincide.
template <typename T>
TriangleT<T> randomTriangle(Rng<T>& rng, double degenerateChance = 0.1) {
  TriangleT<T> t{{rng.vec(-1.5, 1.5), rng.vec(-1.5, 1.5), rng.vec(-1.5, 1.5)}};
  if (rng.chance(degenerateChance)) {
    if (rng.chance(0.5))
      t.v[2] = t.v[1];
    else
      t.v[2] = t.v[0] + (t.v[1] - t.v[0]) * T(rng.chance(0.5) ? 0.5 : 2.0);
  }
  return t;
}

template <typename T>
ObbT<double> toD(const ObbT<T>& b) {
  ObbT<double> r;
  r.center = toD(b.center);
  for (int i = 0; i < 3; ++i) r.axis[i] = toD(b.axis[i]);
  r.extent = toD(b.extent);
  return r;
}
template <typename T>
AabbT<double> toD(const AabbT<T>& b) {
  return {toD(b.min), toD(b.max)};
}
template <typename T>
SegmentT<double> toD(const SegmentT<T>& s) {
  return {toD(s.p0), toD(s.p1)};
}
template <typename T>
TriangleT<double> toD(const TriangleT<T>& t) {
  return {{toD(t.v[0]), toD(t.v[1]), toD(t.v[2])}};
}

inline Vec3d closestOnSegment(const Vec3d& a, const Vec3d& b, const Vec3d& p) {
  const Vec3d ab = b - a;
  const double l2 = dot(ab, ab);
  if (l2 == 0) return a;
  return a + ab * std::clamp(dot(p - a, ab) / l2, 0.0, 1.0);
}

// Outside distance of the box [−e, e] in its frame: |max(|q| − e, 0)| (0 inside).
inline double pointBoxLocal(const Vec3d& q, const Vec3d& e) {
  const Vec3d o{std::max(std::abs(q.x) - e.x, 0.0), std::max(std::abs(q.y) - e.y, 0.0),
                std::max(std::abs(q.z) - e.z, 0.0)};
  return length(o);
}
inline Vec3d obbLocal(const ObbT<double>& b, const Vec3d& p) {
  const Vec3d d = p - b.center;
  return {dot(b.axis[0], d), dot(b.axis[1], d), dot(b.axis[2], d)};
}
inline double pointObb(const Vec3d& p, const ObbT<double>& b) {
  return pointBoxLocal(obbLocal(b, p), b.extent);
}
inline double pointAabb(const Vec3d& p, const AabbT<double>& b) {
  return pointBoxLocal(p - (b.min + b.max) * 0.5, (b.max - b.min) * 0.5);
}

// Distance of p to the triangle: the plane projection when it falls inside (signed areas), else
// the nearest of the three edges; a zero-area triangle is its edges. The set-up is kept, since
// the segment references evaluate it many times.
struct TriangleDistance {
  TriangleT<double> t;
  Vec3d n{}, inward[3]{};  // unit normal; n × edge_i (inside: all dots ≥ 0)
  bool face = false;
  explicit TriangleDistance(const TriangleT<double>& tri) : t(tri) {
    const Vec3d nn = cross(t.v[1] - t.v[0], t.v[2] - t.v[0]);
    face = lengthSquared(nn) > 0;
    if (!face) return;
    n = normalize(nn);
    for (int i = 0; i < 3; ++i) inward[i] = cross(n, t.v[(i + 1) % 3] - t.v[i]);
  }
  double operator()(const Vec3d& p) const {
    if (face) {
      bool inside = true;
      for (int i = 0; i < 3; ++i) inside = inside && dot(inward[i], p - t.v[i]) >= 0;
      if (inside) return std::abs(dot(n, p - t.v[0]));
    }
    double d = kInf;
    for (int i = 0; i < 3; ++i)
      d = std::min(d, length(p - closestOnSegment(t.v[i], t.v[(i + 1) % 3], p)));
    return d;
  }
};
inline double pointTriangle(const TriangleT<double>& t, const Vec3d& p) {
  return TriangleDistance(t)(p);
}

// min over s ∈ [0, 1] of a convex f: 17 samples, golden-section search around the best one.
// The value returned is a value of f, so never below the true minimum.
template <typename F>
double minimizeConvex(F&& f, double* argmin = nullptr) {
  constexpr int kSamples = 16;
  int best = 0;
  double bestF = kInf;
  for (int k = 0; k <= kSamples; ++k) {
    const double v = f(double(k) / kSamples);
    if (v < bestF) bestF = v, best = k;
  }
  double lo = double(std::max(best - 1, 0)) / kSamples;
  double hi = double(std::min(best + 1, kSamples)) / kSamples;
  double bestS = double(best) / kSamples;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
  double f1 = f(m1), f2 = f(m2);
  for (int it = 0; it < 52; ++it) {
    if (f1 <= f2) {
      hi = m2, m2 = m1, f2 = f1;
      m1 = hi - phi * (hi - lo), f1 = f(m1);
    } else {
      lo = m1, m1 = m2, f1 = f2;
      m2 = lo + phi * (hi - lo), f2 = f(m2);
    }
    if (f1 < bestF) bestF = f1, bestS = m1;
    if (f2 < bestF) bestF = f2, bestS = m2;
  }
  if (argmin) *argmin = bestS;
  return bestF;
}

// Segment distances by golden-section search over the segment's parameter.
template <typename PointDistance>
double segmentDistance(const SegmentT<double>& s, PointDistance&& pd, double* argmin = nullptr) {
  return minimizeConvex([&](double u) { return pd(s.at(u)); }, argmin);
}

// The find and test queries of a linear component given by kind (0 line o + t·d, 1 ray from
// o along d, 2 segment o → o + d) against obj.
template <typename T, typename Obj>
auto findVia(int kind, const Vec3<T>& o, const Vec3<T>& d, const Obj& obj) {
  if (kind == 0) return findIntersection(LineT<T>{o, d}, obj);
  if (kind == 1) return findIntersection(RayT<T>{o, d}, obj);
  return findIntersection(SegmentT<T>{o, o + d}, obj);
}
template <typename T, typename Obj>
bool testVia(int kind, const Vec3<T>& o, const Vec3<T>& d, const Obj& obj) {
  if (kind == 0) return testIntersection(LineT<T>{o, d}, obj);
  if (kind == 1) return testIntersection(RayT<T>{o, d}, obj);
  return testIntersection(SegmentT<T>{o, o + d}, obj);
}

}  // namespace tessera::reference
