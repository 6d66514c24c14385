// Tests of the AABB–AABB (geometry/intersect_linear.h) and OBB–OBB (geometry/separating_axis.h)
// contact finds, seed 002 §8–9: normal = the separating-axis candidate of least overlap, depth =
// that overlap, point on the mid-plane between the deepest features.
//
// Reference: the projections of the eight corners of each box (no projected-radius formula), on
// the candidate axes the test builds itself (A's and B's axes, and the normalised A_i × B_j of
// length above 1e-6), the least overlap being the penetration depth (every face normal of the
// Minkowski difference of two boxes is among them). Checked on every case: test ==
// find.has_value(); depth = max(0, least reference overlap); depth = the corner overlap along the
// returned normal (so the normal realises it); depth ≤ the overlap along 16 random directions
// (no direction is cheaper); the point on the mid-plane and within depth/2 of one of the boxes
// (of both, for AABBs, whose point also lies in the intersection box across the normal).
#include <gtest/gtest.h>

#include <cstdio>
#include <utility>
#include <vector>

#include "reference_shapes.h"
#include "tessera/geometry/intersect_linear.h"
#include "tessera/geometry/separating_axis.h"

namespace tessera {
namespace {

using reference::Rng;
using reference::toD;

TEST(BoxContact, AabbHandComputedContacts) {
  const Aabbd a{{0, 0, 0}, {2, 2, 2}};
  auto side = findIntersection(a, Aabbd{{1.5, 0.5, -1}, {4, 1.5, 3}});
  ASSERT_TRUE(side);
  EXPECT_EQ(side->depth, 0.5);
  EXPECT_EQ(side->normal, (Vec3d{1, 0, 0}));
  EXPECT_EQ(side->point, (Vec3d{1.75, 1, 1}));
  // B inside A: the cheapest way out is −x by 2 (B's max x to A's min x), the point halfway
  // between them, centred on B across.
  auto inside = findIntersection(Aabbd{{0, 0, 0}, {4, 4, 4}}, Aabbd{{1, 1, 1}, {2, 3, 3.5}});
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->depth, 2);
  EXPECT_EQ(inside->normal, (Vec3d{-1, 0, 0}));
  EXPECT_EQ(inside->point, (Vec3d{1, 2, 2.25}));
  // Touching faces: depth 0.
  auto touch = findIntersection(Aabbd{{0, 0, 0}, {1, 1, 1}}, Aabbd{{1, 0, 0}, {2, 1, 1}});
  ASSERT_TRUE(touch);
  EXPECT_EQ(touch->depth, 0);
  EXPECT_EQ(touch->normal, (Vec3d{1, 0, 0}));
  EXPECT_EQ(touch->point, (Vec3d{1, 0.5, 0.5}));
  // Flat box lying in A's top face: depth 0 along z (the tie goes to the lower axis x only when
  // its overlap is as small).
  auto flat = findIntersection(a, Aabbd{{0.5, 0.5, 2}, {1.5, 1.5, 2}});
  ASSERT_TRUE(flat);
  EXPECT_EQ(flat->depth, 0);
  EXPECT_EQ(flat->normal, (Vec3d{0, 0, 1}));
  EXPECT_FALSE(findIntersection(a, Aabbd{{2.5, 0, 0}, {3, 1, 1}}));
  EXPECT_FALSE(findIntersection(a, Aabbd{}));
}

TEST(BoxContact, ObbHandComputedContacts) {
  const Obbd a = Obbd::fromAabb(Aabbd{{-1, -1, -1}, {1, 1, 1}});
  // B: the cube turned 45° about x, its lowest edge (along x) 0.1 below A's top face. The
  // least overlap is A's z axis; B's deepest feature is that edge, taken at its point nearest
  // A's centre (x = 0); the point is halfway between z = 0.9 and z = 1.
  const double h = std::sqrt(0.5), s2 = std::sqrt(2.0);
  Obbd b;
  b.center = {0, 0, 1 + s2 - 0.1};
  b.axis[0] = {1, 0, 0};
  b.axis[1] = {0, h, h};
  b.axis[2] = {0, -h, h};
  b.extent = {1, 1, 1};
  auto c = findIntersection(a, b);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->depth, 0.1, 1e-14);
  EXPECT_EQ(c->normal, (Vec3d{0, 0, 1}));
  EXPECT_NEAR(c->point.x, 0, 1e-15);
  EXPECT_NEAR(c->point.y, 0, 1e-15);
  EXPECT_NEAR(c->point.z, 0.95, 1e-14);
  // The same pair swapped: normal reversed, same depth; the face is now B's.
  auto r = findIntersection(b, a);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->depth, 0.1, 1e-14);
  EXPECT_NEAR(length(r->normal + Vec3d{0, 0, 1}), 0, 1e-15);
  EXPECT_NEAR(r->point.z, 0.95, 1e-14);
  // Axis-aligned OBBs give the AABB contact.
  const Aabbd ab{{1.5, 0.5, -1}, {4, 1.5, 3}};
  auto o = findIntersection(Obbd::fromAabb(Aabbd{{0, 0, 0}, {2, 2, 2}}), Obbd::fromAabb(ab));
  ASSERT_TRUE(o);
  EXPECT_EQ(o->depth, 0.5);
  EXPECT_EQ(o->normal, (Vec3d{1, 0, 0}));
  EXPECT_EQ(o->point.x, 1.75);
  // Separated, and empty.
  Obbd far = b;
  far.center.z += 0.2;
  EXPECT_FALSE(findIntersection(a, far));
  EXPECT_FALSE(findIntersection(a, Obbd{}));
}

template <typename T>
struct Tol;
template <>
struct Tol<double> {
  static constexpr double kTol = 1e-9;
};
template <>
struct Tol<float> {
  static constexpr double kTol = 2e-5;
};

struct Corners {
  Vec3d p[8];
  std::pair<double, double> project(const Vec3d& u) const {
    double lo = reference::kInf, hi = -reference::kInf;
    for (const Vec3d& x : p) lo = std::min(lo, dot(u, x)), hi = std::max(hi, dot(u, x));
    return {lo, hi};
  }
};
// Overlap when B moves along +u: A's max minus B's min.
double overlapAlong(const Corners& a, const Corners& b, const Vec3d& u) {
  return a.project(u).second - b.project(u).first;
}

struct Stats {
  int cases = 0, hits = 0, edgeEdge = 0, failures = 0;
  double maxError = 0;
};

// The checks shared by both pair types; `axes` are the reference candidates, `distA/B` the
// reference point distances to the boxes.
template <typename T, typename DistA, typename DistB>
void checkContact(Stats& st, Rng<T>& rng, int i, const std::optional<Contact<T>>& c, bool test,
                  const Corners& ca, const Corners& cb, const std::vector<Vec3d>& axes, DistA distA,
                  DistB distB, bool both) {
  const double tol = Tol<T>::kTol;
  ++st.cases;
  auto fail = [&](const char* what, double x) {
    if (++st.failures <= 10) ADD_FAILURE() << what << " " << x << ", case " << i;
  };
  if (test != c.has_value()) return fail("test/find disagree", 0);
  double least = reference::kInf;
  for (const Vec3d& u : axes)
    least = std::min({least, overlapAlong(ca, cb, u), overlapAlong(ca, cb, -u)});
  if (!c) {
    if (least > tol) fail("missed an overlap of", least);
    return;
  }
  ++st.hits;
  const Vec3d n = toD(c->normal), p = toD(c->point);
  const double depth = double(c->depth);
  const double err = std::abs(depth - std::max(least, 0.0));
  st.maxError = std::max(st.maxError, err);
  if (!(err <= tol)) fail("depth is not the least overlap, off by", err);
  if (!(std::abs(length(n) - 1) <= tol)) fail("normal not unit", length(n));
  const double along = overlapAlong(ca, cb, n);
  if (!(std::abs(depth - std::max(along, 0.0)) <= tol))
    fail("normal does not realise the depth", along);
  for (int k = 0; k < 16; ++k) {
    const Vec3d u = toD(rng.unit());
    const double o = std::min(overlapAlong(ca, cb, u), overlapAlong(ca, cb, -u));
    if (!(depth <= std::max(o, 0.0) + tol)) fail("a random direction overlaps less by", depth - o);
  }
  const double top = ca.project(n).second, bottom = cb.project(n).first;
  if (!(std::abs(dot(n, p) - (top + bottom) / 2) <= tol)) fail("point off the mid-plane", 0);
  const double da = distA(p), db = distB(p);
  if (both ? !(std::max(da, db) <= depth / 2 + tol) : !(std::min(da, db) <= depth / 2 + tol))
    fail("point too far from the boxes", std::min(da, db) - depth / 2);
}

template <typename T>
ObbT<T> relatedObb(Rng<T>& rng, const ObbT<T>& a) {
  ObbT<T> b = reference::randomObb(rng);
  const int kind = rng.index(10);
  if (kind == 0) {  // same axes
    for (int k = 0; k < 3; ++k) b.axis[k] = a.axis[k];
  } else if (kind == 1) {  // turned about A's third axis: parallel edges along it
    const T angle = rng.uni(0, 3), c = std::cos(angle), s = std::sin(angle);
    b.axis[0] = a.axis[0] * c + a.axis[1] * s;
    b.axis[1] = a.axis[1] * c - a.axis[0] * s;
    b.axis[2] = a.axis[2];
  }
  return b;
}

template <typename T>
Stats runObb(uint64_t seed, int cases) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    const ObbT<T> a = reference::randomObb(rng), b = relatedObb(rng, a);
    const auto c = findIntersection(a, b);
    const bool test = testIntersection(a, b);
    const ObbT<double> ad = toD(a), bd = toD(b);
    Corners ca, cb;
    for (int k = 0; k < 8; ++k) ca.p[k] = ad.corner(k), cb.p[k] = bd.corner(k);
    std::vector<Vec3d> axes;
    for (int k = 0; k < 3; ++k) axes.push_back(ad.axis[k]), axes.push_back(bd.axis[k]);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) {
        const Vec3d x = cross(ad.axis[k], bd.axis[j]);
        if (length(x) > 1e-6) axes.push_back(normalize(x));
      }
    checkContact(
        st, rng, i, c, test, ca, cb, axes,
        [&](const Vec3d& p) { return reference::pointObb(p, ad); },
        [&](const Vec3d& p) { return reference::pointObb(p, bd); }, false);
    if (c) {
      bool face = false;
      for (int k = 0; k < 3; ++k)
        face = face || std::abs(dot(toD(c->normal), ad.axis[k])) > 0.999 ||
               std::abs(dot(toD(c->normal), bd.axis[k])) > 0.999;
      st.edgeEdge += !face;
    }
  }
  return st;
}

template <typename T>
Stats runAabb(uint64_t seed, int cases) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    const AabbT<T> a = reference::randomAabb(rng), b = reference::randomAabb(rng);
    const auto c = findIntersection(a, b);
    const bool test = testIntersection(a, b);
    const AabbT<double> ad = toD(a), bd = toD(b);
    const Obbd oa = Obbd::fromAabb(ad), ob = Obbd::fromAabb(bd);
    Corners ca, cb;
    for (int k = 0; k < 8; ++k) ca.p[k] = oa.corner(k), cb.p[k] = ob.corner(k);
    const std::vector<Vec3d> axes{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    checkContact(
        st, rng, i, c, test, ca, cb, axes,
        [&](const Vec3d& p) { return reference::pointAabb(p, ad); },
        [&](const Vec3d& p) { return reference::pointAabb(p, bd); }, true);
    if (c) {  // across the normal the point is the centre of the intersection box
      for (int k = 0; k < 3; ++k) {
        if (c->normal[k] != 0) continue;
        const double lo = std::max(ad.min[k], bd.min[k]), hi = std::min(ad.max[k], bd.max[k]);
        if (!(std::abs(double(c->point[k]) - (lo + hi) / 2) <= Tol<T>::kTol)) {
          ++st.failures;
          ADD_FAILURE() << "point not centred in the intersection box, case " << i;
        }
      }
    }
  }
  return st;
}

void report(const char* what, const Stats& s) {
  std::printf("[ %s ] %d cases: %d overlapping (%d edge-edge normals); max depth error %.3g\n",
              what, s.cases, s.hits, s.edgeEdge, s.maxError);
}

TEST(BoxContact, ObbLeastOverlapMatchesCornerProjectionsOnRandomPairs) {
  const Stats d = runObb<double>(2301, 100000);
  const Stats f = runObb<float>(2302, 30000);
  report("obb-obb double", d);
  report("obb-obb float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
  EXPECT_GT(d.edgeEdge, 1000);
}

TEST(BoxContact, AabbLeastOverlapMatchesCornerProjectionsOnRandomPairs) {
  const Stats d = runAabb<double>(2303, 100000);
  const Stats f = runAabb<float>(2304, 30000);
  report("aabb-aabb double", d);
  report("aabb-aabb float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

}  // namespace
}  // namespace tessera
