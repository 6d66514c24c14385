// Tests of the capsule–OBB, capsule–AABB and capsule–triangle queries of
// geometry/intersect_linear.h (seed 002 §8: test says whether, find says where).
//
// Reference for the test query: the capsule meets B iff distance(segment, B) ≤ radius, the
// distance by golden-section search over the segment of the per-feature point distance
// (reference_shapes.h). Cases within `band` of touching are counted and only checked for
// test == find. Reference for the find query's depth and normal — the penetration depth is
// PD = min over unit u of overlap(u), the overlap of the projections when B moves along +u, and
// n is a minimiser:
//   (a) depth ≤ overlap(u) for 16 random directions and the coordinate axes (never above PD);
//   (b) B moved by (depth + τ)·n is at reference distance ≥ radius + τ/2 from the segment, and
//   (c) B moved by (depth − τ)·n at ≤ radius − τ/2: moving along n by depth makes them touch,
//       so depth is the separating distance along n (never below PD) and n realises it.
// The point must lie on the mid-plane between the capsule's support plane along n and B's
// along −n, within depth/2 of both solids (contact.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <utility>

#include "reference_shapes.h"
#include "tessera/geometry/distance.h"
#include "tessera/geometry/intersect_linear.h"

namespace tessera {
namespace {

using reference::Rng;
using reference::toD;

// ---- hand-made cases ---------------------------------------------------------------------------

TEST(CapsulePairs, CapsuleObbHandComputedContacts) {
  const Obbd box = Obbd::fromAabb(Aabbd{{-1, -1, -1}, {1, 1, 1}});
  // Above the top face, segment parallel to it: the ball contact, from the first endpoint.
  auto above = findIntersection(Capsuled{{{-0.5, 0, 1.5}, {0.5, 0, 1.5}}, 1}, box);
  ASSERT_TRUE(above);
  EXPECT_EQ(above->normal, (Vec3d{0, 0, -1}));
  EXPECT_EQ(above->depth, 0.5);
  EXPECT_EQ(above->point, (Vec3d{-0.5, 0, 0.75}));
  // Segment through the box at z = 0.5, radius 0.25: leaving upwards needs 1 − 0.25 = 0.75, the
  // least overlap (y needs 1.25, x 3.25). Point: chord midpoint (0, 0, 0.5) moved to the plane
  // halfway between the capsule's bottom z = 0.25 and the box's top z = 1.
  auto through = findIntersection(Capsuled{{{-2, 0, 0.5}, {2, 0, 0.5}}, 0.25}, box);
  ASSERT_TRUE(through);
  EXPECT_EQ(through->normal, (Vec3d{0, 0, -1}));
  EXPECT_EQ(through->depth, 0.75);
  EXPECT_EQ(through->point, (Vec3d{0, 0, 0.625}));
  // Touching counts; just beyond does not.
  EXPECT_TRUE(testIntersection(Capsuled{{{-3, 0, 2}, {3, 0, 2}}, 1}, box));
  EXPECT_FALSE(testIntersection(Capsuled{{{-3, 0, 2.001}, {3, 0, 2.001}}, 1}, box));
  // Empty box, negative radius.
  EXPECT_FALSE(testIntersection(Capsuled{{{0, 0, 0}, {1, 0, 0}}, 1}, Obbd{}));
  EXPECT_FALSE(findIntersection(Capsuled{{{0, 0, 0}, {1, 0, 0}}, -1}, box));
  // A flat box (the square z = 0, |x|, |y| ≤ 1) pierced by a vertical capsule: the cheapest
  // way out is sideways through the nearer side x = 1 (0.3 + 0.2), not along z.
  const Obbd flat = Obbd::fromAabb(Aabbd{{-1, -1, 0}, {1, 1, 0}});
  auto pierce = findIntersection(Capsuled{{{0.7, 0, -1}, {0.7, 0, 1}}, 0.2}, flat);
  ASSERT_TRUE(pierce);
  EXPECT_NEAR(pierce->depth, 0.5, 1e-15);
  EXPECT_EQ(pierce->normal, (Vec3d{-1, 0, 0}));
  // AABB goes through the OBB of the same box.
  auto aabb =
      findIntersection(Capsuled{{{-2, 0, 0.5}, {2, 0, 0.5}}, 0.25}, Aabbd{{-1, -1, -1}, {1, 1, 1}});
  ASSERT_TRUE(aabb);
  EXPECT_EQ(aabb->depth, 0.75);
  EXPECT_EQ(aabb->normal, (Vec3d{0, 0, -1}));
}

TEST(CapsulePairs, CapsuleTriangleHandComputedContacts) {
  const Triangle3d tri{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
  // Above the face, parallel: normal −z from the capsule to the triangle.
  auto above = findIntersection(Capsuled{{{1, 1, 0.5}, {2, 1, 0.5}}, 1}, tri);
  ASSERT_TRUE(above);
  EXPECT_EQ(above->normal, (Vec3d{0, 0, -1}));
  EXPECT_EQ(above->depth, 0.5);
  // Piercing the face at (1, 1): the shorter end (0.5 below) plus the radius, the triangle
  // pushed down; the point halfway between the capsule's bottom z = −0.75 and the face z = 0.
  auto pierce = findIntersection(Capsuled{{{1, 1, -0.5}, {1, 1, 2}}, 0.25}, tri);
  ASSERT_TRUE(pierce);
  EXPECT_EQ(pierce->depth, 0.75);
  EXPECT_EQ(pierce->normal, (Vec3d{0, 0, -1}));
  EXPECT_EQ(pierce->point, (Vec3d{1, 1, -0.375}));
  // Lying in the triangle's plane across it: depth = radius along the normal.
  auto inPlane = findIntersection(Capsuled{{{-1, 1, 0}, {5, 1, 0}}, 0.5}, tri);
  ASSERT_TRUE(inPlane);
  EXPECT_EQ(inPlane->depth, 0.5);
  EXPECT_EQ(std::abs(inPlane->normal.z), 1);
  // Zero-area triangle (a segment along x) crossed by a capsule along y: depth = radius, the
  // normal orthogonal to both (±z).
  const Triangle3d line{{{0, 0, 0}, {2, 0, 0}, {1, 0, 0}}};
  auto cross = findIntersection(Capsuled{{{1, -1, 0}, {1, 1, 0}}, 0.3}, line);
  ASSERT_TRUE(cross);
  EXPECT_NEAR(cross->depth, 0.3, 1e-15);
  EXPECT_EQ(std::abs(cross->normal.z), 1);
  // A point capsule on a point triangle: depth = radius along the fallback +z.
  const Triangle3d dot{{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}};
  auto pp = findIntersection(Capsuled{{{1, 2, 3}, {1, 2, 3}}, 0.5}, dot);
  ASSERT_TRUE(pp);
  EXPECT_EQ(pp->depth, 0.5);
  EXPECT_EQ(pp->normal, (Vec3d{0, 0, 1}));
  EXPECT_TRUE(testIntersection(Capsuled{{{-1, 1, 1}, {-1, 3, 1}}, std::sqrt(2.0)}, tri));
  EXPECT_FALSE(testIntersection(Capsuled{{{-1, 1, 1}, {-1, 3, 1}}, 1.414}, tri));
}

// A zero-length capsule is a sphere: its contacts are the sphere queries'.
TEST(CapsulePairs, ZeroLengthCapsuleGivesTheSphereContact) {
  Rng<double> rng(2201);
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3d c = rng.vec(-1.5, 1.5);
    const double r = rng.uni(0.05, 1);
    const Capsuled cap{{c, c}, r};
    const Sphered sph{c, r};
    const Obbd box = reference::randomObb(rng, 0);
    const Triangle3d tri = reference::randomTriangle(rng, 0);
    // Equal answers, or a case within rounding of touching.
    auto same = [&](const std::optional<Contact<double>>& x,
                    const std::optional<Contact<double>>& y, double gap) {
      if (x.has_value() != y.has_value()) return std::abs(gap) < 1e-12;
      if (!x) return true;
      ++compared;
      return length(x->point - y->point) <= 1e-12 && length(x->normal - y->normal) <= 1e-9 &&
             std::abs(x->depth - y->depth) <= 1e-12;
    };
    EXPECT_TRUE(same(findIntersection(cap, box), findIntersection(sph, box),
                     reference::pointObb(c, box) - r))
        << "box case " << i;
    if (tri.area() > 0.01) {
      EXPECT_TRUE(same(findIntersection(cap, tri), findIntersection(sph, tri),
                       reference::pointTriangle(tri, c) - r))
          << "triangle case " << i;
    }
  }
  EXPECT_GT(compared, 5000);
}

// ---- random cases ------------------------------------------------------------------------------

template <typename T>
struct Tol;
template <>
struct Tol<double> {
  static constexpr double kBand = 1e-9, kTol = 1e-9, kTau = 1e-6;
};
template <>
struct Tol<float> {
  static constexpr double kBand = 1e-4, kTol = 5e-5, kTau = 1e-3;
};

// Double-precision stand-ins for B: distance of a point, projection on u, translation.
struct RefObb {
  ObbT<double> b;
  double distance(const Vec3d& p) const { return reference::pointObb(p, b); }
  std::pair<double, double> project(const Vec3d& u) const {
    double lo = reference::kInf, hi = -reference::kInf;
    for (int k = 0; k < 8; ++k)
      lo = std::min(lo, dot(u, b.corner(k))), hi = std::max(hi, dot(u, b.corner(k)));
    return {lo, hi};
  }
  RefObb moved(const Vec3d& v) const {
    RefObb r = *this;
    r.b.center = b.center + v;
    return r;
  }
};
struct RefAabb {
  AabbT<double> b;
  double distance(const Vec3d& p) const { return reference::pointAabb(p, b); }
  std::pair<double, double> project(const Vec3d& u) const {
    const Vec3d c = (b.min + b.max) * 0.5, e = (b.max - b.min) * 0.5;
    const double rho = std::abs(u.x) * e.x + std::abs(u.y) * e.y + std::abs(u.z) * e.z;
    return {dot(u, c) - rho, dot(u, c) + rho};
  }
  RefAabb moved(const Vec3d& v) const { return {{b.min + v, b.max + v}}; }
};
struct RefTriangle {
  TriangleT<double> t;
  reference::TriangleDistance dist{t};
  double distance(const Vec3d& p) const { return dist(p); }
  std::pair<double, double> project(const Vec3d& u) const {
    const double a = dot(u, t.v[0]), b = dot(u, t.v[1]), c = dot(u, t.v[2]);
    return {std::min({a, b, c}), std::max({a, b, c})};
  }
  RefTriangle moved(const Vec3d& v) const {
    return RefTriangle{{{t.v[0] + v, t.v[1] + v, t.v[2] + v}}};
  }
};

RefObb toRef(const Obbd& b) {
  return {b};
}
RefObb toRef(const Obb& b) {
  return {toD(b)};
}
RefAabb toRef(const Aabbd& b) {
  return {b};
}
RefAabb toRef(const Aabb& b) {
  return {toD(b)};
}
RefTriangle toRef(const Triangle3d& t) {
  return {t};
}
RefTriangle toRef(const Triangle3& t) {
  return {toD(t)};
}

struct Stats {
  int cases = 0, hits = 0, inside = 0, band = 0, failures = 0;
  double maxDepthError = 0;  // of the separated-segment branch, |depth − (r − distance)|
};

template <typename T, typename Make>
Stats runCapsule(uint64_t seed, int cases, Make make) {
  Rng<T> rng(seed);
  Stats st;
  const double band = Tol<T>::kBand, tol = Tol<T>::kTol, tau = Tol<T>::kTau;
  for (int i = 0; i < cases; ++i) {
    CapsuleT<T> cap{reference::randomSegment(rng), rng.chance(0.05) ? T(0) : rng.uni(0.05, 1)};
    const auto obj = make(rng);
    const auto hit = findIntersection(cap, obj);
    const bool test = testIntersection(cap, obj);
    ++st.cases;
    auto fail = [&](const char* what, double x) {
      if (++st.failures <= 10) ADD_FAILURE() << what << " " << x << ", case " << i;
    };
    if (test != hit.has_value()) {
      fail("test/find disagree", 0);
      continue;
    }
    const auto ref = toRef(obj);
    const SegmentT<double> s = toD(cap.segment);
    const double r = double(cap.radius);
    auto segDist = [&](const auto& shape) {
      return reference::segmentDistance(s, [&](const Vec3d& p) { return shape.distance(p); });
    };
    const double dist = segDist(ref), gap = dist - r;
    if (std::abs(gap) <= band) {
      ++st.band;
      continue;
    }
    if (test != (gap < 0)) {
      fail(test ? "hit a clear miss, gap" : "missed a clear hit, gap", gap);
      continue;
    }
    if (!hit) continue;
    ++st.hits;
    const Vec3d n = toD(hit->normal), point = toD(hit->point);
    const double depth = double(hit->depth);
    if (!(std::abs(length(n) - 1) <= tol)) fail("normal not unit", length(n));
    if (!(depth >= 0)) fail("negative depth", depth);
    if (dist > band) {
      const double e = std::abs(depth + gap);
      st.maxDepthError = std::max(st.maxDepthError, e);
      if (!(e <= tol)) fail("separated-segment depth off by", e);
    } else {
      ++st.inside;
    }
    auto capsuleRange = [&](const Vec3d& u) {
      const double a = dot(u, s.p0), b = dot(u, s.p1);
      return std::pair<double, double>{std::min(a, b) - r, std::max(a, b) + r};
    };
    // (a) never above the overlap along any direction.
    for (int k = 0; k < 19; ++k) {
      Vec3d u = k < 16 ? toD(rng.unit()) : Vec3d{};
      if (k >= 16) u[k - 16] = 1;
      const auto [alo, ahi] = capsuleRange(u);
      const auto [blo, bhi] = ref.project(u);
      const double overlap = std::min(ahi - blo, bhi - alo);
      if (!(depth <= overlap + tol))
        fail("depth above the overlap along a direction by", depth - overlap);
    }
    // (b), (c) moving B along n by depth ± τ separates / keeps them overlapping.
    const double farther = segDist(ref.moved(n * (depth + tau))) - r;
    const double nearer = segDist(ref.moved(n * (depth - tau))) - r;
    if (!(farther >= tau / 2)) fail("moving by depth + tau does not separate, gap", farther);
    if (!(nearer <= -tau / 2)) fail("moving by depth - tau already separates, gap", nearer);
    // Mid-plane, and within depth/2 of both.
    const double top = capsuleRange(n).second, bottom = ref.project(n).first;
    if (!(std::abs(dot(n, point) - (top + bottom) / 2) <= tol))
      fail("point off the mid-plane", dot(n, point) - (top + bottom) / 2);
    const double toA =
        std::max(length(point - reference::closestOnSegment(s.p0, s.p1, point)) - r, 0.0);
    const double toB = ref.distance(point);
    if (!(toA <= depth / 2 + tol) || !(toB <= depth / 2 + tol))
      fail("point farther than depth/2 from a solid", std::max(toA, toB) - depth / 2);
  }
  return st;
}

void report(const char* what, const Stats& s) {
  std::printf(
      "[ %s ] %d cases: %d hits (%d with the segment inside), %d near-touching; max separated "
      "depth error %.3g\n",
      what, s.cases, s.hits, s.inside, s.band, s.maxDepthError);
}

template <typename T>
ObbT<T> makeObb(Rng<T>& rng) {
  return reference::randomObb(rng);
}
template <typename T>
AabbT<T> makeAabb(Rng<T>& rng) {
  return reference::randomAabb(rng);
}
template <typename T>
TriangleT<T> makeTriangle(Rng<T>& rng) {
  return reference::randomTriangle(rng);
}

TEST(CapsulePairs, CapsuleObbMatchesReferenceOnRandomCases) {
  const Stats d = runCapsule<double>(2211, 100000, makeObb<double>);
  const Stats f = runCapsule<float>(2212, 20000, makeObb<float>);
  report("capsule-obb double", d);
  report("capsule-obb float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
  EXPECT_GT(d.inside, 10000);
}

TEST(CapsulePairs, CapsuleAabbMatchesReferenceOnRandomCases) {
  const Stats d = runCapsule<double>(2213, 100000, makeAabb<double>);
  const Stats f = runCapsule<float>(2214, 20000, makeAabb<float>);
  report("capsule-aabb double", d);
  report("capsule-aabb float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

TEST(CapsulePairs, CapsuleTriangleMatchesReferenceOnRandomCases) {
  const Stats d = runCapsule<double>(2215, 100000, makeTriangle<double>);
  const Stats f = runCapsule<float>(2216, 20000, makeTriangle<float>);
  report("capsule-triangle double", d);
  report("capsule-triangle float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
  EXPECT_GT(d.inside, 2000);
}

}  // namespace
}  // namespace tessera
