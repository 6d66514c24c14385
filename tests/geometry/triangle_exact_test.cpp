// Tests of the exact triangle–triangle test (Devillers–Guigue on exact predicates).
//
// (a) Random integer triangles against the double separating-axis test, on the cases where that
//     test is decisive: it says "disjoint" and the double distance is > 1e−6·R (R the coordinate
//     range; distances are accurate to ~1e−15·R), or it says "intersecting" and still does after
//     B is moved by ±1e−6·R along each axis (if the exact answer were "disjoint", some such move
//     would open a gap ≥ 1e−6·R/√3 along the separating normal, far outside the double test's
//     rounding band). Touching configurations are therefore never in (a); they are (b).
// (b) Degenerate families built exactly on integer grids, with the answer known by construction:
//     in a canonical frame (a separating plane z = 0, or everything in z = 0) the touching set is
//     explicit, and a one-unit move of B off the separating plane (or line) makes the pair
//     disjoint. Each canonical case is mapped by a random integer affine map x → Mx + t,
//     det M ≠ 0: it maps the lattice into itself exactly and, being a bijection, preserves every
//     intersection and non-intersection (and flips orientation when det M < 0). Every case is
//     checked with both argument orders and with the vertices of each triangle permuted.
#include "tessera/geometry/triangle_exact.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tessera/geometry/distance.h"
#include "tessera/geometry/separating_axis.h"

namespace tessera {
namespace {

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(uint64_t seed) : gen(seed) {}
  int64_t range(int64_t lo, int64_t hi) {
    return std::uniform_int_distribution<int64_t>(lo, hi)(gen);
  }
  int below(int n) { return int(range(0, n - 1)); }
};

// ---------------------------------------------------------------- canonical integer cases

using I3 = std::array<int64_t, 3>;

I3 operator+(I3 a, I3 b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
I3 operator-(I3 a) {
  return {-a[0], -a[1], -a[2]};
}
I3 operator*(int64_t s, I3 a) {
  return {s * a[0], s * a[1], s * a[2]};
}

constexpr I3 kEx{1, 0, 0}, kEy{0, 1, 0}, kEz{0, 0, 1}, kOrigin{0, 0, 0};

struct ITri {
  I3 v[3];
};

ITri operator+(ITri t, I3 d) {
  for (I3& p : t.v) p = p + d;
  return t;
}

struct Case {
  ITri a, b;
  bool expected;
  std::string what;
};

constexpr int64_t kK = 20;  // canonical coordinate range

I3 anyPoint(Rng& r) {
  return {r.range(-kK, kK), r.range(-kK, kK), r.range(-kK, kK)};
}
I3 below(Rng& r) {  // z < 0
  return {r.range(-kK, kK), r.range(-kK, kK), r.range(-kK, -1)};
}
I3 above(Rng& r) {  // z > 0
  return {r.range(-kK, kK), r.range(-kK, kK), r.range(1, kK)};
}
I3 inPlane(Rng& r) {  // z = 0
  return {r.range(-kK, kK), r.range(-kK, kK), 0};
}
// In z = 0 with y < 0 (resp. > 0).
I3 inPlaneBelowLine(Rng& r) {
  return {r.range(-kK, kK), r.range(-kK, -1), 0};
}
I3 inPlaneAboveLine(Rng& r) {
  return {r.range(-kK, kK), r.range(1, kK), 0};
}
// A nonzero in-plane direction, and one not parallel to it.
std::pair<I3, I3> twoDirections(Rng& r) {
  for (;;) {
    const I3 u{r.range(-5, 5), r.range(-5, 5), 0};
    const I3 w{r.range(-5, 5), r.range(-5, 5), 0};
    if (u[0] * w[1] - u[1] * w[0] != 0) return {u, w};
  }
}

// A triangle in z = 0 with the origin strictly inside: (−r1, −r2), (r3, −r4), (0, r5), r ≥ 1
// (each edge has the origin strictly on its left).
ITri aroundOrigin(Rng& r) {
  auto p = [&] { return r.range(1, kK); };
  return {{{-p(), -p(), 0}, {p(), -p(), 0}, {0, p(), 0}}};
}

ITri tri(I3 a, I3 b, I3 c) {
  return {{a, b, c}};
}
// The segment {p + t·w : t0 ≤ t ≤ t1} as a zero-area triangle: its two ends and a third
// lattice point of it (possibly an end again).
ITri segment(Rng& r, I3 p, I3 w, int64_t t0, int64_t t1) {
  return {{p + t0 * w, p + t1 * w, p + r.range(t0, t1) * w}};
}
ITri point(I3 p) {
  return {{p, p, p}};
}

// Adds the touching case (expected true) and B moved by `away` (expected false).
void touching(std::vector<Case>& out, const ITri& a, const ITri& b, I3 away,
              const std::string& what) {
  out.push_back({a, b, true, what});
  out.push_back({a, b + away, false, what + " moved off by one unit"});
}

// All families, one random instance of each.
std::vector<Case> degenerateFamilies(Rng& r) {
  std::vector<Case> out;
  // -- shared features (A in z ≤ 0, B in z ≥ 0, the shared feature in z = 0)
  {
    const I3 o = inPlane(r);
    touching(out, tri(o, below(r), below(r)), tri(o, above(r), above(r)), kEz, "shared vertex");
    out.push_back({tri(o, anyPoint(r), anyPoint(r)), tri(anyPoint(r), o, anyPoint(r)), true,
                   "shared vertex, anywhere"});
  }
  {
    const I3 p{r.range(-kK, -1), r.range(-kK, kK), 0}, q{r.range(0, kK), r.range(-kK, kK), 0};
    touching(out, tri(p, q, below(r)), tri(q, p, above(r)), kEz, "shared edge");
    out.push_back({tri(p, q, anyPoint(r)), tri(q, p, anyPoint(r)), true, "shared edge, anywhere"});
  }
  {
    const I3 p{r.range(-kK, -1), 0, 0}, q{r.range(0, kK), 0, 0};
    touching(out, tri(p, q, inPlaneBelowLine(r)), tri(q, p, inPlaneAboveLine(r)), kEy,
             "shared edge, coplanar, opposite sides");
    out.push_back({tri(p, q, inPlaneBelowLine(r)), tri(q, p, inPlaneBelowLine(r)), true,
                   "shared edge, coplanar, same side"});
  }
  // -- a vertex on the other's face or edge
  {
    const ITri a = aroundOrigin(r);
    touching(out, a, tri(kOrigin, above(r), above(r)), kEz, "vertex on face");
    out.push_back({a, tri(kOrigin, above(r), below(r)), true, "vertex on face, B crossing"});
  }
  {
    const ITri a = tri({-r.range(1, kK), 0, 0}, {r.range(1, kK), 0, 0}, below(r));
    touching(out, a, tri(kOrigin, above(r), above(r)), kEz, "vertex on edge");
  }
  {
    const ITri a = tri({-r.range(1, kK), 0, 0}, {r.range(1, kK), 0, 0}, inPlaneBelowLine(r));
    touching(out, a, tri(kOrigin, inPlaneAboveLine(r), inPlaneAboveLine(r)), kEy,
             "vertex on edge, coplanar");
  }
  // -- edges crossing exactly at the origin (A below z = 0, B above)
  {
    const auto [u, w] = twoDirections(r);
    const int64_t k1 = r.range(1, 4), k2 = r.range(1, 4), k3 = r.range(1, 4), k4 = r.range(1, 4);
    const ITri a = tri(-k1 * u, k2 * u, below(r));
    touching(out, a, tri(-k3 * w, k4 * w, above(r)), kEz, "edge crosses edge");
    out.push_back({a, tri(k3 * w, (k3 + k4) * w, above(r)), false, "edge misses edge (one side)"});
  }
  // -- coplanar
  {
    out.push_back({aroundOrigin(r), aroundOrigin(r), true, "coplanar overlapping"});
    auto left = [&] { return I3{r.range(-kK, -1), r.range(-kK, kK), 0}; };
    auto right = [&] { return I3{r.range(0, kK), r.range(-kK, kK), 0}; };
    out.push_back(
        {tri(left(), left(), left()), tri(right(), right(), right()), false, "coplanar disjoint"});
    // A in x ≤ 0 with a vertex on x = 0; B in x ≥ 0 with an edge on x = 0 through it.
    const int64_t y0 = r.range(-kK, kK);
    const ITri a = tri({0, y0, 0}, {-r.range(1, kK), r.range(-kK, kK), 0},
                       {-r.range(1, kK), r.range(-kK, kK), 0});
    const ITri b = tri({0, y0 - r.range(0, 5), 0}, {0, y0 + r.range(1, 5), 0},
                       {r.range(1, kK), r.range(-kK, kK), 0});
    touching(out, a, b, kEx, "coplanar, vertex on edge");
    // Collinear edges on x = 0: A's [y1, y2], B's [y3, y4] + s; they meet iff those overlap.
    const int64_t y1 = r.range(-kK, kK - 1), y2 = r.range(y1 + 1, kK);
    const int64_t y3 = r.range(-kK, kK - 1), y4 = r.range(y3 + 1, kK);
    const ITri ca = tri({0, y1, 0}, {0, y2, 0}, {-r.range(1, kK), r.range(-kK, kK), 0});
    const ITri cb = tri({0, y3, 0}, {0, y4, 0}, {r.range(1, kK), r.range(-kK, kK), 0});
    const int64_t s = r.range(-3 * kK, 3 * kK);
    out.push_back({ca, cb + s * kEy, y1 <= y4 + s && y3 + s <= y2, "coplanar, collinear edges"});
    touching(out, ca, cb + (y2 - y3) * kEy, kEy, "coplanar, collinear edges end to end");
    // Nested: A = G + 3·d_i, B = G + d_i with Σ d_i = 0 (G the centroid of both).
    const I3 g = inPlane(r);
    const I3 d1{r.range(-6, 6), r.range(-6, 6), 0}, d2{r.range(-6, 6), r.range(-6, 6), 0};
    const I3 d3 = -(d1 + d2);
    const ITri outer = tri(g + 3 * d1, g + 3 * d2, g + 3 * d3);
    out.push_back({outer, tri(g + d1, g + d2, g + d3), true, "coplanar, nested"});
    out.push_back({outer, outer, true, "identical"});
    out.push_back(
        {outer, tri(g + 3 * d1, g + d2, g + d3), true, "coplanar, nested, shared vertex"});
  }
  // -- zero-area triangles: segments and points against a face
  {
    const ITri a = aroundOrigin(r);
    const I3 w{r.range(-5, 5), r.range(-5, 5), r.range(1, 5)};
    out.push_back(
        {a, segment(r, kOrigin, w, -r.range(1, 4), r.range(1, 4)), true, "segment through face"});
    touching(out, a, segment(r, kOrigin, w, 0, r.range(1, 4)), kEz, "segment ends on face");
    const I3 x{kK + r.range(1, 5), r.range(-kK, kK), 0};  // outside a (|a's x| ≤ kK)
    out.push_back({a, segment(r, x, w, -r.range(1, 4), r.range(1, 4)), false,
                   "segment crosses the plane outside the face"});
    touching(out, a, point(kOrigin), kEz, "point on face");
    touching(out, a, point(a.v[r.below(3)]), kEz, "point at vertex");
  }
  {
    const int64_t r1 = r.range(1, kK), r2 = r.range(1, kK);
    const ITri a = tri({-r1, 0, 0}, {r2, 0, 0}, below(r));
    touching(out, a, point({r.range(-r1, r2), 0, 0}), kEz, "point on edge");
    out.push_back({a, point({r2 + r.range(1, 3), 0, 0}), false, "point on edge line, beyond"});
    const ITri ac = tri({-r1, 0, 0}, {r2, 0, 0}, inPlaneBelowLine(r));
    const I3 on{r.range(-r1, r2), 0, 0};
    const I3 w{r.range(-5, 5), r.range(1, 5), 0};
    touching(out, ac, segment(r, on, w, 0, r.range(1, 4)), kEy,
             "coplanar segment touches edge from outside");
    touching(out, ac, segment(r, on, w, -r.range(1, 4), r.range(0, 4)), kEz,
             "coplanar segment crosses edge");
  }
  {
    const I3 g = inPlane(r);
    const I3 d1{r.range(1, 6), r.range(-6, 6), 0}, d2{r.range(-6, 6), r.range(1, 6), 0};
    const I3 d3 = -(d1 + d2);
    const ITri outer = tri(g + 3 * d1, g + 3 * d2, g + 3 * d3);
    const ITri inner = tri(g + d1, g + d2, g + d2);
    out.push_back({outer, inner, true, "coplanar segment inside"});
  }
  // -- zero-area against zero-area
  {
    const auto [u, w] = twoDirections(r);
    const int64_t k1 = r.range(1, 4), k2 = r.range(1, 4);
    const ITri s1 = segment(r, kOrigin, u, -k1, k2);
    touching(out, s1, segment(r, kOrigin, w, -r.range(1, 4), r.range(1, 4)), kEz, "segments cross");
    touching(out, s1, segment(r, kOrigin, w, 0, r.range(1, 4)), kEz, "segment ends on segment");
    touching(out, s1, point(r.range(-k1, k2) * u), kEz, "point on segment");
    out.push_back({s1, point((k2 + r.range(1, 3)) * u), false, "point on segment line, beyond"});
  }
  {
    // Collinear segments on the x axis: [a0, a1] and [b0, b1].
    const int64_t a0 = r.range(-kK, kK), a1 = r.range(a0, kK);
    const int64_t b0 = r.range(-kK, kK), b1 = r.range(b0, kK);
    const ITri sa = segment(r, kOrigin, kEx, a0, a1);
    out.push_back(
        {sa, segment(r, kOrigin, kEx, b0, b1), a0 <= b1 && b0 <= a1, "collinear segments"});
    touching(out, sa, segment(r, kOrigin, kEx, a1, a1 + r.range(0, 5)), kEx,
             "collinear segments end to end");
    const I3 p = anyPoint(r);
    touching(out, point(p), point(p), I3{r.below(2), r.below(2), 1}, "points");
  }
  return out;
}

// ---------------------------------------------------------------- mapping and checking

struct Affine {
  int64_t m[3][3];
  I3 t;
  Vec3d operator()(I3 p) const {
    Vec3d q;
    for (int i = 0; i < 3; ++i) {
      q[i] = double(m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + t[i]);
    }
    return q;
  }
  Triangle3d operator()(const ITri& tr) const {
    return {{(*this)(tr.v[0]), (*this)(tr.v[1]), (*this)(tr.v[2])}};
  }
};

// det M ≠ 0; small entries mostly, sometimes up to 2^20 (coordinates up to ~2^27, exact).
Affine randomAffine(Rng& r) {
  const int64_t range = r.below(4) == 0 ? (int64_t(1) << 20) : 3;
  for (;;) {
    Affine f;
    for (auto& row : f.m) {
      for (int64_t& e : row) e = r.range(-range, range);
    }
    const auto& m = f.m;  // |entries| ≤ 2^20: the determinant fits int64
    const int64_t det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                        m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                        m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (det == 0) continue;
    f.t = {r.range(-1000, 1000), r.range(-1000, 1000), r.range(-1000, 1000)};
    return f;
  }
}

Triangle3d permuted(const Triangle3d& t, int perm) {
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1},
                                      {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  return {{t.v[kPerm[perm][0]], t.v[kPerm[perm][1]], t.v[kPerm[perm][2]]}};
}

// The answer for (a, b), (b, a) and permuted vertex orders agrees with `expected`.
::testing::AssertionResult agrees(const Triangle3d& a, const Triangle3d& b, bool expected, Rng& r) {
  const Triangle3d pa = permuted(a, r.below(6)), pb = permuted(b, r.below(6));
  const bool got[4] = {testIntersectionExact(a, b), testIntersectionExact(b, a),
                       testIntersectionExact(pa, pb), testIntersectionExact(pb, pa)};
  for (int i = 0; i < 4; ++i) {
    if (got[i] != expected) {
      return ::testing::AssertionFailure() << "call " << i << " gave " << got[i];
    }
  }
  return ::testing::AssertionSuccess();
}

std::string describe(const Triangle3d& t) {
  std::string s;
  for (const Vec3d& p : t.v) {
    s += "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
  }
  return s;
}

// ---------------------------------------------------------------- hand-drawn fixtures

Triangle3d T(Vec3d a, Vec3d b, Vec3d c) {
  return {{a, b, c}};
}

TEST(TriangleExact, HandDrawnCases) {
  Rng r(1);
  // Two unit right triangles in z = 0 meeting at the corner (1, 0, 0)...
  const Triangle3d a = T({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_TRUE(agrees(a, T({1, 0, 0}, {2, 0, 0}, {2, 1, 0}), true, r));
  // ...and one ulp apart.
  const double x = std::nextafter(1.0, 2.0);
  EXPECT_TRUE(agrees(a, T({x, 0, 0}, {2, 0, 0}, {2, 1, 0}), false, r));
  // A vertical triangle standing on the hypotenuse x + y = 1 (touching), then lifted by 2^−60.
  EXPECT_TRUE(agrees(a, T({0.5, 0.5, 0}, {2, 2, 1}, {2, 2, 3}), true, r));
  EXPECT_TRUE(agrees(a, T({0.5, 0.5, 0x1p-60}, {2, 2, 1}, {2, 2, 3}), false, r));
  // A triangle piercing the interior.
  EXPECT_TRUE(agrees(a, T({0.25, 0.25, -1}, {0.25, 0.25, 1}, {3, 3, 0.5}), true, r));
  // Parallel planes 2^−70 apart (the double normal test cannot see the gap).
  EXPECT_TRUE(agrees(a, T({0, 0, 0x1p-70}, {1, 0, 0x1p-70}, {0, 1, 0x1p-70}), false, r));
  // Zero-area: a point on the hypotenuse, a segment along it, a point just outside.
  EXPECT_TRUE(agrees(a, T({0.5, 0.5, 0}, {0.5, 0.5, 0}, {0.5, 0.5, 0}), true, r));
  EXPECT_TRUE(agrees(a, T({0.25, 0.75, 0}, {0.75, 0.25, 0}, {0.5, 0.5, 0}), true, r));
  EXPECT_TRUE(agrees(a,
                     T({0.5, std::nextafter(0.5, 1.0), 0}, {0.5, std::nextafter(0.5, 1.0), 0},
                       {0.5, std::nextafter(0.5, 1.0), 0}),
                     false, r));
  // Two segments crossing, and two collinear segments touching end to end / 1 ulp apart.
  const Triangle3d s = T({-1, 0, 0}, {1, 0, 0}, {1, 0, 0});
  EXPECT_TRUE(agrees(s, T({0, -1, 0}, {0, 1, 0}, {0, 0, 0}), true, r));
  EXPECT_TRUE(agrees(s, T({0, -1, 0x1p-80}, {0, 1, 0x1p-80}, {0, 0, 0x1p-80}), false, r));
  EXPECT_TRUE(agrees(s, T({1, 0, 0}, {3, 0, 0}, {2, 0, 0}), true, r));
  EXPECT_TRUE(agrees(s, T({x, 0, 0}, {3, 0, 0}, {2, 0, 0}), false, r));
}

TEST(TriangleExact, NonFiniteInputIsDisjoint) {
  Rng r(2);
  const Triangle3d a = T({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (int slot = 0; slot < 9; ++slot) {
      Triangle3d b = a;  // identical, so true without the bad coordinate
      b.v[slot / 3][slot % 3] = bad;
      EXPECT_TRUE(agrees(a, b, false, r)) << slot << " " << bad;
    }
  }
}

// ---------------------------------------------------------------- (b) exact families

TEST(TriangleExact, DegenerateFamiliesOnIntegerGrids) {
  Rng r(31337);
  constexpr int kRounds = 3000;
  int checked = 0, expectedTrue = 0;
  for (int round = 0; round < kRounds; ++round) {
    const Affine f = randomAffine(r);
    for (const Case& c : degenerateFamilies(r)) {
      const Triangle3d a = f(c.a), b = f(c.b);
      ASSERT_TRUE(agrees(a, b, c.expected, r))
          << c.what << ", round " << round << ": A " << describe(a) << " B " << describe(b)
          << " expected " << c.expected;
      ++checked;
      expectedTrue += c.expected;
    }
  }
  std::printf("[ exact ] %d degenerate cases (%d touching or overlapping, %d disjoint)\n", checked,
              expectedTrue, checked - expectedTrue);
}

// ---------------------------------------------------------------- (a) vs separating axes

TEST(TriangleExact, AgreesWithSeparatingAxesWhereDecisive) {
  Rng r(123456);
  constexpr int kCases = 130'000;
  int decisive = 0, intersecting = 0, degenerateB = 0, undecided = 0;
  const double kRanges[4] = {4, 20, 100, 10000};
  for (int n = 0; n < kCases; ++n) {
    const double range = kRanges[n % 4];
    const int64_t lim = int64_t(range);
    auto pt = [&] {
      return Vec3d{double(r.range(-lim, lim)), double(r.range(-lim, lim)),
                   double(r.range(-lim, lim))};
    };
    Triangle3d a = T(pt(), pt(), pt());
    if (a.isDegenerate()) continue;  // the double test handles at most one zero-area triangle
    Triangle3d b = T(pt(), pt(), pt());
    if (n % 8 == 0) {  // a zero-area B: a segment (repeated vertex) or a point
      b.v[2] = b.v[r.below(2)];
      if (n % 64 == 0) b.v[1] = b.v[0];
      ++degenerateB;
    }
    const bool exact = testIntersectionExact(a, b);
    const bool sat = testIntersection(a, b);
    const double delta = 1e-6 * range;
    bool isDecisive;
    if (sat) {
      isDecisive = true;
      for (int axis = 0; axis < 3 && isDecisive; ++axis) {
        for (double sgn : {-1.0, 1.0}) {
          Triangle3d moved = b;
          for (Vec3d& p : moved.v) p[axis] += sgn * delta;
          if (!testIntersection(a, moved)) isDecisive = false;
        }
      }
    } else {
      isDecisive = distance(a, b).distance > delta;
    }
    if (!isDecisive) {
      ++undecided;
      continue;
    }
    ++decisive;
    intersecting += sat;
    ASSERT_EQ(exact, sat) << "case " << n << ": A " << describe(a) << " B " << describe(b);
    ASSERT_EQ(testIntersectionExact(b, a), sat) << "case " << n;
  }
  std::printf(
      "[ exact ] vs SAT: %d decisive (%d intersecting, %d with zero-area B), %d undecided\n",
      decisive, intersecting, degenerateB, undecided);
  EXPECT_GE(decisive, 100'000);
  EXPECT_GE(intersecting, 10'000);
}

}  // namespace
}  // namespace tessera
