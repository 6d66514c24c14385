// Distance queries (src/tessera/geometry/distance.h): hand-computed cases for every pair and
// degenerate input, and randomised comparisons against references that do not share the
// library's case analysis:
//   - point–triangle: golden-section search over the barycentric u of the distance to the
//     triangle's "row" segment {u fixed, w ∈ [0, 1 − u]} (the row distance is convex in u);
//   - segment–segment: golden-section search over s of the distance from a(s) to segment b;
//   - segment–triangle: golden-section search over s of the point–triangle distance;
//   - triangle–triangle: separating-axis intersection test (seed 002 §9–11), then the minimum
//     over the 9 edge–edge and 6 vertex–face pairs (a different decomposition from the
//     library's six edge–triangle queries); plus a sampled upper bound;
//   - point–box: 0 when contained, else the minimum over the 12 boundary triangles; plus the
//     variational inequality (p − w)·(y − w) ≤ 0 over the 8 corners y, which characterises the
//     projection w onto the box.
// References run in double. Each random test also checks that the witnesses realise the
// returned distance and lie on their objects.
#include "tessera/geometry/distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

namespace tessera {
namespace {

using Rng = std::mt19937_64;

// ---------------------------------------------------------------------------------------------
// References (double).

// Minimum of a convex function on [lo, hi] by golden-section search, endpoints included.
template <typename F>
double goldenMin(F&& f, double lo, double hi, int iterations = 64) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double best = std::min(f(lo), f(hi));
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < iterations; ++i) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({best, f1, f2});
}

double refPointSegment(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const Vec3d d = b - a;
  const double dd = dot(d, d);
  double u = dd > 0 ? dot(p - a, d) / dd : 0;
  u = std::clamp(u, 0.0, 1.0);
  return length(p - (a + d * u));
}

double refPointTriangle(const Vec3d& p, const Triangle3d& t) {
  return goldenMin([&](double u) { return refPointSegment(p, t.at(u, 0), t.at(u, 1 - u)); }, 0, 1);
}

double refSegmentSegment(const Segmentd& a, const Segmentd& b) {
  return goldenMin([&](double s) { return refPointSegment(a.at(s), b.p0, b.p1); }, 0, 1);
}

double refSegmentTriangle(const Segmentd& s, const Triangle3d& t) {
  return goldenMin([&](double u) { return distance(s.at(u), t).distance; }, 0, 1);
}

// Separating axis test for two triangles: candidate axes are both normals, the nine edge
// cross products and the in-plane edge normals n × e (needed for coplanar triangles).
bool refTrianglesIntersect(const Triangle3d& a, const Triangle3d& b) {
  Vec3d ea[3], eb[3];
  for (int i = 0; i < 3; ++i) {
    ea[i] = a.v[(i + 1) % 3] - a.v[i];
    eb[i] = b.v[(i + 1) % 3] - b.v[i];
  }
  const Vec3d na = a.normalTimesTwiceArea(), nb = b.normalTimesTwiceArea();
  Vec3d axes[17];
  int n = 0;
  axes[n++] = na;
  axes[n++] = nb;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) axes[n++] = cross(ea[i], eb[j]);
  for (int i = 0; i < 3; ++i) {
    axes[n++] = cross(na, ea[i]);
    axes[n++] = cross(nb, eb[i]);
  }
  for (const Vec3d& axis : axes) {
    if (lengthSquared(axis) < 1e-30) continue;
    double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
    for (int i = 0; i < 3; ++i) {
      amin = std::min(amin, dot(axis, a.v[i]));
      amax = std::max(amax, dot(axis, a.v[i]));
      bmin = std::min(bmin, dot(axis, b.v[i]));
      bmax = std::max(bmax, dot(axis, b.v[i]));
    }
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

double refTriangleTriangle(const Triangle3d& a, const Triangle3d& b) {
  if (refTrianglesIntersect(a, b)) return 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    best = std::min(best, refPointTriangle(a.v[i], b));
    best = std::min(best, refPointTriangle(b.v[i], a));
    for (int j = 0; j < 3; ++j) {
      best =
          std::min(best, refSegmentSegment({a.v[i], a.v[(i + 1) % 3]}, {b.v[j], b.v[(j + 1) % 3]}));
    }
  }
  return best;
}

double refPointBox(const Vec3d& p, const Obbd& box) {
  if (box.contains(p)) return 0;
  // Faces as pairs of triangles over the corners (bit i of the corner index → +axis i).
  static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : kFaces) {
    const Vec3d c0 = box.corner(f[0]), c1 = box.corner(f[1]), c2 = box.corner(f[2]),
                c3 = box.corner(f[3]);
    best = std::min(best, refPointTriangle(p, Triangle3d{{c0, c1, c2}}));
    best = std::min(best, refPointTriangle(p, Triangle3d{{c0, c2, c3}}));
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Random configurations.

Vec3d uniformPoint(Rng& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}
double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
// 10^−k for k uniform in [lo, hi]: perturbations spanning many orders of magnitude.
double tiny(Rng& rng, double lo, double hi) {
  return std::pow(10.0, -uniform(rng, lo, hi));
}

Triangle3d randomTriangle(Rng& rng, const Vec3d& center, double scale) {
  return {{center + uniformPoint(rng, scale), center + uniformPoint(rng, scale),
           center + uniformPoint(rng, scale)}};
}

// A point of the triangle with barycentrics in the simplex (uniform-ish).
Vec3d pointInTriangle(Rng& rng, const Triangle3d& t) {
  double u = uniform(rng, 0, 1), w = uniform(rng, 0, 1);
  if (u + w > 1) {
    u = 1 - u;
    w = 1 - w;
  }
  return t.at(u, w);
}

// ---------------------------------------------------------------------------------------------
// Checks.

template <typename T>
Vec3<T> cast(const Vec3d& v) {
  return {T(v.x), T(v.y), T(v.z)};
}
template <typename T>
Vec3d toDouble(const Vec3<T>& v) {
  return {double(v.x), double(v.y), double(v.z)};
}
template <typename T>
Triangle3d toDouble(const TriangleT<T>& t) {
  return {{toDouble(t.v[0]), toDouble(t.v[1]), toDouble(t.v[2])}};
}
template <typename T>
Segmentd toDouble(const SegmentT<T>& s) {
  return {toDouble(s.p0), toDouble(s.p1)};
}

// Worst deviation over a run, with the case that produced it.
struct WorstError {
  double value = 0;
  int index = -1;
  void add(double e, int i) {
    if (e > value) {
      value = e;
      index = i;
    }
  }
};

struct RunStats {
  WorstError over;     // distance − reference (upper bound violated)
  WorstError under;    // reference − distance
  WorstError witness;  // witnesses: realisation and on-object errors
};

template <typename T>
void checkRealises(const DistanceResult<T>& r, int i, RunStats& st) {
  const double d = length(toDouble(r.closest[0]) - toDouble(r.closest[1]));
  st.witness.add(std::abs(d - double(r.distance)), i);
  st.witness.add(std::abs(double(r.squared) - double(r.distance) * double(r.distance)), i);
}

template <typename T>
void checkOnSegment(const SegmentT<T>& s, T param, const Vec3<T>& x, int i, RunStats& st) {
  if (!(param >= T(0) && param <= T(1))) st.witness.add(1e300, i);
  const Segmentd sd = toDouble(s);
  st.witness.add(length(sd.at(double(param)) - toDouble(x)), i);
}

template <typename T>
void checkOnTriangle(const TriangleT<T>& t, const Vec3<T>& b, const Vec3<T>& x, int i,
                     RunStats& st) {
  for (int k = 0; k < 3; ++k)
    if (!(b[k] >= T(0) && b[k] <= T(1))) st.witness.add(1e300, i);
  st.witness.add(std::abs(double(b.x) + double(b.y) + double(b.z) - 1), i);
  const Triangle3d td = toDouble(t);
  const Vec3d p = td.v[0] * double(b.x) + td.v[1] * double(b.y) + td.v[2] * double(b.z);
  st.witness.add(length(p - toDouble(x)), i);
}

void compare(double d, double ref, int i, RunStats& st) {
  st.over.add(d - ref, i);
  st.under.add(ref - d, i);
}

void expectWithin(const RunStats& st, double tol, double witnessTol) {
  EXPECT_LE(st.over.value, tol) << "distance above the reference, case " << st.over.index;
  EXPECT_LE(st.under.value, tol) << "distance below the reference, case " << st.under.index;
  EXPECT_LE(st.witness.value, witnessTol) << "witness off, case " << st.witness.index;
}

template <typename T>
constexpr bool kIsFloat = std::is_same_v<T, float>;
// Tolerances, for configurations of size ~1–4. The largest errors seen on these seeds are
// ~4e-14 (double) and ~2e-6 (float, witnesses ~5e-6); the bounds leave a margin of ~10.
template <typename T>
constexpr double kTol = kIsFloat<T> ? 2e-5 : 1e-12;
template <typename T>
constexpr double kWitnessTol = kIsFloat<T> ? 5e-5 : 1e-12;

// ---------------------------------------------------------------------------------------------
// Hand-computed cases.

constexpr double kExact = 1e-15;

const Triangle3d kUnitTri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};

void expectVecNear(const Vec3d& a, const Vec3d& b, double tol = kExact) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Distance, PointTriangleFaceEdgeAndVertexRegions) {
  // Face region: straight above the face.
  auto r = distance(Vec3d{0.25, 0.25, 2}, kUnitTri);
  EXPECT_NEAR(r.distance, 2, kExact);
  EXPECT_NEAR(r.squared, 4, kExact);
  expectVecNear(r.closest[1], {0.25, 0.25, 0});
  expectVecNear(r.bary, {0.5, 0.25, 0.25});
  // Vertex region of v0.
  r = distance(Vec3d{-1, -1, 0}, kUnitTri);
  EXPECT_NEAR(r.distance, std::sqrt(2.0), kExact);
  expectVecNear(r.closest[1], {0, 0, 0});
  expectVecNear(r.bary, {1, 0, 0});
  // Edge region of v0v1, below and out of the plane.
  r = distance(Vec3d{0.5, -2, 1}, kUnitTri);
  EXPECT_NEAR(r.distance, std::sqrt(5.0), kExact);
  expectVecNear(r.closest[1], {0.5, 0, 0});
  expectVecNear(r.bary, {0.5, 0.5, 0});
  // Edge region of the hypotenuse v1v2.
  r = distance(Vec3d{1, 1, 0}, kUnitTri);
  EXPECT_NEAR(r.distance, std::sqrt(0.5), kExact);
  expectVecNear(r.closest[1], {0.5, 0.5, 0});
  expectVecNear(r.bary, {0, 0.5, 0.5});
  // Vertex region of v2, beyond it along y.
  r = distance(Vec3d{0, 3, 0}, kUnitTri);
  EXPECT_NEAR(r.distance, 2, kExact);
  expectVecNear(r.bary, {0, 0, 1});
}

TEST(Distance, PointOnTheTriangleIsAtZeroDistance) {
  const Vec3d p{0.25, 0.5, 0};
  const auto r = distance(p, kUnitTri);
  EXPECT_EQ(r.distance, 0);
  EXPECT_EQ(r.closest[1], p);
  expectVecNear(r.bary, {0.25, 0.25, 0.5});
  EXPECT_EQ(distance(Vec3d{1, 0, 0}, kUnitTri).distance, 0);  // a vertex
}

TEST(Distance, DegenerateTriangleIsItsSegmentOrPoint) {
  // Collinear vertices: the segment (0,0,0)–(2,0,0).
  const Triangle3d line{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}};
  auto r = distance(Vec3d{1.5, 1, 0}, line);
  EXPECT_NEAR(r.distance, 1, kExact);
  expectVecNear(r.closest[1], {1.5, 0, 0});
  EXPECT_NEAR(r.bary.x + r.bary.y + r.bary.z, 1, kExact);
  r = distance(Vec3d{3, 0, 0}, line);
  EXPECT_NEAR(r.distance, 1, kExact);
  // All three vertices equal: a point.
  const Triangle3d point{{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}};
  r = distance(Vec3d{1, 1, 3}, point);
  EXPECT_EQ(r.distance, 2);
  EXPECT_EQ(r.closest[1], (Vec3d{1, 1, 1}));
}

TEST(Distance, SegmentSegmentSkewGivesTheCommonPerpendicular) {
  const Segmentd a{{0, 0, 0}, {2, 0, 0}};
  auto r = distance(a, Segmentd{{1, -1, 1}, {1, 1, 1}});
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_NEAR(r.param[0], 0.5, kExact);
  EXPECT_NEAR(r.param[1], 0.5, kExact);
  expectVecNear(r.closest[0], {1, 0, 0});
  expectVecNear(r.closest[1], {1, 0, 1});
  // Crossing: distance 0.
  r = distance(a, Segmentd{{1, -1, 0}, {1, 1, 0}});
  EXPECT_EQ(r.distance, 0);
  // Closest pair at an endpoint of each: a.p1 and b.p0.
  r = distance(a, Segmentd{{3, 0, 1}, {4, 2, 1}});
  EXPECT_NEAR(r.distance, std::sqrt(2.0), kExact);
  EXPECT_EQ(r.param[0], 1);
  EXPECT_EQ(r.param[1], 0);
}

TEST(Distance, SegmentSegmentParallelGivesTheRightDistanceAndSmallestFirstParameter) {
  const Segmentd a{{0, 0, 0}, {2, 0, 0}};
  // Disjoint along the common direction: the facing endpoints.
  auto r = distance(a, Segmentd{{3, 1, 0}, {4, 1, 0}});
  EXPECT_NEAR(r.distance, std::sqrt(2.0), kExact);
  EXPECT_EQ(r.param[0], 1);
  EXPECT_EQ(r.param[1], 0);
  // Overlapping over x ∈ [1, 2]: every pair there is a minimiser; smallest s is 0.5.
  r = distance(a, Segmentd{{1, 1, 0}, {3, 1, 0}});
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_NEAR(r.param[0], 0.5, kExact);
  EXPECT_NEAR(r.param[1], 0, kExact);
  // Same with b reversed: t = 1 now names the same point.
  r = distance(a, Segmentd{{3, 1, 0}, {1, 1, 0}});
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_NEAR(r.param[0], 0.5, kExact);
  EXPECT_NEAR(r.param[1], 1, kExact);
  // b covers a: s = 0 is a minimiser.
  r = distance(a, Segmentd{{-1, 1, 0}, {3, 1, 0}});
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_EQ(r.param[0], 0);
  EXPECT_NEAR(r.param[1], 0.25, kExact);
}

TEST(Distance, SegmentSegmentCollinearOverlappingIsAtZeroDistance) {
  const auto r = distance(Segmentd{{0, 0, 0}, {2, 0, 0}}, Segmentd{{1, 0, 0}, {3, 0, 0}});
  EXPECT_EQ(r.distance, 0);
  EXPECT_NEAR(r.param[0], 0.5, kExact);
  EXPECT_EQ(r.closest[0], r.closest[1]);
}

TEST(Distance, SegmentSegmentZeroLengthIsAPoint) {
  const Segmentd b{{0, 0, 0}, {2, 0, 0}};
  const Segmentd p{{1, 1, 0}, {1, 1, 0}};
  auto r = distance(p, b);
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_EQ(r.param[0], 0);
  EXPECT_NEAR(r.param[1], 0.5, kExact);
  r = distance(b, p);
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_NEAR(r.param[0], 0.5, kExact);
  EXPECT_EQ(r.param[1], 0);
  r = distance(p, Segmentd{{1, 1, 2}, {1, 1, 2}});
  EXPECT_EQ(r.distance, 2);
}

const Triangle3d kTri2{{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};

TEST(Distance, SegmentPiercingTriangleIsAtZeroDistanceWithEqualWitnesses) {
  const auto r = distance(Segmentd{{0.5, 0.5, -1}, {0.5, 0.5, 3}}, kTri2);
  EXPECT_EQ(r.distance, 0);
  EXPECT_EQ(r.squared, 0);
  EXPECT_EQ(r.closest[0], r.closest[1]);
  expectVecNear(r.closest[0], {0.5, 0.5, 0});
  EXPECT_NEAR(r.param[0], 0.25, kExact);
  expectVecNear(r.bary, {0.5, 0.25, 0.25});
}

TEST(Distance, SegmentTriangleTouchingAndSeparatedCases) {
  // Endpoint on the face.
  EXPECT_EQ(distance(Segmentd{{0.5, 0.5, 0}, {0.5, 0.5, 3}}, kTri2).distance, 0);
  // In the plane, crossing the triangle.
  EXPECT_EQ(distance(Segmentd{{-1, 0.5, 0}, {3, 0.5, 0}}, kTri2).distance, 0);
  // Parallel to the plane above the face.
  auto r = distance(Segmentd{{0.2, 0.2, 1}, {0.6, 0.2, 1}}, kTri2);
  EXPECT_NEAR(r.distance, 1, kExact);
  EXPECT_NEAR(r.closest[1].z, 0, kExact);
  // Vertical segment beyond the hypotenuse: closest to its midpoint (1, 1, 0).
  r = distance(Segmentd{{2, 2, -1}, {2, 2, 1}}, kTri2);
  EXPECT_NEAR(r.distance, std::sqrt(2.0), kExact);
  expectVecNear(r.closest[1], {1, 1, 0});
  expectVecNear(r.bary, {0, 0.5, 0.5});
  EXPECT_NEAR(r.param[0], 0.5, kExact);
  // Skew to the edge v0v1 under the triangle.
  r = distance(Segmentd{{1, -1, -1}, {1, 1, -1}}, kTri2);
  EXPECT_NEAR(r.distance, 1, kExact);
  // Zero-length segment = point–triangle.
  r = distance(Segmentd{{0.5, 0.5, 2}, {0.5, 0.5, 2}}, kTri2);
  EXPECT_NEAR(r.distance, 2, kExact);
  // Degenerate triangle (a segment along x) against a skew segment.
  const Triangle3d line{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}};
  r = distance(Segmentd{{1.5, -1, 1}, {1.5, 1, 1}}, line);
  EXPECT_NEAR(r.distance, 1, kExact);
  expectVecNear(r.closest[1], {1.5, 0, 0});
}

TEST(Distance, TriangleTriangleSeparatedCases) {
  // Parallel planes two apart, overlapping in projection.
  Triangle3d b = kTri2;
  for (auto& v : b.v) v.z += 2;
  auto r = distance(kTri2, b);
  EXPECT_NEAR(r.distance, 2, kExact);
  EXPECT_NEAR(r.closest[0].z, 0, kExact);
  EXPECT_NEAR(r.closest[1].z, 2, kExact);
  // Edge against edge: a lies in z = 0 with y ≤ 0, b in x = 0 with z ≥ 1.
  const Triangle3d a{{{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}}};
  const Triangle3d c{{{0, -1, 1}, {0, 1, 1}, {0, 0, 2}}};
  r = distance(a, c);
  EXPECT_NEAR(r.distance, 1, kExact);
  expectVecNear(r.closest[0], {0, 0, 0});
  expectVecNear(r.closest[1], {0, 0, 1});
  expectVecNear(r.baryFirst, {0.5, 0.5, 0});
  expectVecNear(r.bary, {0.5, 0.5, 0});
  // Degenerate b (all vertices at one point above a's face) = point–triangle.
  const Triangle3d p{{{0.5, 0.5, 3}, {0.5, 0.5, 3}, {0.5, 0.5, 3}}};
  r = distance(kTri2, p);
  EXPECT_NEAR(r.distance, 3, kExact);
  expectVecNear(r.closest[0], {0.5, 0.5, 0});
}

TEST(Distance, TriangleTriangleIntersectingIsAtZeroDistance) {
  // Touching at a vertex of b lying on a's face.
  EXPECT_EQ(distance(kTri2, Triangle3d{{{0.5, 0.5, 0}, {0.5, 0.5, 1}, {1, 0.5, 1}}}).distance, 0);
  // b pierces a's interior (its vertical edge crosses a's face).
  auto r = distance(kTri2, Triangle3d{{{0.5, 0.5, -1}, {0.5, 0.5, 1}, {5, 5, 0}}});
  EXPECT_EQ(r.distance, 0);
  EXPECT_EQ(r.closest[0], r.closest[1]);
  // Coplanar, overlapping corners.
  EXPECT_EQ(distance(kTri2, Triangle3d{{{0.5, 0.5, 0}, {3, 0.5, 0}, {0.5, 3, 0}}}).distance, 0);
  // Coplanar, b inside a.
  EXPECT_EQ(distance(kTri2, Triangle3d{{{0.2, 0.2, 0}, {0.4, 0.2, 0}, {0.2, 0.4, 0}}}).distance, 0);
  // Coplanar star of David: no vertex of either inside the other, only edges cross.
  const Triangle3d up{{{-1, -0.5, 0}, {1, -0.5, 0}, {0, 1, 0}}};
  const Triangle3d down{{{-1, 0.5, 0}, {0, -1, 0}, {1, 0.5, 0}}};
  r = distance(up, down);
  EXPECT_EQ(r.distance, 0);
  EXPECT_EQ(r.closest[0], r.closest[1]);
}

TEST(Distance, PointBoxInsideOutsideAndRotated) {
  Obbd box;
  box.center = {1, 2, 3};
  box.extent = {1, 1, 1};
  auto r = distance(Vec3d{1.5, 2, 3}, box);
  EXPECT_EQ(r.distance, 0);
  EXPECT_EQ(r.closest[1], (Vec3d{1.5, 2, 3}));
  r = distance(Vec3d{3, 2, 3}, box);  // face region
  EXPECT_NEAR(r.distance, 1, kExact);
  expectVecNear(r.closest[1], {2, 2, 3});
  r = distance(Vec3d{3, 4, 5}, box);  // corner region
  EXPECT_NEAR(r.distance, std::sqrt(3.0), kExact);
  expectVecNear(r.closest[1], {2, 3, 4});
  // Rotated 45° about z: the point (2, 0, 0) is nearest to the corner at (√2, 0, 0).
  const double c = std::sqrt(0.5);
  Obbd rot;
  rot.center = {0, 0, 0};
  rot.axis[0] = {c, c, 0};
  rot.axis[1] = {-c, c, 0};
  rot.axis[2] = {0, 0, 1};
  rot.extent = {1, 1, 1};
  r = distance(Vec3d{2, 0, 0}, rot);
  EXPECT_NEAR(r.distance, 2 - std::sqrt(2.0), 1e-15);
  expectVecNear(r.closest[1], {std::sqrt(2.0), 0, 0}, 1e-15);
}

TEST(Distance, PointToEmptyBoxIsInfinite) {
  const auto r = distance(Vec3d{0, 0, 0}, Obbd{});
  EXPECT_TRUE(std::isinf(r.distance));
  EXPECT_TRUE(std::isinf(r.squared));
}

TEST(Distance, FloatInstantiationsAgreeOnSimpleCases) {
  const Triangle3 t{{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};
  EXPECT_FLOAT_EQ(distance(Vec3f{0.5f, 0.5f, 2}, t).distance, 2);
  EXPECT_FLOAT_EQ(distance(Segment{{0, 0, 0}, {2, 0, 0}}, Segment{{1, -1, 1}, {1, 1, 1}}).distance,
                  1);
  EXPECT_EQ(distance(Segment{{0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}}, t).distance, 0);
  Triangle3 b = t;
  for (auto& v : b.v) v.z += 2;
  EXPECT_FLOAT_EQ(distance(t, b).distance, 2);
  Obb box;
  box.extent = {1, 1, 1};
  EXPECT_FLOAT_EQ(distance(Vec3f{3, 0, 0}, box).distance, 2);
}

// ---------------------------------------------------------------------------------------------
// Randomised comparisons.

template <typename T>
void runPointTriangle(int count, uint64_t seed) {
  Rng rng(seed);
  RunStats st;
  for (int i = 0; i < count; ++i) {
    Triangle3d t = randomTriangle(rng, {}, 1);
    Vec3d p = uniformPoint(rng, 2);
    switch (i % 6) {
      case 1: {  // close to an edge
        const int e = i / 6 % 3;
        p = lerp(t.v[e], t.v[(e + 1) % 3], uniform(rng, -0.1, 1.1)) +
            uniformPoint(rng, tiny(rng, 2, 12));
        break;
      }
      case 2:  // close to the face
        p = pointInTriangle(rng, t) +
            normalize(t.normalTimesTwiceArea()) * uniform(rng, -1, 1) * tiny(rng, 0, 12);
        break;
      case 3: {  // tiny triangle
        const Vec3d c = uniformPoint(rng, 1);
        const double s = tiny(rng, 3, 7);
        t = randomTriangle(rng, c, s);
        p = c + uniformPoint(rng, 3 * s);
        break;
      }
      case 4: {  // sliver: v2 close to the line v0v1
        t.v[2] =
            lerp(t.v[0], t.v[1], uniform(rng, -0.5, 1.5)) + uniformPoint(rng, tiny(rng, 3, 14));
        break;
      }
      default:
        break;
    }
    const TriangleT<T> tt{{cast<T>(t.v[0]), cast<T>(t.v[1]), cast<T>(t.v[2])}};
    const Vec3<T> pt = cast<T>(p);
    const auto r = distance(pt, tt);
    compare(double(r.distance), refPointTriangle(toDouble(pt), toDouble(tt)), i, st);
    checkRealises(r, i, st);
    st.witness.add(length(toDouble(r.closest[0]) - toDouble(pt)), i);
    checkOnTriangle(tt, r.bary, r.closest[1], i, st);
  }
  expectWithin(st, kTol<T>, kWitnessTol<T>);
}

TEST(Distance, PointTriangleMatchesGoldenSectionReferenceOnRandomCases) {
  runPointTriangle<double>(100000, 12111);
  runPointTriangle<float>(20000, 12112);
}

template <typename T>
void runSegmentSegment(int count, uint64_t seed) {
  Rng rng(seed);
  RunStats st;
  for (int i = 0; i < count; ++i) {
    Segmentd a{uniformPoint(rng, 1), uniformPoint(rng, 1)};
    Segmentd b{uniformPoint(rng, 1), uniformPoint(rng, 1)};
    switch (i % 6) {
      case 1: {  // nearly parallel, overlapping or not, possibly touching
        const Vec3d d = (a.p1 - a.p0) * uniform(rng, -1.5, 1.5);
        b.p0 = a.at(uniform(rng, -0.5, 1.0)) + uniformPoint(rng, tiny(rng, 0, 10));
        b.p1 = b.p0 + d + uniformPoint(rng, tiny(rng, 2, 14));
        break;
      }
      case 2: {  // exactly parallel (power-of-two scaling of the direction is exact)
        const double scales[] = {-2, -1, -0.5, 0.5, 1, 2};
        const Vec3d d = (a.p1 - a.p0) * scales[i / 6 % 6];
        b.p0 = (i / 36 % 2) ? a.p0 + Vec3d{0.25, 0, 0} * uniform(rng, -4, 4) : b.p0;
        b.p1 = b.p0 + d;
        break;
      }
      case 3:  // zero-length first or second or both
        if (i / 6 % 3 != 1) a.p1 = a.p0;
        if (i / 6 % 3 != 0) b.p1 = b.p0;
        break;
      case 4: {  // touching or nearly: b passes through (or near) a point of a
        const Vec3d x = a.at(uniform(rng, 0, 1)) + uniformPoint(rng, tiny(rng, 3, 16));
        const double t = uniform(rng, -0.2, 1.2);
        const Vec3d d = uniformPoint(rng, 1);
        b.p0 = x - d * t;
        b.p1 = x + d * (1 - t);
        break;
      }
      default:
        break;
    }
    const SegmentT<T> as{cast<T>(a.p0), cast<T>(a.p1)}, bs{cast<T>(b.p0), cast<T>(b.p1)};
    const auto r = distance(as, bs);
    compare(double(r.distance), refSegmentSegment(toDouble(as), toDouble(bs)), i, st);
    checkRealises(r, i, st);
    checkOnSegment(as, r.param[0], r.closest[0], i, st);
    checkOnSegment(bs, r.param[1], r.closest[1], i, st);
  }
  expectWithin(st, kTol<T>, kWitnessTol<T>);
}

TEST(Distance, SegmentSegmentMatchesGoldenSectionReferenceOnRandomCases) {
  runSegmentSegment<double>(100000, 777);
  runSegmentSegment<float>(20000, 778);
}

template <typename T>
void runSegmentTriangle(int count, uint64_t seed) {
  Rng rng(seed);
  RunStats st;
  for (int i = 0; i < count; ++i) {
    Triangle3d t = randomTriangle(rng, {}, 1);
    Segmentd s{uniformPoint(rng, 2), uniformPoint(rng, 2)};
    const Vec3d n = normalize(t.normalTimesTwiceArea());
    switch (i % 7) {
      case 1: {  // through (or just beside) a point of the face
        const Vec3d x = pointInTriangle(rng, t) + uniformPoint(rng, tiny(rng, 3, 16));
        const Vec3d d = uniformPoint(rng, 1);
        const double u = uniform(rng, -0.2, 1.2);
        s = {x - d * u, x + d * (1 - u)};
        break;
      }
      case 2: {  // passing close to an edge
        const int e = i / 7 % 3;
        const Vec3d x = lerp(t.v[e], t.v[(e + 1) % 3], uniform(rng, -0.1, 1.1)) +
                        uniformPoint(rng, tiny(rng, 2, 14));
        const Vec3d d = uniformPoint(rng, 1);
        s = {x - d * 0.5, x + d * 0.5};
        break;
      }
      case 3: {  // parallel (or nearly) to the plane, above the face
        const Vec3d x = pointInTriangle(rng, t) + n * uniform(rng, -0.5, 0.5);
        Vec3d d = cross(n, uniformPoint(rng, 1)) + n * (uniform(rng, -1, 1) * tiny(rng, 4, 16));
        s = {x - d * uniform(rng, 0, 1), x + d * uniform(rng, 0, 1)};
        break;
      }
      case 4: {  // tiny or sliver triangle
        if (i / 7 % 2) {
          const double sc = tiny(rng, 3, 7);
          t = randomTriangle(rng, s.center(), sc);
        } else {
          t.v[2] =
              lerp(t.v[0], t.v[1], uniform(rng, -0.5, 1.5)) + uniformPoint(rng, tiny(rng, 3, 14));
        }
        break;
      }
      case 5:  // zero-length segment
        s.p1 = s.p0;
        break;
      default:
        break;
    }
    const SegmentT<T> ss{cast<T>(s.p0), cast<T>(s.p1)};
    const TriangleT<T> tt{{cast<T>(t.v[0]), cast<T>(t.v[1]), cast<T>(t.v[2])}};
    const auto r = distance(ss, tt);
    compare(double(r.distance), refSegmentTriangle(toDouble(ss), toDouble(tt)), i, st);
    checkRealises(r, i, st);
    checkOnSegment(ss, r.param[0], r.closest[0], i, st);
    checkOnTriangle(tt, r.bary, r.closest[1], i, st);
  }
  expectWithin(st, kTol<T>, kWitnessTol<T>);
}

TEST(Distance, SegmentTriangleMatchesGoldenSectionReferenceOnRandomCases) {
  runSegmentTriangle<double>(100000, 4242);
  runSegmentTriangle<float>(10000, 4243);
}

template <typename T>
void runTriangleTriangle(int count, uint64_t seed) {
  Rng rng(seed);
  RunStats st;
  for (int i = 0; i < count; ++i) {
    Triangle3d a = randomTriangle(rng, {}, 1);
    Triangle3d b = randomTriangle(rng, uniformPoint(rng, 1), 1);
    const Vec3d n = normalize(a.normalTimesTwiceArea());
    switch (i % 7) {
      case 1: {  // a vertex of b at (or near) a point of a's face
        const Vec3d x = pointInTriangle(rng, a) + n * (uniform(rng, -1, 1) * tiny(rng, 3, 16));
        const Vec3d shift = x - b.v[0];
        for (auto& v : b.v) v += shift;
        break;
      }
      case 2:  // coplanar with a (up to rounding), overlapping or not
        for (auto& v : b.v) v = a.at(uniform(rng, -0.7, 1.5), uniform(rng, -0.7, 1.5));
        break;
      case 3: {  // an edge of b through a point of a's face
        const Vec3d x = pointInTriangle(rng, a);
        const Vec3d d = uniformPoint(rng, 1);
        const double u = uniform(rng, 0, 1);
        b.v[0] = x - d * u;
        b.v[1] = x + d * (1 - u);
        break;
      }
      case 4: {  // tiny triangles close together
        const double sc = tiny(rng, 3, 7);
        const Vec3d c = uniformPoint(rng, 1);
        a = randomTriangle(rng, c, sc);
        b = randomTriangle(rng, c + uniformPoint(rng, 2 * sc), sc);
        break;
      }
      case 5: {  // parallel planes, offset
        const Vec3d off = n * uniform(rng, 0.0, 0.5) + cross(n, uniformPoint(rng, 0.5));
        for (int k = 0; k < 3; ++k) b.v[k] = a.v[k] * uniform(rng, 0.25, 1.0) + off;
        break;
      }
      default:
        break;
    }
    const TriangleT<T> ta{{cast<T>(a.v[0]), cast<T>(a.v[1]), cast<T>(a.v[2])}};
    const TriangleT<T> tb{{cast<T>(b.v[0]), cast<T>(b.v[1]), cast<T>(b.v[2])}};
    const auto r = distance(ta, tb);
    const Triangle3d da = toDouble(ta), db = toDouble(tb);
    compare(double(r.distance), refTriangleTriangle(da, db), i, st);
    checkRealises(r, i, st);
    checkOnTriangle(ta, r.baryFirst, r.closest[0], i, st);
    checkOnTriangle(tb, r.bary, r.closest[1], i, st);
    if (i % 50 == 0) {  // sampled pairs are an upper bound
      double sampled = std::numeric_limits<double>::infinity();
      Vec3d pa[40], pb[40];
      for (int k = 0; k < 40; ++k) {
        pa[k] = pointInTriangle(rng, da);
        pb[k] = pointInTriangle(rng, db);
      }
      for (const Vec3d& x : pa)
        for (const Vec3d& y : pb) sampled = std::min(sampled, length(x - y));
      st.over.add(double(r.distance) - sampled, i);
    }
  }
  expectWithin(st, kTol<T>, kWitnessTol<T>);
}

TEST(Distance, TriangleTriangleMatchesFeaturePairReferenceOnRandomCases) {
  runTriangleTriangle<double>(100000, 9001);
  runTriangleTriangle<float>(10000, 9002);
}

template <typename T>
void runPointBox(int count, uint64_t seed) {
  Rng rng(seed);
  RunStats st;
  for (int i = 0; i < count; ++i) {
    Obbd box;
    box.center = uniformPoint(rng, 1);
    const Vec3d x = normalize(uniformPoint(rng, 1));
    Vec3d y = uniformPoint(rng, 1);
    y = normalize(y - x * dot(x, y));
    box.axis[0] = x;
    box.axis[1] = y;
    box.axis[2] = cross(x, y);
    box.extent = {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
    if (i % 5 == 1) box.extent[i / 5 % 3] = 0;  // flat box
    Vec3d p = uniformPoint(rng, 3);
    if (i % 5 == 2) {  // near the surface: a corner pushed out or in a little
      p = box.corner(i / 5 % 8) * 1.0 + uniformPoint(rng, tiny(rng, 0, 12));
    }
    ObbT<T> bt;
    bt.center = cast<T>(box.center);
    for (int k = 0; k < 3; ++k) bt.axis[k] = cast<T>(box.axis[k]);
    bt.extent = cast<T>(box.extent);
    const Vec3<T> pt = cast<T>(p);
    const auto r = distance(pt, bt);
    Obbd bd;
    bd.center = toDouble(bt.center);
    for (int k = 0; k < 3; ++k) bd.axis[k] = toDouble(bt.axis[k]);
    bd.extent = toDouble(bt.extent);
    const Vec3d pd = toDouble(pt), w = toDouble(r.closest[1]);
    compare(double(r.distance), refPointBox(pd, bd), i, st);
    checkRealises(r, i, st);
    // The witness is in the box and is the projection: (p − w)·(y − w) ≤ 0 for all corners y.
    const Vec3d q = bd.toLocal(w);
    for (int k = 0; k < 3; ++k) st.witness.add(std::abs(q[k]) - bd.extent[k], i);
    for (int k = 0; k < 8; ++k) st.witness.add(dot(pd - w, bd.corner(k) - w), i);
  }
  expectWithin(st, kTol<T>, kWitnessTol<T>);
}

TEST(Distance, PointBoxMatchesFaceTriangleReferenceOnRandomCases) {
  runPointBox<double>(100000, 31337);
  runPointBox<float>(20000, 31338);
}

}  // namespace
}  // namespace tessera
