// Moving OBBs and convex polyhedra (src/tessera/geometry/moving_separating_axis.cpp) against
// fine time stepping with the stationary separating-axis test, and the polyhedron version
// (projected vertices) against the box version (projected radii) on the same boxes.
#include "tessera/geometry/moving_separating_axis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tessera/core/quat.h"
#include "tessera/geometry/separating_axis.h"

namespace tessera {
namespace {

Obbd randomBox(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Mat3<double> r =
      Quat<double>::fromAxisAngle(normalize(Vec3d{u(rng), u(rng), u(rng) + 1e-3}), 3.2 * u(rng))
          .toMatrix();
  Obbd b;
  b.center = Vec3d{u(rng), u(rng), u(rng)} * spread;
  for (int i = 0; i < 3; ++i) b.axis[i] = r.column(i);
  b.extent = {0.2 + 0.8 * std::abs(u(rng)), 0.2 + 0.8 * std::abs(u(rng)),
              0.05 + 0.8 * std::abs(u(rng))};
  return b;
}

Obbd moved(Obbd b, const Vec3d& v, double t) {
  b.center = b.center + v * t;
  return b;
}

ConvexPolyhedrond polyhedronOf(const Obbd& b) {
  ConvexPolyhedrond p;
  for (int k = 0; k < 8; ++k) p.vertices.push_back(b.corner(k));
  // Corner k: bit i → +extent along axis i; faces CCW seen from outside (right-handed axes).
  p.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  p.derive();
  return p;
}

TEST(MovingSeparatingAxis, ObbFirstContactMatchesTimeStepping) {
  std::mt19937 rng(404);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr double kTMax = 2;
  constexpr int kSteps = 400;
  int hits = 0, starts_inside = 0;
  for (int c = 0; c < 3000; ++c) {
    const Obbd a = randomBox(rng, 3), b = randomBox(rng, 3);
    const Vec3d va = Vec3d{u(rng), u(rng), u(rng)} * 2.0, vb = Vec3d{u(rng), u(rng), u(rng)} * 2.0;
    const MovingContact<double> m = findFirstContact(a, va, b, vb, kTMax);
    int first = -1, last = -1;
    for (int k = 0; k <= kSteps; ++k) {
      const double t = kTMax * k / kSteps;
      if (testIntersection(moved(a, va, t), moved(b, vb, t))) {
        if (first < 0) first = k;
        last = k;
      }
    }
    if (first >= 0) {
      ASSERT_TRUE(m.intersects) << c;
      EXPECT_LE(m.t_first, kTMax * first / kSteps + 1e-9) << c;
      EXPECT_GE(m.t_last, kTMax * last / kSteps - 1e-9) << c;
      if (first > 0) {
        EXPECT_GT(m.t_first, kTMax * (first - 1) / kSteps - 1e-9) << c;
      }
    }
    if (m.intersects) {
      ++hits;
      starts_inside += m.t_first == 0;
      // The contact interval is where they overlap: its middle overlaps, and just before
      // t_first (when positive) they are apart.
      const double end = std::min(m.t_last, kTMax);
      const double mid = (m.t_first + end) / 2, before = m.t_first - 1e-6;
      if (end - m.t_first > 1e-6) {
        EXPECT_TRUE(testIntersection(moved(a, va, mid), moved(b, vb, mid))) << c;
      }
      if (m.t_first > 1e-6) {
        EXPECT_FALSE(testIntersection(moved(a, va, before), moved(b, vb, before))) << c;
      }
    } else {
      EXPECT_LT(first, 0) << c;
    }
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(starts_inside, 20);
  EXPECT_LT(hits, 2900);
}

TEST(MovingSeparatingAxis, PolyhedronEqualsObbOnTheSameBoxes) {
  std::mt19937 rng(505);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int c = 0; c < 3000; ++c) {
    const Obbd a = randomBox(rng, 3), b = randomBox(rng, 3);
    const Vec3d va = Vec3d{u(rng), u(rng), u(rng)} * 2.0, vb = Vec3d{u(rng), u(rng), u(rng)} * 2.0;
    const MovingContact<double> box = findFirstContact(a, va, b, vb, 2.0);
    const MovingContact<double> poly =
        findFirstContact(polyhedronOf(a), va, polyhedronOf(b), vb, 2.0);
    ASSERT_EQ(box.intersects, poly.intersects) << c;
    if (box.intersects) {
      ++hits;
      EXPECT_NEAR(box.t_first, poly.t_first, 1e-9) << c;
      EXPECT_NEAR(std::min(box.t_last, 10.0), std::min(poly.t_last, 10.0), 1e-9) << c;
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(MovingSeparatingAxis, HandComputedContacts) {
  Obbd a, b;
  a.center = {0, 0, 0}, a.extent = {1, 1, 1};
  b.center = {5, 0, 0}, b.extent = {1, 1, 1};
  // B moves towards A at 1 per unit time: faces meet at t = 3, B passes through until t = 7.
  MovingContact<double> m = findFirstContact(a, {0, 0, 0}, b, {-1, 0, 0}, 10.0);
  ASSERT_TRUE(m.intersects);
  EXPECT_DOUBLE_EQ(m.t_first, 3.0);
  EXPECT_DOUBLE_EQ(m.t_last, 7.0);
  EXPECT_FALSE(findFirstContact(a, {0, 0, 0}, b, {-1, 0, 0}, 2.9).intersects);   // too late
  EXPECT_FALSE(findFirstContact(a, {0, 0, 0}, b, {1, 0, 0}, 100.0).intersects);  // moving away
  // Both moving: A right at 1, B left at 1 → the gap of 3 closes at t = 1.5.
  m = findFirstContact(a, {1, 0, 0}, b, {-1, 0, 0}, 10.0);
  EXPECT_DOUBLE_EQ(m.t_first, 1.5);
  // Overlapping and at rest: from 0, forever.
  b.center = {1.5, 0, 0};
  m = findFirstContact(a, {0, 0, 0}, b, {0, 0, 0}, 1.0);
  EXPECT_TRUE(m.intersects);
  EXPECT_EQ(m.t_first, 0.0);
  EXPECT_TRUE(std::isinf(m.t_last));
  // Passing beside: B moves along y at x = 2.5 (gap 0.5): never.
  b.center = {2.5, -5, 0};
  EXPECT_FALSE(findFirstContact(a, {0, 0, 0}, b, {0, 1, 0}, 100.0).intersects);
  EXPECT_FALSE(findFirstContact(Obbd{}, {}, b, {}, 1.0).intersects);
}

}  // namespace
}  // namespace tessera
