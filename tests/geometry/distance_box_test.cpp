// Tests of the point–AABB, segment–OBB and segment–AABB distances of geometry/distance.h
// (seed 002 §8 find queries). Hand-made cases with exact answers (through the box, parallel to a
// face, past an edge, flat and empty boxes, zero-length segments), then seeded random cases
// against references that share no code with the implementation: the distance from a point of
// the segment to the box by the per-axis formula |max(|q| − e, 0)|, minimised over the segment
// by golden-section search (convex along the segment), and for point–AABB the twelve face
// triangles. The witnesses must realise the distance and lie on their objects, so the reported
// distance can never be below the true one; the golden-section value is never below it either,
// so both directions of |distance − reference| ≤ tolerance are meaningful.
#include <gtest/gtest.h>

#include <cstdio>

#include "reference_shapes.h"
#include "tessera/geometry/distance.h"

namespace tessera {
namespace {

using reference::Rng;
using reference::toD;

TEST(DistanceBox, PointAabbInsideOutsideAndEmpty) {
  const Aabbd box{{0, 0, 0}, {2, 1, 1}};
  auto in = distance(Vec3d{1, 0.5, 0.5}, box);
  EXPECT_EQ(in.distance, 0);
  EXPECT_EQ(in.closest[1], (Vec3d{1, 0.5, 0.5}));
  auto face = distance(Vec3d{3, 0.5, 0.5}, box);
  EXPECT_EQ(face.distance, 1);
  EXPECT_EQ(face.closest[1], (Vec3d{2, 0.5, 0.5}));
  auto corner = distance(Vec3d{3, 2, -2}, box);
  EXPECT_EQ(corner.squared, 6);
  EXPECT_EQ(corner.closest[1], (Vec3d{2, 1, 0}));
  EXPECT_EQ(distance(Vec3d{0, 0, 0}, Aabbd{}).distance, reference::kInf);
  // A flat box is its rectangle.
  EXPECT_EQ(distance(Vec3d{0.5, 0.5, 3}, Aabbd{{0, 0, 0}, {1, 1, 0}}).distance, 3);
}

TEST(DistanceBox, SegmentObbHandCases) {
  const Obbd box = Obbd::fromAabb(Aabbd{{-1, -1, -1}, {1, 1, 1}});
  // Through the box: 0, both witnesses at the midpoint of the chord x ∈ [−1, 1].
  auto through = distance(Segmentd{{-3, 0.5, 0}, {5, 0.5, 0}}, box);
  EXPECT_EQ(through.distance, 0);
  EXPECT_EQ(through.closest[0], through.closest[1]);
  EXPECT_EQ(through.closest[0], (Vec3d{0, 0.5, 0}));
  EXPECT_EQ(through.param[0], 0.375);
  // Parallel to the top face, above it: the smallest-parameter minimiser is the endpoint.
  auto above = distance(Segmentd{{-0.5, 0, 3}, {0.5, 0, 3}}, box);
  EXPECT_EQ(above.distance, 2);
  EXPECT_EQ(above.param[0], 0);
  EXPECT_EQ(above.closest[1], (Vec3d{-0.5, 0, 1}));
  // Skew past the edge x = 1, y = 1 (along z): the edge–segment pair.
  auto edge = distance(Segmentd{{3, 1, -5}, {1, 3, 5}}, box);
  EXPECT_NEAR(edge.distance, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(edge.closest[1].x, 1, 1e-15);
  EXPECT_NEAR(edge.closest[1].y, 1, 1e-15);
  EXPECT_NEAR(edge.closest[1].z, 0, 1e-15);
  EXPECT_NEAR(edge.param[0], 0.5, 1e-15);
  // Touching a corner counts as meeting.
  EXPECT_EQ(distance(Segmentd{{1, 1, 1}, {2, 2, 2}}, box).distance, 0);
  // Zero-length segment = point–box; empty box = +∞.
  auto point = distance(Segmentd{{0, 3, 0}, {0, 3, 0}}, box);
  EXPECT_EQ(point.distance, 2);
  EXPECT_EQ(point.closest[1], (Vec3d{0, 1, 0}));
  EXPECT_EQ(distance(Segmentd{{0, 0, 0}, {1, 0, 0}}, Obbd{}).distance, reference::kInf);
  // Flat box (the unit square z = 0): over the middle, and past its edge.
  Obbd flat = Obbd::fromAabb(Aabbd{{0, 0, 0}, {1, 1, 0}});
  EXPECT_EQ(distance(Segmentd{{0.5, 0.5, 1}, {0.5, 0.5, 2}}, flat).distance, 1);
  EXPECT_EQ(distance(Segmentd{{0.5, 0.5, 1}, {0.5, 0.5, -2}}, flat).distance, 0);
  EXPECT_NEAR(distance(Segmentd{{2, -1, 0}, {2, 2, 0}}, flat).distance, 1, 1e-15);
  // Rotated box: 45° about z, the corner (√2, 0, z) nearest to a segment along z at x = 2.
  Obbd rot;
  const double h = std::sqrt(0.5);
  rot.center = {0, 0, 0};
  rot.axis[0] = {h, h, 0};
  rot.axis[1] = {-h, h, 0};
  rot.axis[2] = {0, 0, 1};
  rot.extent = {1, 1, 1};
  EXPECT_NEAR(distance(Segmentd{{2, 0, -3}, {2, 0, 3}}, rot).distance, 2 - std::sqrt(2.0), 1e-15);
  // Segment–AABB goes through the same box.
  EXPECT_EQ(distance(Segmentd{{-0.5, 0, 3}, {0.5, 0, 3}}, Aabbd{{-1, -1, -1}, {1, 1, 1}}).distance,
            2);
}

template <typename T>
struct Tol;
template <>
struct Tol<double> {
  static constexpr double kDist = 1e-9;
};
template <>
struct Tol<float> {
  static constexpr double kDist = 2e-5;
};

struct Stats {
  int cases = 0, zero = 0, failures = 0;
  double maxError = 0;
};

// Segment against a box: distance within tolerance of the reference, witnesses on their
// objects and realising the distance, zero exactly when the reference says they meet.
template <typename T, typename Box, typename Query, typename Inside>
void checkSegmentBox(Stats& st, int i, const SegmentT<T>& s, const Box& b, Query query,
                     Inside pointDistance) {
  const DistanceResult<T> r = query(s, b);
  const SegmentT<double> sd = toD(s);
  const double ref = reference::segmentDistance(sd, pointDistance);
  const double tol = Tol<T>::kDist;
  ++st.cases;
  const double err = std::abs(double(r.distance) - ref);
  st.maxError = std::max(st.maxError, err);
  const Vec3d c0 = toD(r.closest[0]), c1 = toD(r.closest[1]);
  const double onSegment = length(c0 - reference::closestOnSegment(sd.p0, sd.p1, c0));
  const double param = length(c0 - sd.at(double(r.param[0])));
  const double inBox = pointDistance(c1);
  const double realise = std::abs(length(c0 - c1) - double(r.distance));
  if (ref == 0) ++st.zero;
  if (!(err <= tol) || !(onSegment <= tol) || !(param <= tol) || !(inBox <= tol) ||
      !(realise <= tol) || (ref == 0 && !(r.distance <= tol))) {
    ++st.failures;
    if (st.failures <= 10)
      ADD_FAILURE() << "case " << i << ": distance " << r.distance << " reference " << ref
                    << " witness off segment " << onSegment << " / param " << param << " off box "
                    << inBox << " realise " << realise;
  }
}

template <typename T>
Stats runSegmentObb(uint64_t seed, int cases) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    const ObbT<T> b = reference::randomObb(rng);
    const SegmentT<T> s = reference::randomSegment(rng);
    const ObbT<double> bd = toD(b);
    checkSegmentBox<T>(
        st, i, s, b, [](const SegmentT<T>& x, const ObbT<T>& y) { return distance(x, y); },
        [&](const Vec3d& p) { return reference::pointObb(p, bd); });
  }
  return st;
}

template <typename T>
Stats runSegmentAabb(uint64_t seed, int cases) {
  Rng<T> rng(seed);
  Stats st;
  for (int i = 0; i < cases; ++i) {
    const AabbT<T> b = reference::randomAabb(rng);
    const SegmentT<T> s = reference::randomSegment(rng);
    const AabbT<double> bd = toD(b);
    checkSegmentBox<T>(
        st, i, s, b, [](const SegmentT<T>& x, const AabbT<T>& y) { return distance(x, y); },
        [&](const Vec3d& p) { return reference::pointAabb(p, bd); });
  }
  return st;
}

void report(const char* what, const Stats& s) {
  std::printf("[ %s ] %d cases, %d meeting; max |distance − reference| %.3g\n", what, s.cases,
              s.zero, s.maxError);
}

TEST(DistanceBox, SegmentObbMatchesGoldenSectionReferenceOnRandomCases) {
  const Stats d = runSegmentObb<double>(2101, 100000);
  const Stats f = runSegmentObb<float>(2102, 30000);
  report("segment-obb double", d);
  report("segment-obb float", f);
  EXPECT_EQ(d.failures, 0);
  EXPECT_EQ(f.failures, 0);
  EXPECT_GT(d.zero, 10000);  // both branches are exercised
}

TEST(DistanceBox, SegmentAabbMatchesGoldenSectionReferenceOnRandomCases) {
  const Stats d = runSegmentAabb<double>(2103, 100000);
  const Stats f = runSegmentAabb<float>(2104, 30000);
  report("segment-aabb double", d);
  report("segment-aabb float", f);
  EXPECT_EQ(d.failures, 0);
  EXPECT_EQ(f.failures, 0);
}

// Point–AABB against the twelve face triangles (a different decomposition), 0 inside.
TEST(DistanceBox, PointAabbMatchesFaceTrianglesOnRandomCases) {
  Rng<double> rng(2105);
  int failures = 0;
  for (int i = 0; i < 100000; ++i) {
    const Aabbd b = reference::randomAabb(rng);
    const Vec3d p = rng.vec(-3, 3);
    const Obbd o = Obbd::fromAabb(b);
    double ref = b.contains(p) ? 0 : reference::kInf;
    for (int axis = 0; axis < 3 && ref > 0; ++axis) {
      for (int side = 0; side < 2; ++side) {
        // The face x_axis = ±: corners with bit `axis` fixed, as two triangles.
        Vec3d q[4];
        int n = 0;
        for (int k = 0; k < 8; ++k)
          if (((k >> axis) & 1) == side) q[n++] = o.corner(k);
        const TriangleT<double> t0{{q[0], q[1], q[3]}}, t1{{q[0], q[3], q[2]}};
        ref = std::min({ref, reference::pointTriangle(t0, p), reference::pointTriangle(t1, p)});
      }
    }
    const auto r = distance(p, b);
    if (!(std::abs(r.distance - ref) <= 1e-12) ||
        !(reference::pointAabb(r.closest[1], b) <= 1e-15)) {
      if (++failures <= 10) ADD_FAILURE() << "case " << i << ": " << r.distance << " vs " << ref;
    }
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace tessera
