// Tests of geometry/intersect_linear.h (seed 002 §8–11 intersection queries).
//
// References, all in double and independent of the code under test:
//   - solids: the object's signed-distance-like function f (negative inside, zero on the surface,
//     convex along any line) sampled densely along the component; the smallest sample brackets the
//     deepest point (convexity), golden-section search refines it to the depth m, and bisection
//     between the deepest point and the interval ends gives the entry and exit parameters;
//   - plane: sign change of the signed distance at the interval ends, root by bisection;
//   - triangle: a different algorithm (plane intersection, then 2D barycentrics by signed areas);
//   - solid pairs: closest distances by golden-section search (capsules) or by distance formulas
//     different from the implementation's clamp-based ones.
// Tolerance band: a random case whose reference depth (or barycentric margin) lies within
// `band` of zero is "near-tangent": there the exact answer depends on rounding, and the test only
// checks that a reported hit is genuinely within the band of the object. Every case checks
// test == find.has_value() exactly. Near-tangent cases are deliberately mixed in (a quarter of
// the components are moved to graze the object) and counted.
#include "tessera/geometry/intersect_linear.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "reference_shapes.h"

namespace tessera {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
struct Tol;
template <>
struct Tol<float> {
  static constexpr double kBand = 2e-4;  // near-tangent band, in distance units (objects ~1)
  static constexpr double kPos = 2e-3;   // allowed error of entry/exit positions outside the band
};
template <>
struct Tol<double> {
  static constexpr double kBand = 1e-9;
  static constexpr double kPos = 1e-6;
};

Vec3d toD(const Vec3f& v) {
  return vecCast<double>(v);
}
Vec3d toD(const Vec3d& v) {
  return v;
}

template <typename T>
struct Rng {
  explicit Rng(uint64_t seed) : g(seed) {}
  std::mt19937_64 g;
  T uni(double a, double b) { return T(std::uniform_real_distribution<double>(a, b)(g)); }
  Vec3<T> vec(double a, double b) { return {uni(a, b), uni(a, b), uni(a, b)}; }
  Vec3<T> unit() {
    for (;;) {
      Vec3<T> v = vec(-1, 1);
      T l2 = lengthSquared(v);
      if (l2 > T(0.01) && l2 <= 1) return normalize(v);
    }
  }
  int index(int n) { return std::uniform_int_distribution<int>(0, n - 1)(g); }
};

// ---- reference along a linear component ---------------------------------------------------------

struct LinearD {
  Vec3d o, d;
  double tmin, tmax;
  Vec3d at(double t) const { return o + d * t; }
};
template <typename T>
LinearD toD(const LinearT<T>& l) {
  return {toD(l.origin), toD(l.direction), double(l.tmin), double(l.tmax)};
}

struct Reference {
  double depth;  // min of f over the interval
  double tDeep;  // where
  double entry, exit;
};

// f convex along the component; the window bounds infinite intervals (objects sit near the
// origin, components start within a few units of it).
template <typename F>
Reference referenceAlong(const LinearD& l, F&& f) {
  const double w = 100 / length(l.d);
  const double a = std::max(l.tmin, -w), b = std::min(l.tmax, w);
  auto g = [&](double t) { return f(l.at(t)); };
  constexpr int kSamples = 64;
  int best = 0;
  double bestF = kInf;
  for (int k = 0; k <= kSamples; ++k) {
    const double v = g(a + (b - a) * k / kSamples);
    if (v < bestF) bestF = v, best = k;
  }
  double lo = a + (b - a) * std::max(best - 1, 0) / kSamples;
  double hi = a + (b - a) * std::min(best + 1, kSamples) / kSamples;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 70; ++it) {
    const double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
    if (g(m1) <= g(m2))
      hi = m2;
    else
      lo = m1;
  }
  Reference r{};
  r.tDeep = (lo + hi) / 2;
  r.depth = g(r.tDeep);
  for (int k = 0; k <= kSamples; ++k) {  // a sample may be deeper than the refined point
    const double t = a + (b - a) * k / kSamples;
    if (g(t) < r.depth) r.depth = g(t), r.tDeep = t;
  }
  if (r.depth > 0) return r;
  auto bisect = [&](double in, double out) {
    for (int it = 0; it < 64; ++it) {
      const double m = (in + out) / 2;
      (g(m) <= 0 ? in : out) = m;
    }
    return (in + out) / 2;
  };
  r.entry = g(a) <= 0 ? a : bisect(r.tDeep, a);
  r.exit = g(b) <= 0 ? b : bisect(r.tDeep, b);
  return r;
}

// Numerical gradient of f, for moving components onto a tangent.
template <typename F>
Vec3d gradient(F&& f, const Vec3d& p) {
  const double h = 1e-6;
  return {(f(p + Vec3d{h, 0, 0}) - f(p - Vec3d{h, 0, 0})) / (2 * h),
          (f(p + Vec3d{0, h, 0}) - f(p - Vec3d{0, h, 0})) / (2 * h),
          (f(p + Vec3d{0, 0, h}) - f(p - Vec3d{0, 0, h})) / (2 * h)};
}

using reference::findVia;
using reference::testVia;
template <typename T>
LinearT<T> linearVia(int kind, const Vec3<T>& o, const Vec3<T>& d) {
  if (kind == 0) return toLinear(LineT<T>{o, d});
  if (kind == 1) return toLinear(RayT<T>{o, d});
  return toLinear(SegmentT<T>{o, o + d});
}

struct Stats {
  int cases = 0, hits = 0, misses = 0, band = 0, failures = 0;
  double maxPosError = 0;
};

// Runs `cases` random components against random objects. make(rng) gives an object and
// sdf(object) a double-precision signed-distance-like function of it.
template <typename T, typename Make, typename Sdf>
Stats runSolid(uint64_t seed, int cases, Make make, Sdf sdfOf) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    const auto obj = make(rng);
    const auto f = sdfOf(obj);
    const int kind = i % 3;
    Vec3<T> o = rng.vec(-3, 3);
    Vec3<T> d = rng.index(10) < 7 ? rng.vec(-1.2, 1.2) - o : rng.unit();
    d = d * rng.uni(0.3, 1.5);
    if (lengthSquared(d) == 0) continue;
    if (i % 4 == 1) {
      // Graze: move the line (a few Newton steps along the outward gradient at its deepest
      // point, which also works at the kinks of box-like f) until its depth is about ±band.
      const double delta = double(rng.uni(-3, 3)) * Tol<T>::kBand;
      for (int it = 0; it < 4; ++it) {
        const LinearD line{toD(o), toD(d), -kInf, kInf};
        const Reference r = referenceAlong(line, f);
        if (std::abs(r.depth - delta) < Tol<T>::kBand / 4) break;
        Vec3d gr = gradient(f, line.at(r.tDeep));
        const Vec3d du = normalize(line.d);
        gr = gr - du * dot(gr, du);
        const double g2 = dot(gr, gr);
        if (!(g2 > 1e-6)) break;
        o = vecCast<T>(toD(o) + gr * ((delta - r.depth) / g2));
      }
    }
    const LinearT<T> lin = linearVia(kind, o, d);
    const LinearD l = toD(lin);
    const auto hit = findVia(kind, o, d, obj);
    const bool test = testVia(kind, o, d, obj);
    ++st.cases;
    if (test != hit.has_value()) {
      ++st.failures;
      ADD_FAILURE() << "test/find disagree, case " << i;
      continue;
    }
    const Reference r = referenceAlong(l, f);
    const double dl = length(l.d);
    if (r.depth < -Tol<T>::kBand) {
      ++st.hits;
      if (!hit) {
        ++st.failures;
        ADD_FAILURE() << "missed a clear hit, case " << i << " depth " << r.depth << " kind "
                      << kind;
        continue;
      }
      const double e0 = std::abs(double(hit->t0) - r.entry) * dl;
      const double e1 = std::abs(double(hit->t1) - r.exit) * dl;
      const double e = std::max(std::isnan(e0) ? 0.0 : e0, std::isnan(e1) ? 0.0 : e1);
      // Infinite ends (a line starting inside cannot happen for bounded objects) compare equal.
      st.maxPosError = std::max(st.maxPosError, e);
      if (!(e <= Tol<T>::kPos)) {
        ++st.failures;
        ADD_FAILURE() << "entry/exit off by " << e << ", case " << i << " kind " << kind
                      << " find [" << hit->t0 << ", " << hit->t1 << "] ref [" << r.entry << ", "
                      << r.exit << "] depth " << r.depth;
      }
    } else if (r.depth > Tol<T>::kBand) {
      ++st.misses;
      if (hit) {
        ++st.failures;
        ADD_FAILURE() << "hit a clear miss, case " << i << " depth " << r.depth << " find ["
                      << hit->t0 << ", " << hit->t1 << "]";
      }
    } else {
      ++st.band;
      if (hit) {
        const double mid = f(l.at((double(hit->t0) + double(hit->t1)) / 2));
        if (!(mid <= 2 * Tol<T>::kBand)) {
          ++st.failures;
          ADD_FAILURE() << "near-tangent hit is outside the band: " << mid << ", case " << i;
        }
      }
    }
  }
  return st;
}

void report(const char* what, const Stats& s) {
  std::printf(
      "[ %s ] %d cases: %d clear hits, %d clear misses, %d near-tangent; max entry/exit "
      "error %.3g\n",
      what, s.cases, s.hits, s.misses, s.band, s.maxPosError);
}

// ---- random objects and their reference functions ----------------------------------------------

template <typename T>
SphereT<T> randomSphere(Rng<T>& rng) {
  return {rng.vec(-1, 1), rng.uni(0.1, 1.5)};
}
auto sphereSdf = [](const auto& s) {
  const Vec3d c = toD(s.center);
  const double r = double(s.radius);
  return [c, r](const Vec3d& p) { return length(p - c) - r; };
};

template <typename T>
AabbT<T> randomAabb(Rng<T>& rng) {
  const Vec3<T> c = rng.vec(-1, 1), e = rng.vec(0.05, 1.2);
  return {c - e, c + e};
}
double boxSdf(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d q = max(lo - p, p - hi);
  return std::max({q.x, q.y, q.z});
}
auto aabbSdf = [](const auto& b) {
  const Vec3d lo = toD(b.min), hi = toD(b.max);
  return [lo, hi](const Vec3d& p) { return boxSdf(p, lo, hi); };
};

template <typename T>
ObbT<T> randomObb(Rng<T>& rng) {
  ObbT<T> b;
  b.center = rng.vec(-1, 1);
  const Vec3<T> a0 = rng.unit();
  Vec3<T> a1 = rng.unit();
  a1 = normalize(a1 - a0 * dot(a0, a1));
  b.axis[0] = a0;
  b.axis[1] = a1;
  b.axis[2] = cross(a0, a1);
  b.extent = rng.vec(0.05, 1.2);
  return b;
}
auto obbSdf = [](const auto& b) {
  const Vec3d c = toD(b.center), a0 = toD(b.axis[0]), a1 = toD(b.axis[1]), a2 = toD(b.axis[2]);
  const Vec3d e = toD(b.extent);
  return [=](const Vec3d& p) {
    const Vec3d q = p - c;
    const Vec3d local{dot(a0, q), dot(a1, q), dot(a2, q)};
    return boxSdf(local, -e, e);
  };
};

Vec3d closestOnSegmentD(const Vec3d& a, const Vec3d& b, const Vec3d& p) {
  const Vec3d ab = b - a;
  const double l2 = dot(ab, ab);
  if (l2 == 0) return a;
  return a + ab * std::clamp(dot(p - a, ab) / l2, 0.0, 1.0);
}

template <typename T>
CapsuleT<T> randomCapsule(Rng<T>& rng) {
  const Vec3<T> c = rng.vec(-1, 1);
  const Vec3<T> h = rng.unit() * rng.uni(0, 1.2);
  return {{c - h, c + h}, rng.uni(0.05, 1)};
}
auto capsuleSdf = [](const auto& c) {
  const Vec3d a = toD(c.segment.p0), b = toD(c.segment.p1);
  const double r = double(c.radius);
  return [=](const Vec3d& p) { return length(p - closestOnSegmentD(a, b, p)) - r; };
};

// Planes tangent to a ball around a random centre, plus the six of a bounding cube so that the
// solid is bounded. Only `planes` is filled: the clipping reads nothing else.
template <typename T>
ConvexPolyhedronT<T> randomPolyhedron(Rng<T>& rng) {
  ConvexPolyhedronT<T> c;
  const Vec3<T> centre = rng.vec(-1, 1);
  const int n = 4 + rng.index(12);
  for (int i = 0; i < n; ++i) {
    const Vec3<T> u = rng.unit();
    c.planes.push_back({u, dot(u, centre) + rng.uni(0.2, 1.2)});
  }
  for (int i = 0; i < 6; ++i) {
    Vec3<T> u{};
    u[i / 2] = (i & 1) ? T(1) : T(-1);
    c.planes.push_back({u, dot(u, centre) + T(1.3)});
  }
  return c;
}
auto polyhedronSdf = [](const auto& c) {
  std::vector<std::pair<Vec3d, double>> planes;
  for (const auto& p : c.planes) planes.emplace_back(toD(p.normal), double(p.d));
  return [planes](const Vec3d& x) {
    double m = -kInf;
    for (const auto& [n, d] : planes) m = std::max(m, dot(n, x) - d);
    return m;
  };
};

// ---- randomised comparisons with the sampling reference
// -------------------------------------------

TEST(IntersectLinear, RaySphereEntryExitMatchSampling) {
  Stats d = runSolid<double>(101, 100000, randomSphere<double>, sphereSdf);
  Stats f = runSolid<float>(102, 50000, randomSphere<float>, sphereSdf);
  report("sphere double", d);
  report("sphere float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
  EXPECT_GT(d.band + f.band, 1000);  // the grazing mix reaches the band
}

TEST(IntersectLinear, LinearAabbSlabsMatchSampling) {
  Stats d = runSolid<double>(201, 100000, randomAabb<double>, aabbSdf);
  Stats f = runSolid<float>(202, 50000, randomAabb<float>, aabbSdf);
  report("aabb double", d);
  report("aabb float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

TEST(IntersectLinear, LinearObbSlabsMatchSampling) {
  Stats d = runSolid<double>(301, 100000, randomObb<double>, obbSdf);
  Stats f = runSolid<float>(302, 30000, randomObb<float>, obbSdf);
  report("obb double", d);
  report("obb float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

TEST(IntersectLinear, LinearCapsuleMatchesSampling) {
  Stats d = runSolid<double>(401, 100000, randomCapsule<double>, capsuleSdf);
  Stats f = runSolid<float>(402, 30000, randomCapsule<float>, capsuleSdf);
  report("capsule double", d);
  report("capsule float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

TEST(IntersectLinear, LinearConvexPolyhedronCyrusBeckMatchesSampling) {
  Stats d = runSolid<double>(501, 100000, randomPolyhedron<double>, polyhedronSdf);
  Stats f = runSolid<float>(502, 30000, randomPolyhedron<float>, polyhedronSdf);
  report("polyhedron double", d);
  report("polyhedron float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

// Plane: the signed distance is affine along the component; a root exists iff the values at the
// interval ends (limits for infinite ends) do not share a strict sign.
template <typename T>
Stats runPlane(uint64_t seed, int cases) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    const Vec3<T> n = rng.unit();
    const PlaneT<T> p{n, rng.uni(-1, 1)};
    const int kind = i % 3;
    Vec3<T> o = rng.vec(-3, 3);
    const Vec3<T> d = rng.unit() * rng.uni(0.3, 3);
    if (i % 4 == 1) {  // segment or ray end near the plane
      const T s = p.signedDistance(o + d) + T(rng.uni(-3, 3) * Tol<T>::kBand);
      o = o - n * s;
    }
    const LinearD l = toD(linearVia(kind, o, d));
    const auto hit = findVia(kind, o, d, p);
    ++st.cases;
    if (testVia(kind, o, d, p) != hit.has_value()) {
      ++st.failures;
      ADD_FAILURE() << "test/find disagree " << i;
      continue;
    }
    const Vec3d nd = toD(p.normal);
    auto f = [&](double t) { return dot(nd, l.at(t)) - double(p.d); };
    const double slope = dot(nd, l.d);
    auto endValue = [&](double t) {
      return std::isinf(t) ? (slope == 0 ? f(0) : (slope > 0) == (t > 0) ? kInf : -kInf) : f(t);
    };
    const double fa = endValue(l.tmin), fb = endValue(l.tmax);
    const double band = Tol<T>::kBand;
    const bool clearHit = (fa < -band && fb > band) || (fa > band && fb < -band);
    const bool clearMiss = (fa > band && fb > band) || (fa < -band && fb < -band);
    if (clearHit) {
      ++st.hits;
      if (!hit) {
        ++st.failures;
        ADD_FAILURE() << "plane: missed " << i;
        continue;
      }
      // Bisection for the root on a bounded bracket.
      double in = std::max(l.tmin, -1e6), out = std::min(l.tmax, 1e6);
      if ((f(in) > 0) == (f(out) > 0)) continue;  // root beyond the bracket: nearly parallel
      for (int it = 0; it < 200; ++it) {
        const double m = (in + out) / 2;
        ((f(m) > 0) == (f(in) > 0) ? in : out) = m;
      }
      const double err = std::abs(f(double(hit->t0)));  // residual: distance of the point
      st.maxPosError = std::max(st.maxPosError, err);
      if (!(hit->t0 == hit->t1 && err <= Tol<T>::kPos * (1 + std::abs(in) * length(l.d)))) {
        ++st.failures;
        ADD_FAILURE() << "plane: residual " << err << " case " << i;
      }
    } else if (clearMiss) {
      ++st.misses;
      if (hit) {
        ++st.failures;
        ADD_FAILURE() << "plane: false hit " << i;
      }
    } else {
      ++st.band;
    }
  }
  return st;
}

TEST(IntersectLinear, LinearPlaneRootMatchesSignChange) {
  Stats d = runPlane<double>(601, 100000);
  Stats f = runPlane<float>(602, 50000);
  report("plane double", d);
  report("plane float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

// ---- triangles --------------------------------------------------------------------------------

// The reference: intersect the triangle's plane, then barycentrics of the point by 2D signed
// areas in the projection that drops the normal's largest component.
struct TriRef {
  bool valid;  // not nearly parallel
  double t, b[3];
};
TriRef triangleReference(const LinearD& l, const Vec3d v[3]) {
  const Vec3d n = cross(v[1] - v[0], v[2] - v[0]);
  const double denom = dot(n, l.d);
  TriRef r{};
  if (std::abs(denom) < 1e-3 * length(n) * length(l.d)) return r;
  r.valid = true;
  r.t = dot(n, v[0] - l.o) / denom;
  const Vec3d p = l.at(r.t);
  const Vec3d an{std::abs(n.x), std::abs(n.y), std::abs(n.z)};
  const int drop = an.x >= an.y ? (an.x >= an.z ? 0 : 2) : (an.y >= an.z ? 1 : 2);
  const int i0 = (drop + 1) % 3, i1 = (drop + 2) % 3;
  auto area = [&](const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    return (b[i0] - a[i0]) * (c[i1] - a[i1]) - (b[i1] - a[i1]) * (c[i0] - a[i0]);
  };
  const double total = area(v[0], v[1], v[2]);
  r.b[0] = area(p, v[1], v[2]) / total;
  r.b[1] = area(v[0], p, v[2]) / total;
  r.b[2] = area(v[0], v[1], p) / total;
  return r;
}

template <typename T>
Stats runTriangle(uint64_t seed, int cases) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    TriangleT<T> tri{{rng.vec(-1.5, 1.5), rng.vec(-1.5, 1.5), rng.vec(-1.5, 1.5)}};
    if (tri.area() < T(0.05)) continue;
    const int kind = i % 3;
    const Vec3<T> o = rng.vec(-3, 3);
    Vec3<T> target = rng.vec(-1.5, 1.5);
    if (i % 4 == 1) {  // near an edge
      const int e = rng.index(3);
      target = lerp(tri.v[e], tri.v[(e + 1) % 3], rng.uni(0, 1)) + rng.vec(-1e-3, 1e-3);
    }
    const Vec3<T> d = (target - o) * rng.uni(0.5, 1.5);
    if (lengthSquared(d) == 0) continue;
    const LinearD l = toD(linearVia(kind, o, d));
    const auto hit = findVia(kind, o, d, tri);
    ++st.cases;
    if (testVia(kind, o, d, tri) != hit.has_value()) {
      ++st.failures;
      ADD_FAILURE() << "triangle: test/find disagree " << i;
      continue;
    }
    const Vec3d v[3] = {toD(tri.v[0]), toD(tri.v[1]), toD(tri.v[2])};
    const TriRef r = triangleReference(l, v);
    if (!r.valid) {
      ++st.band;
      continue;
    }
    const double dl = length(l.d), band = Tol<T>::kBand;
    const double margin =
        std::min({r.b[0], r.b[1], r.b[2], (r.t - l.tmin) * dl, (l.tmax - r.t) * dl});
    if (margin > band) {
      ++st.hits;
      if (!hit) {
        ++st.failures;
        ADD_FAILURE() << "triangle: missed " << i;
        continue;
      }
      const double e =
          std::max({std::abs(double(hit->t) - r.t) * dl, std::abs(double(hit->u) - r.b[1]),
                    std::abs(double(hit->v) - r.b[2])});
      st.maxPosError = std::max(st.maxPosError, e);
      if (!(e <= Tol<T>::kPos)) {
        ++st.failures;
        ADD_FAILURE() << "triangle: t/u/v off by " << e << " case " << i;
      }
    } else if (margin < -band) {
      ++st.misses;
      if (hit) {
        ++st.failures;
        ADD_FAILURE() << "triangle: false hit " << i;
      }
    } else {
      ++st.band;
    }
  }
  return st;
}

TEST(IntersectLinear, LinearTriangleMatchesPlaneThenBarycentricReference) {
  Stats d = runTriangle<double>(701, 100000);
  Stats f = runTriangle<float>(702, 50000);
  report("triangle double", d);
  report("triangle float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

// Two triangles sharing the edge a–b, consistently oriented (a, b, c) and (b, a, d) with c and d
// on opposite sides seen from the ray. Rays through points of the shared edge's interior — the
// point computed in T, so it lies a rounding error to one side — must hit at least one.
template <typename T>
int watertightMisses(uint64_t seed, int cases, int* counted) {
  Rng<T> rng(seed);
  int misses = 0;
  *counted = 0;
  for (int i = 0; i < cases; ++i) {
    const Vec3<T> a = rng.vec(-1, 1), b = rng.vec(-1, 1), c = rng.vec(-1, 1), d = rng.vec(-1, 1);
    const Vec3<T> target = lerp(a, b, rng.uni(0.01, 0.99));
    const Vec3<T> o = rng.vec(-4, 4);
    const Vec3<T> dir = (target - o) * rng.uni(0.5, 2);
    const TriangleT<T> t1{{a, b, c}}, t2{{b, a, d}};
    // Both faces turned the same way relative to the ray, clearly (not a silhouette edge).
    const Vec3d dd = toD(dir), ab = toD(b) - toD(a);
    const double s1 = dot(cross(ab, toD(c) - toD(a)), dd) / (length(ab) * length(dd));
    const double s2 = dot(cross(-ab, toD(d) - toD(b)), dd) / (length(ab) * length(dd));
    if (!(s1 * s2 > 0 && std::abs(s1) > 1e-2 && std::abs(s2) > 1e-2)) continue;
    ++*counted;
    const RayT<T> ray{o, dir};
    if (!testIntersection(ray, t1) && !testIntersection(ray, t2)) ++misses;
  }
  return misses;
}

TEST(IntersectLinear, RaysThroughSharedEdgeHitAtLeastOneTriangle) {
  int nf = 0, nd = 0;
  EXPECT_EQ(watertightMisses<float>(801, 100000, &nf), 0);
  EXPECT_EQ(watertightMisses<double>(802, 50000, &nd), 0);
  std::printf("[ watertight ] %d float and %d double rays through shared edges\n", nf, nd);
  EXPECT_GT(nf, 20000);
}

// Exactly on the shared edge: the ray hits the edge point itself in both triangles.
TEST(IntersectLinear, RayExactlyThroughSharedEdgeHitsBoth) {
  const Triangle3 t1{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, t2{{{1, 0, 0}, {0, 0, 0}, {0, -1, 0}}};
  for (float x : {0.125f, 0.25f, 0.5f, 0.75f}) {
    const Ray r{{x, 0, 5}, {0, 0, -1}};
    EXPECT_TRUE(testIntersection(r, t1)) << x;
    EXPECT_TRUE(testIntersection(r, t2)) << x;
  }
}

// ---- hand-computed cases: plane
// ------------------------------------------------------------------

TEST(IntersectLinear, PlaneHitsMissesParallelAndInPlane) {
  const Planed p{{0, 0, 1}, 2};  // z = 2
  auto hr = findIntersection(Rayd{{1, 1, 0}, {0, 0, 4}}, p);
  ASSERT_TRUE(hr);
  EXPECT_EQ(hr->t0, 0.5);
  EXPECT_EQ(hr->t1, 0.5);
  EXPECT_FALSE(testIntersection(Rayd{{1, 1, 0}, {0, 0, -1}}, p));  // pointing away
  EXPECT_TRUE(testIntersection(Lined{{1, 1, 0}, {0, 0, -1}}, p));  // the line still crosses
  EXPECT_EQ(findIntersection(Lined{{1, 1, 0}, {0, 0, -1}}, p)->t0, -2);
  EXPECT_FALSE(testIntersection(Segmentd{{0, 0, 0}, {0, 0, 1.5}}, p));  // stops short
  auto hs = findIntersection(Segmentd{{0, 0, 0}, {0, 0, 2}}, p);        // ends exactly on it
  ASSERT_TRUE(hs);
  EXPECT_EQ(hs->t0, 1);
  auto h0 = findIntersection(Segmentd{{0, 0, 2}, {0, 0, 7}}, p);  // starts on it
  ASSERT_TRUE(h0);
  EXPECT_EQ(h0->t0, 0);
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 1}, {1, 0, 0}}, p));  // parallel, off the plane
  auto in = findIntersection(Rayd{{0, 0, 2}, {1, 1, 0}}, p);       // lies in the plane
  ASSERT_TRUE(in);
  EXPECT_EQ(in->t0, 0);
  EXPECT_EQ(in->t1, kInf);
  auto inSeg = findIntersection(Segmentd{{0, 0, 2}, {3, 0, 2}}, p);
  ASSERT_TRUE(inSeg);
  EXPECT_EQ(inSeg->t0, 0);
  EXPECT_EQ(inSeg->t1, 1);
}

TEST(IntersectLinear, DegenerateInputsGiveDocumentedAnswers) {
  const Planed p{{0, 0, 1}, 2};
  // Zero direction: the point origin.
  auto onPlane = findIntersection(Rayd{{5, 5, 2}, {0, 0, 0}}, p);
  ASSERT_TRUE(onPlane);
  EXPECT_EQ(onPlane->t0, 0);
  EXPECT_EQ(onPlane->t1, kInf);
  EXPECT_FALSE(testIntersection(Rayd{{5, 5, 1}, {0, 0, 0}}, p));
  const Sphered s{{0, 0, 0}, 1};
  auto inside = findIntersection(Segmentd{{0.5, 0, 0}, {0.5, 0, 0}}, s);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->t0, 0);
  EXPECT_EQ(inside->t1, 1);
  auto lineInside = findIntersection(Lined{{0.5, 0, 0}, {0, 0, 0}}, s);
  ASSERT_TRUE(lineInside);
  EXPECT_EQ(lineInside->t0, -kInf);
  EXPECT_EQ(lineInside->t1, kInf);
  EXPECT_FALSE(testIntersection(Rayd{{2, 0, 0}, {0, 0, 0}}, s));
  const Aabbd box{{-1, -1, -1}, {1, 1, 1}};
  EXPECT_TRUE(testIntersection(Rayd{{0, 0, 0}, {0, 0, 0}}, box));
  EXPECT_FALSE(testIntersection(Rayd{{2, 0, 0}, {0, 0, 0}}, box));
  EXPECT_TRUE(testIntersection(Rayd{{0, 0, 0}, {0, 0, 0}}, Obbd::fromAabb(box)));
  const Capsuled cap{{{0, 0, 0}, {0, 0, 2}}, 0.5};
  EXPECT_TRUE(testIntersection(Rayd{{0.2, 0, 1}, {0, 0, 0}}, cap));
  EXPECT_FALSE(testIntersection(Rayd{{0.7, 0, 1}, {0, 0, 0}}, cap));
  const Triangle3d tri{{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}};
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {0, 0, 0}}, tri));
  // Empty and zero-size objects.
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {1, 0, 0}}, Sphered{}));
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {1, 0, 0}}, Aabbd{}));
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {1, 0, 0}}, Obbd{}));
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {1, 0, 0}}, ConvexPolyhedrond{}));
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {1, 0, 0}}, Capsuled{{}, -1}));
  auto point = findIntersection(Rayd{{-3, 0, 0}, {1, 0, 0}}, Sphered{{0, 0, 0}, 0});
  ASSERT_TRUE(point);  // through a zero-radius sphere
  EXPECT_EQ(point->t0, 3);
  EXPECT_EQ(point->t1, 3);
  EXPECT_FALSE(testIntersection(Rayd{{-3, 1e-9, 0}, {1, 0, 0}}, Sphered{{0, 0, 0}, 0}));
  auto flat = findIntersection(Rayd{{0, 0, -3}, {0, 0, 1}}, Aabbd{{-1, -1, 0}, {1, 1, 0}});
  ASSERT_TRUE(flat);  // through a flat box
  EXPECT_EQ(flat->t0, 3);
  EXPECT_EQ(flat->t1, 3);
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 1}, {0, 0, -1}},
                                Triangle3d{{{0, 0, 0}, {1, 1, 0}, {2, 2, 0}}}));      // degenerate
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {1, 0, 0}}, Planed{{0, 0, 0}, 0}));  // no normal
  // NaN and infinity: no hit, no crash.
  const Vec3d nan{kNaN, 0, 0};
  EXPECT_FALSE(testIntersection(Rayd{nan, {1, 0, 0}}, p));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, nan}, s));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, nan}, box));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {kInf, 0, 0}}, box));
  EXPECT_FALSE(testIntersection(Rayd{nan, {0, 0, 1}}, tri));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {1, 0, 0}}, Sphered{nan, 1}));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {1, 0, 0}}, Sphered{{0, 0, 0}, kNaN}));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {1, 0, 0}}, Aabbd{{kNaN, -1, -1}, {1, 1, 1}}));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 5}, {0, 0, -1}},
                                Triangle3d{{{kNaN, -1, 0}, {1, -1, 0}, {0, 1, 0}}}));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {1, 0, 0}}, Planed{{kNaN, 0, 0}, 0}));
  ConvexPolyhedrond nanPoly;
  nanPoly.planes.push_back({{kNaN, 0, 0}, 1});
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {1, 0, 0}}, nanPoly));
  EXPECT_FALSE(testIntersection(Rayd{{0, 0, 0}, {1, 0, 0}}, Capsuled{{nan, {0, 0, 1}}, 1}));
}

// ---- hand-computed cases: sphere, boxes, capsule, polyhedron, triangle ------------------------

TEST(IntersectLinear, SphereEntryExitTangencyAndInside) {
  const Sphered s{{0, 0, 0}, 2};
  auto h = findIntersection(Rayd{{-5, 0, 0}, {1, 0, 0}}, s);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->t0, 3);
  EXPECT_EQ(h->t1, 7);
  auto inside = findIntersection(Rayd{{0, 0, 0}, {0, 2, 0}}, s);  // starts inside
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->t0, 0);
  EXPECT_EQ(inside->t1, 1);
  auto tangent = findIntersection(Lined{{-5, 2, 0}, {1, 0, 0}}, s);  // grazes at (0, 2, 0)
  ASSERT_TRUE(tangent);
  EXPECT_EQ(tangent->t0, 5);
  EXPECT_EQ(tangent->t1, 5);
  EXPECT_FALSE(testIntersection(Lined{{-5, 2.0000001, 0}, {1, 0, 0}}, s));
  EXPECT_FALSE(testIntersection(Rayd{{5, 0, 0}, {1, 0, 0}}, s));      // behind the ray
  auto ends = findIntersection(Segmentd{{-5, 0, 0}, {-2, 0, 0}}, s);  // ends on the surface
  ASSERT_TRUE(ends);
  EXPECT_EQ(ends->t0, 1);
  EXPECT_EQ(ends->t1, 1);
  EXPECT_FALSE(testIntersection(Segmentd{{-5, 0, 0}, {-2.001, 0, 0}}, s));
}

TEST(IntersectLinear, AabbSlabsFacesEdgesAndParallelComponents) {
  const Aabbd b{{0, 0, 0}, {2, 1, 1}};
  auto h = findIntersection(Rayd{{-1, 0.5, 0.5}, {1, 0, 0}}, b);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->t0, 1);
  EXPECT_EQ(h->t1, 3);
  auto face = findIntersection(Rayd{{-1, 1, 0.5}, {1, 0, 0}}, b);  // parallel, in the face y = 1
  ASSERT_TRUE(face);
  EXPECT_EQ(face->t0, 1);
  EXPECT_EQ(face->t1, 3);
  EXPECT_FALSE(testIntersection(Rayd{{-1, 1.0000001, 0.5}, {1, 0, 0}}, b));
  // Touches only the edge x = y = 0.
  auto edge = findIntersection(Lined{{-1, 1, 0.5}, {1, -1, 0}}, b);
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->t0, 1);
  EXPECT_EQ(edge->t1, 1);
  auto diag = findIntersection(Rayd{{-1, -1, -1}, {1, 1, 1}}, Aabbd{{0, 0, 0}, {1, 1, 1}});
  ASSERT_TRUE(diag);  // through two corners
  EXPECT_EQ(diag->t0, 1);
  EXPECT_EQ(diag->t1, 2);
  auto inside = findIntersection(Rayd{{1, 0.5, 0.5}, {0, 0, -1}}, b);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->t0, 0);
  EXPECT_EQ(inside->t1, 0.5);
  auto ends = findIntersection(Segmentd{{-1, 0.5, 0.5}, {0, 0.5, 0.5}}, b);
  ASSERT_TRUE(ends);
  EXPECT_EQ(ends->t0, 1);
  EXPECT_EQ(ends->t1, 1);
  // −0 direction components are parallel too.
  EXPECT_TRUE(testIntersection(Rayd{{-1, 0.5, 0.5}, {1, -0.0, -0.0}}, b));
  EXPECT_FALSE(testIntersection(Rayd{{-1, 0.5, 0.5}, {-1, 0, 0}}, b));
}

TEST(IntersectLinear, ObbSlabsInBoxCoordinates) {
  Obbd b;
  b.center = {1, 1, 0};
  const double s = std::sqrt(0.5);
  b.axis[0] = {s, s, 0};
  b.axis[1] = {-s, s, 0};
  b.axis[2] = {0, 0, 1};
  b.extent = {std::sqrt(2.0), 0.5, 1};
  // Along the box's long axis from (−1, −1, 0): enters at (0, 0, 0), leaves at (2, 2, 0).
  auto h = findIntersection(Rayd{{-1, -1, 0}, {1, 1, 0}}, b);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t0, 1, 1e-15);
  EXPECT_NEAR(h->t1, 3, 1e-15);
  EXPECT_FALSE(testIntersection(Rayd{{-1, -1, 0}, {-1, -1, 0}}, b));
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 1.5}, {1, 1, 0}}, b));  // parallel above the top
  auto top = findIntersection(Lined{{0, 0, 1}, {1, 1, 0}}, b);       // in the top face
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->t0, 0, 1e-15);
  EXPECT_NEAR(top->t1, 2, 1e-15);
}

TEST(IntersectLinear, CapsuleCylinderCapsAndAxisParallel) {
  const Capsuled c{{{0, 0, 0}, {0, 0, 4}}, 1};
  auto side = findIntersection(Rayd{{-3, 0, 2}, {1, 0, 0}}, c);  // through the cylinder
  ASSERT_TRUE(side);
  EXPECT_EQ(side->t0, 2);
  EXPECT_EQ(side->t1, 4);
  auto axial = findIntersection(Lined{{0, 0, -3}, {0, 0, 1}}, c);  // along the axis: caps
  ASSERT_TRUE(axial);
  EXPECT_EQ(axial->t0, 2);
  EXPECT_EQ(axial->t1, 8);
  auto cap = findIntersection(Rayd{{-3, 0, 5}, {1, 0, 0}}, c);  // grazes the top cap's pole
  ASSERT_TRUE(cap);
  EXPECT_EQ(cap->t0, 3);
  EXPECT_EQ(cap->t1, 3);
  auto tangent = findIntersection(Lined{{-3, 1, 2}, {1, 0, 0}}, c);  // tangent to the cylinder
  ASSERT_TRUE(tangent);
  EXPECT_EQ(tangent->t0, 3);
  EXPECT_EQ(tangent->t1, 3);
  EXPECT_FALSE(testIntersection(Lined{{-3, 1.001, 2}, {1, 0, 0}}, c));
  auto sphereLike =
      findIntersection(Rayd{{-3, 0, 0}, {1, 0, 0}}, Capsuled{{{0, 0, 0}, {0, 0, 0}}, 1});
  ASSERT_TRUE(sphereLike);
  EXPECT_EQ(sphereLike->t0, 2);
  EXPECT_EQ(sphereLike->t1, 4);
  auto inside = findIntersection(Segmentd{{0, 0, 2}, {0, 0, 3}}, c);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->t0, 0);
  EXPECT_EQ(inside->t1, 1);
}

TEST(IntersectLinear, ConvexPolyhedronClipsAgainstFacePlanes) {
  ConvexPolyhedrond cube;
  for (int k = 0; k < 8; ++k)
    cube.vertices.push_back({double(k & 1), double((k >> 1) & 1), double(k >> 2)});
  cube.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  cube.derive();
  auto h = findIntersection(Rayd{{-1, 0.5, 0.5}, {1, 0, 0}}, cube);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t0, 1, 1e-15);
  EXPECT_NEAR(h->t1, 2, 1e-15);
  auto face = findIntersection(Rayd{{-1, 1, 0.5}, {1, 0, 0}}, cube);  // in the face y = 1
  ASSERT_TRUE(face);
  EXPECT_NEAR(face->t0, 1, 1e-15);
  EXPECT_FALSE(testIntersection(Rayd{{-1, 1.001, 0.5}, {1, 0, 0}}, cube));
  EXPECT_FALSE(testIntersection(Segmentd{{-1, 0.5, 0.5}, {-0.001, 0.5, 0.5}}, cube));
  auto inside = findIntersection(Segmentd{{0.5, 0.5, 0.5}, {0.5, 0.5, 3}}, cube);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->t0, 0);
  EXPECT_NEAR(inside->t1, 0.2, 1e-15);
}

TEST(IntersectLinear, TriangleHitBarycentricsEdgesAndParallel) {
  const Triangle3d t{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
  auto h = findIntersection(Rayd{{1, 2, 3}, {0, 0, -1}}, t);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->t, 3);
  EXPECT_EQ(h->u, 0.25);
  EXPECT_EQ(h->v, 0.5);
  auto back = findIntersection(Rayd{{1, 2, -3}, {0, 0, 2}}, t);  // from behind: two-sided
  ASSERT_TRUE(back);
  EXPECT_EQ(back->t, 1.5);
  auto edge = findIntersection(Rayd{{2, 0, 1}, {0, 0, -1}}, t);  // on the edge v0–v1
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->u, 0.5);
  EXPECT_EQ(edge->v, 0);
  EXPECT_TRUE(testIntersection(Rayd{{4, 0, 1}, {0, 0, -1}}, t));       // at a vertex
  EXPECT_TRUE(testIntersection(Rayd{{2, 2, 1}, {0, 0, -1}}, t));       // on the hypotenuse
  EXPECT_FALSE(testIntersection(Rayd{{2.001, 2, 1}, {0, 0, -1}}, t));  // just outside it
  EXPECT_FALSE(testIntersection(Rayd{{1, 1, 1}, {0, 0, 1}}, t));       // pointing away
  EXPECT_TRUE(testIntersection(Lined{{1, 1, 1}, {0, 0, 1}}, t));
  EXPECT_FALSE(testIntersection(Segmentd{{1, 1, 2}, {1, 1, 0.5}}, t));  // stops short
  auto ends = findIntersection(Segmentd{{1, 1, 2}, {1, 1, 0}}, t);      // ends on it
  ASSERT_TRUE(ends);
  EXPECT_EQ(ends->t, 1);
  EXPECT_FALSE(testIntersection(Lined{{-1, 1, 0}, {1, 0, 0}}, t));  // in the plane: parallel
  EXPECT_FALSE(testIntersection(Lined{{-1, 1, 1}, {1, 0, 0}}, t));
}

// ---- plane classification and plane tests
// --------------------------------------------------------

TEST(IntersectLinear, PlaneClassifiesObbAndTriangleLikeFrustum) {
  const Planed p{{0, 0, 1}, 0};  // inside is z ≥ 0
  Obbd b = Obbd::fromAabb(Aabbd{{-1, -1, 1}, {1, 1, 3}});
  EXPECT_EQ(classify(p, b), PlaneSide::kInside);
  b = Obbd::fromAabb(Aabbd{{-1, -1, 0}, {1, 1, 2}});  // touching from the positive side
  EXPECT_EQ(classify(p, b), PlaneSide::kInside);
  EXPECT_TRUE(testIntersection(p, b));
  b = Obbd::fromAabb(Aabbd{{-1, -1, -2}, {1, 1, 0}});  // touching from the negative side
  EXPECT_EQ(classify(p, b), PlaneSide::kStraddling);
  EXPECT_TRUE(testIntersection(p, b));
  b = Obbd::fromAabb(Aabbd{{-1, -1, -3}, {1, 1, -1}});
  EXPECT_EQ(classify(p, b), PlaneSide::kOutside);
  EXPECT_FALSE(testIntersection(p, b));
  EXPECT_EQ(classify(p, Obbd{}), PlaneSide::kOutside);
  EXPECT_FALSE(testIntersection(p, Obbd{}));
  // A box rotated 45° about x: projected radius √2 along z.
  Obbd r;
  r.center = {0, 0, 1.5};
  const double s = std::sqrt(0.5);
  r.axis[1] = {0, s, s};
  r.axis[2] = {0, -s, s};
  r.extent = {1, 1, 1};
  EXPECT_EQ(classify(p, r), PlaneSide::kInside);
  r.center.z = 1.4;
  EXPECT_EQ(classify(p, r), PlaneSide::kStraddling);

  EXPECT_EQ(classify(p, Triangle3d{{{0, 0, 1}, {1, 0, 2}, {0, 1, 0}}}), PlaneSide::kInside);
  EXPECT_EQ(classify(p, Triangle3d{{{0, 0, -1}, {1, 0, -2}, {0, 1, 0}}}), PlaneSide::kStraddling);
  EXPECT_EQ(classify(p, Triangle3d{{{0, 0, -1}, {1, 0, -2}, {0, 1, -0.1}}}), PlaneSide::kOutside);
  EXPECT_EQ(classify(p, Triangle3d{{{0, 0, -1}, {1, 0, 2}, {0, 1, 0}}}), PlaneSide::kStraddling);
  EXPECT_EQ(classify(p, Triangle3d{{{kNaN, 0, -1}, {1, 0, -2}, {0, 1, -1}}}),
            PlaneSide::kStraddling);
  EXPECT_TRUE(testIntersection(p, Triangle3d{{{0, 0, 0}, {1, 0, 2}, {0, 1, 1}}}));
  EXPECT_FALSE(testIntersection(p, Triangle3d{{{0, 0, 0.1}, {1, 0, 2}, {0, 1, 1}}}));
  EXPECT_FALSE(testIntersection(p, Triangle3d{{{kNaN, 0, 0}, {1, 0, 0}, {0, 1, 0}}}));

  EXPECT_TRUE(testIntersection(p, Sphered{{5, 5, 1}, 1}));  // tangent
  EXPECT_FALSE(testIntersection(p, Sphered{{5, 5, 1.01}, 1}));
  EXPECT_FALSE(testIntersection(p, Sphered{}));
  EXPECT_TRUE(testIntersection(p, Aabbd{{0, 0, -1}, {1, 1, 0}}));
  EXPECT_FALSE(testIntersection(p, Aabbd{{0, 0, 0.5}, {1, 1, 1}}));
  EXPECT_FALSE(testIntersection(p, Aabbd{}));
}

// Classification against brute force over the corners / vertices, and agreement of the float
// OBB classification with frustum.h's AABB one on axis-aligned boxes.
TEST(IntersectLinear, PlaneClassificationEqualsCornerBruteForce) {
  Rng<double> rng(901);
  int straddles = 0;
  for (int i = 0; i < 100000; ++i) {
    const Planed p{rng.unit(), rng.uni(-1, 1)};
    const Obbd b = randomObb(rng);
    double lo = kInf, hi = -kInf;
    for (int k = 0; k < 8; ++k) {
      const double s = p.signedDistance(b.corner(k));
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    const PlaneSide side = classify(p, b);
    if (lo > 1e-12) {
      EXPECT_EQ(side, PlaneSide::kInside) << i;
    }
    if (hi < -1e-12) {
      EXPECT_EQ(side, PlaneSide::kOutside) << i;
    }
    if (lo < -1e-12 && hi > 1e-12) {
      EXPECT_EQ(side, PlaneSide::kStraddling) << i;
    }
    if (std::abs(lo) > 1e-12 && std::abs(hi) > 1e-12) {
      EXPECT_EQ(testIntersection(p, b), lo < 0 && hi > 0) << i;
    }
    straddles += side == PlaneSide::kStraddling;

    const Triangle3d t{{rng.vec(-2, 2), rng.vec(-2, 2), rng.vec(-2, 2)}};
    const double a = p.signedDistance(t.v[0]), c = p.signedDistance(t.v[1]),
                 d = p.signedDistance(t.v[2]);
    const PlaneSide ts = classify(p, t);
    EXPECT_EQ(ts, a >= 0 && c >= 0 && d >= 0 ? PlaneSide::kInside
                  : a < 0 && c < 0 && d < 0  ? PlaneSide::kOutside
                                             : PlaneSide::kStraddling);
    EXPECT_EQ(testIntersection(p, t), std::min({a, c, d}) <= 0 && std::max({a, c, d}) >= 0);
  }
  EXPECT_GT(straddles, 1000);
  Rng<float> rf(902);
  for (int i = 0; i < 20000; ++i) {
    const Plane p{rf.unit(), rf.uni(-1, 1)};
    const Aabb a = randomAabb(rf);
    const PlaneSide mine = classify(p, Obb::fromAabb(a)), theirs = classify(p, a);
    // Same formula up to the rounding of the centre/extent; compare away from the boundary.
    const Vec3f c = a.center(), e = a.extent() * 0.5f;
    const float dist = p.signedDistance(c);
    const float rho =
        std::abs(p.normal.x) * e.x + std::abs(p.normal.y) * e.y + std::abs(p.normal.z) * e.z;
    if (std::abs(std::abs(dist) - rho) > 1e-5f) {
      EXPECT_EQ(mine, theirs) << i;
    }
  }
}

// ---- solid pairs
// ------------------------------------------------------------------------------------

TEST(IntersectLinear, SpherePairsContactHandComputed) {
  auto c = findIntersection(Sphered{{0, 0, 0}, 2}, Sphered{{3, 0, 0}, 2});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->normal, (Vec3d{1, 0, 0}));
  EXPECT_EQ(c->depth, 1);
  EXPECT_EQ(c->point, (Vec3d{1.5, 0, 0}));
  auto touch = findIntersection(Sphered{{0, 0, 0}, 1}, Sphered{{0, 2, 0}, 1});
  ASSERT_TRUE(touch);
  EXPECT_EQ(touch->depth, 0);
  EXPECT_EQ(touch->point, (Vec3d{0, 1, 0}));
  EXPECT_FALSE(testIntersection(Sphered{{0, 0, 0}, 1}, Sphered{{0, 2.001, 0}, 1}));
  auto same = findIntersection(Sphered{{1, 1, 1}, 1}, Sphered{{1, 1, 1}, 0.5});
  ASSERT_TRUE(same);  // coincident centres: +z by convention
  EXPECT_EQ(same->normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(same->depth, 1.5);
  EXPECT_FALSE(testIntersection(Sphered{}, Sphered{{0, 0, 0}, 1}));
  EXPECT_TRUE(testIntersection(Sphered{{0, 0, 0}, 0}, Sphered{{0, 0, 0}, 0}));

  const Aabbd box{{0, 0, 0}, {2, 2, 2}};
  auto sb = findIntersection(Sphered{{3, 1, 1}, 1.5}, box);  // outside, facing +x face
  ASSERT_TRUE(sb);
  EXPECT_EQ(sb->normal, (Vec3d{-1, 0, 0}));
  EXPECT_EQ(sb->depth, 0.5);
  EXPECT_EQ(sb->point, (Vec3d{1.75, 1, 1}));
  auto in = findIntersection(Sphered{{1.75, 1, 1}, 0.5}, box);  // centre inside, near +x face
  ASSERT_TRUE(in);
  EXPECT_EQ(in->normal, (Vec3d{-1, 0, 0}));
  EXPECT_EQ(in->depth, 0.75);
  EXPECT_TRUE(testIntersection(Sphered{{3, 3, 1}, std::sqrt(2.0)}, box));  // touches the edge
  EXPECT_FALSE(testIntersection(Sphered{{3, 3, 1}, 1.414}, box));
  EXPECT_FALSE(testIntersection(Sphered{{1, 1, 1}, 1}, Aabbd{}));

  const Obbd ob = Obbd::fromAabb(box);
  auto so = findIntersection(Sphered{{3, 1, 1}, 1.5}, ob);
  ASSERT_TRUE(so);
  EXPECT_EQ(so->normal, (Vec3d{-1, 0, 0}));
  EXPECT_EQ(so->depth, 0.5);
  EXPECT_EQ(so->point, (Vec3d{1.75, 1, 1}));

  const Triangle3d tri{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
  auto st = findIntersection(Sphered{{1, 1, 0.5}, 1}, tri);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->normal, (Vec3d{0, 0, -1}));
  EXPECT_EQ(st->depth, 0.5);
  EXPECT_TRUE(testIntersection(Sphered{{-1, 1, 0}, 1}, tri));  // touches the edge x = 0
  EXPECT_FALSE(testIntersection(Sphered{{-1.001, 1, 0}, 1}, tri));
  EXPECT_TRUE(
      testIntersection(Sphered{{1, 1, 0}, 0}, Triangle3d{{{0, 0, 0}, {1, 1, 0}, {2, 2, 0}}}));

  EXPECT_TRUE(testIntersection(Aabbd{{0, 0, 0}, {1, 1, 1}}, Aabbd{{1, 0, 0}, {2, 1, 1}}));
  EXPECT_FALSE(testIntersection(Aabbd{{0, 0, 0}, {1, 1, 1}}, Aabbd{{1.5, 0, 0}, {2, 1, 1}}));
  EXPECT_FALSE(testIntersection(Aabbd{}, Aabbd{{0, 0, 0}, {1, 1, 1}}));
}

TEST(IntersectLinear, CapsulePairsContactHandComputed) {
  const Capsuled a{{{0, 0, 0}, {4, 0, 0}}, 1};
  const Capsuled b{{{2, -3, 1.5}, {2, 3, 1.5}}, 1};  // crosses above a, 1.5 apart
  auto c = findIntersection(a, b);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->normal, (Vec3d{0, 0, 1}));
  EXPECT_EQ(c->depth, 0.5);
  EXPECT_EQ(c->point, (Vec3d{2, 0, 0.75}));
  EXPECT_FALSE(testIntersection(a, Capsuled{{{2, -3, 2.01}, {2, 3, 2.01}}, 1}));
  EXPECT_TRUE(testIntersection(a, Capsuled{{{6, 0, 0}, {9, 0, 0}}, 1}));  // end caps touch
  // Parallel, overlapping: depth from the common distance.
  auto par = findIntersection(a, Capsuled{{{1, 1, 0}, {3, 1, 0}}, 0.5});
  ASSERT_TRUE(par);
  EXPECT_EQ(par->depth, 0.5);
  EXPECT_EQ(par->normal, (Vec3d{0, 1, 0}));
  auto cs = findIntersection(a, Sphered{{5, 0, 0}, 0.5});  // beyond the end cap
  ASSERT_TRUE(cs);
  EXPECT_EQ(cs->normal, (Vec3d{1, 0, 0}));
  EXPECT_EQ(cs->depth, 0.5);
  EXPECT_EQ(cs->point, (Vec3d{4.75, 0, 0}));
  EXPECT_FALSE(testIntersection(a, Sphered{{2, 2, 0}, 0.99}));
  EXPECT_FALSE(testIntersection(a, Sphered{}));
  EXPECT_FALSE(testIntersection(Capsuled{{}, -1}, a));
}

// Random pairs against reference distances. Capsules: golden-section search of the distance
// from points of A's segment to B (convex in A's parameter).
double segmentDistance(const Vec3d& a0, const Vec3d& a1, const Vec3d& b0, const Vec3d& b1) {
  auto g = [&](double s) {
    const Vec3d p = lerp(a0, a1, s);
    return length(p - closestOnSegmentD(b0, b1, p));
  };
  double lo = 0, hi = 1;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100; ++it) {
    const double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
    (g(m1) <= g(m2) ? hi : lo) = g(m1) <= g(m2) ? m2 : m1;
  }
  return std::min({g((lo + hi) / 2), g(0), g(1)});
}

// Distance of p to the triangle by brute force over its features: the plane projection when it
// falls inside, else the three edges.
double triangleDistance(const Vec3d v[3], const Vec3d& p) {
  const Vec3d n = normalize(cross(v[1] - v[0], v[2] - v[0]));
  const Vec3d q = p - n * dot(n, p - v[0]);
  bool inside = true;
  for (int i = 0; i < 3; ++i)
    inside = inside && dot(cross(v[(i + 1) % 3] - v[i], q - v[i]), n) >= 0;
  double d = inside ? std::abs(dot(n, p - v[0])) : kInf;
  for (int i = 0; i < 3; ++i)
    d = std::min(d, length(p - closestOnSegmentD(v[i], v[(i + 1) % 3], p)));
  return d;
}

template <typename T>
int runPairs(uint64_t seed, int cases, int* bandCount) {
  Rng<T> rng(seed);
  int failures = 0;
  const double band = Tol<T>::kBand, tol = Tol<T>::kPos;
  auto check = [&](const char* what, int i, double gap, bool test, bool find) {
    // gap = reference distance − sum of radii (≤ 0: intersecting)
    if (test != find) {
      ++failures;
      ADD_FAILURE() << what << ": test/find disagree " << i;
    }
    if (std::abs(gap) <= band) {
      ++*bandCount;
      return;
    }
    if (test != (gap < 0)) {
      ++failures;
      ADD_FAILURE() << what << ": wrong answer " << i << " gap " << gap;
    }
  };
  for (int i = 0; i < cases; ++i) {
    const SphereT<T> s{rng.vec(-2, 2), rng.uni(0.05, 1.5)};
    {  // sphere–sphere
      const SphereT<T> t{rng.vec(-2, 2), rng.uni(0.05, 1.5)};
      const double gap =
          length(toD(s.center) - toD(t.center)) - double(s.radius) - double(t.radius);
      const auto c = findIntersection(s, t);
      check("sphere-sphere", i, gap, testIntersection(s, t), c.has_value());
      if (c && std::abs(double(c->depth) + gap) > tol) {
        ++failures;
        ADD_FAILURE() << "sphere-sphere depth " << i;
      }
    }
    {  // sphere–AABB, by the outside distance length(max(lo − p, 0, p − hi))
      const AabbT<T> b = randomAabb(rng);
      const Vec3d p = toD(s.center);
      const Vec3d q = max(max(toD(b.min) - p, p - toD(b.max)), Vec3d{0, 0, 0});
      const double gap = length(q) - double(s.radius);
      const auto c = findIntersection(s, b);
      check("sphere-aabb", i, gap, testIntersection(s, b), c.has_value());
      // Inside the box the depth is r + distance to the nearest face.
      const double inner = -boxSdf(p, toD(b.min), toD(b.max));
      const double depth = inner > 0 ? double(s.radius) + inner : -gap;
      if (c && std::abs(double(c->depth) - depth) > tol) {
        ++failures;
        ADD_FAILURE() << "sphere-aabb depth " << i << " " << c->depth << " vs " << depth;
      }
    }
    {  // sphere–OBB
      const ObbT<T> b = randomObb(rng);
      const double f = obbSdf(b)(toD(s.center));
      // Outside distance of the box in its own frame by the same max(…, 0) formula.
      const Vec3d pl = toD(s.center) - toD(b.center);
      const Vec3d loc{dot(toD(b.axis[0]), pl), dot(toD(b.axis[1]), pl), dot(toD(b.axis[2]), pl)};
      const Vec3d e = toD(b.extent);
      const Vec3d q = max(max(-e - loc, loc - e), Vec3d{0, 0, 0});
      const double gap = length(q) - double(s.radius);
      const auto c = findIntersection(s, b);
      check("sphere-obb", i, gap, testIntersection(s, b), c.has_value());
      const double depth = f < 0 ? double(s.radius) - f : -gap;
      if (c && std::abs(double(c->depth) - depth) > tol) {
        ++failures;
        ADD_FAILURE() << "sphere-obb depth " << i;
      }
    }
    {  // sphere–triangle
      const TriangleT<T> t{{rng.vec(-2, 2), rng.vec(-2, 2), rng.vec(-2, 2)}};
      if (t.area() > T(0.01)) {
        const Vec3d v[3] = {toD(t.v[0]), toD(t.v[1]), toD(t.v[2])};
        const double gap = triangleDistance(v, toD(s.center)) - double(s.radius);
        const auto c = findIntersection(s, t);
        check("sphere-triangle", i, gap, testIntersection(s, t), c.has_value());
        if (c && std::abs(double(c->depth) + gap) > tol) {
          ++failures;
          ADD_FAILURE() << "sphere-triangle depth " << i;
        }
      }
    }
    {  // AABB–AABB by centre distance against half-extent sums
      const AabbT<T> a = randomAabb(rng), b = randomAabb(rng);
      double gap = -kInf;
      for (int k = 0; k < 3; ++k) {
        const double dc = std::abs((double(a.min[k]) + double(a.max[k])) / 2 -
                                   (double(b.min[k]) + double(b.max[k])) / 2);
        const double he =
            (double(a.max[k]) - double(a.min[k]) + double(b.max[k]) - double(b.min[k])) / 2;
        gap = std::max(gap, dc - he);
      }
      const bool test = testIntersection(a, b);
      check("aabb-aabb", i, gap, test, test);
    }
    {  // capsule–capsule and capsule–sphere
      const CapsuleT<T> a = randomCapsule(rng), b = randomCapsule(rng);
      const Vec3d a0 = toD(a.segment.p0), a1 = toD(a.segment.p1);
      const double dist = segmentDistance(a0, a1, toD(b.segment.p0), toD(b.segment.p1));
      const double gap = dist - double(a.radius) - double(b.radius);
      const auto c = findIntersection(a, b);
      check("capsule-capsule", i, gap, testIntersection(a, b), c.has_value());
      if (c) {
        const double pa = double(a.radius) - double(c->depth) / 2;
        const Vec3d onA = toD(c->point) - toD(c->normal) * pa;  // the closest point on A's axis
        const double off = length(onA - closestOnSegmentD(a0, a1, onA));
        if (std::abs(double(c->depth) + gap) > tol || off > tol ||
            std::abs(length(toD(c->normal)) - 1) > tol) {
          ++failures;
          ADD_FAILURE() << "capsule-capsule contact " << i;
        }
      }
      const double gs = length(toD(s.center) - closestOnSegmentD(a0, a1, toD(s.center))) -
                        double(a.radius) - double(s.radius);
      const auto cs = findIntersection(a, s);
      check("capsule-sphere", i, gs, testIntersection(a, s), cs.has_value());
      if (cs && std::abs(double(cs->depth) + gs) > tol) {
        ++failures;
        ADD_FAILURE() << "capsule-sphere depth " << i;
      }
    }
  }
  return failures;
}

TEST(IntersectLinear, SolidPairsMatchReferenceDistances) {
  int bd = 0, bf = 0;
  EXPECT_EQ(runPairs<double>(1001, 100000, &bd), 0);
  EXPECT_EQ(runPairs<float>(1002, 30000, &bf), 0);
  std::printf("[ pairs ] 130000 cases per pair type; near-contact band: %d double, %d float\n", bd,
              bf);
}

}  // namespace
}  // namespace tessera
