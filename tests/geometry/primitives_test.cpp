#include <gtest/gtest.h>

#include <random>

#include "tessera/geometry/aabb.h"
#include "tessera/geometry/plane.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/sphere.h"

namespace tessera {
namespace {

TEST(Aabb, EmptyBoxIsIdentityOfMerge) {
  Aabb e;
  EXPECT_TRUE(e.isEmpty());
  Aabb b;
  b.extend(Vec3f{1, 2, 3});
  b.extend(Vec3f{-1, 0, 5});
  Aabb m = e;
  m.extend(b);
  EXPECT_EQ(m, b);
  EXPECT_EQ(b.min, (Vec3f{-1, 0, 3}));
  EXPECT_EQ(b.max, (Vec3f{1, 2, 5}));
  EXPECT_FLOAT_EQ(b.surfaceArea(), 2 * (2 * 2 + 2 * 2 + 2 * 2));
  EXPECT_EQ(e.surfaceArea(), 0);
}

TEST(Sphere, MergeContainsBothAndIsMinimalAlongCentres) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<double> u(-5, 5), r(0.1, 3);
  for (int i = 0; i < 500; ++i) {
    Sphered a{{u(rng), u(rng), u(rng)}, r(rng)}, b{{u(rng), u(rng), u(rng)}, r(rng)};
    Sphered m = Sphered::merge(a, b);
    double d = distance(a.center, b.center);
    // Contains both (up to rounding): centre distance + radius ≤ merged radius.
    EXPECT_LE(distance(m.center, a.center) + a.radius, m.radius * (1 + 1e-12));
    EXPECT_LE(distance(m.center, b.center) + b.radius, m.radius * (1 + 1e-12));
    // Minimal: the radius is the larger of the two or half the span along the centre line.
    double expected = std::max({a.radius, b.radius, (d + a.radius + b.radius) / 2});
    if (d + b.radius <= a.radius) expected = a.radius;
    if (d + a.radius <= b.radius) expected = b.radius;
    EXPECT_NEAR(m.radius, expected, 1e-12);
  }
  EXPECT_EQ(Sphered::merge(Sphered{}, Sphered{{1, 1, 1}, 2}).radius, 2);
}

TEST(Plane, SignedDistanceIsPositiveOnTheCounterClockwiseSide) {
  Planed p = Planed::fromPoints({0, 0, 1}, {1, 0, 1}, {0, 1, 1});
  EXPECT_EQ(p.normal, (Vec3d{0, 0, 1}));
  EXPECT_DOUBLE_EQ(p.signedDistance({5, -3, 4}), 3);
  EXPECT_DOUBLE_EQ(p.signedDistance({0, 0, -1}), -2);
  EXPECT_EQ(p.project({2, 3, 7}), (Vec3d{2, 3, 1}));
  EXPECT_FALSE(Planed::fromPoints({0, 0, 0}, {1, 1, 1}, {2, 2, 2}).isValid());
}

TEST(Ray, PointsAlongRayAndSegment) {
  Rayd r{{1, 0, 0}, {0, 2, 0}};
  EXPECT_EQ(r.at(1.5), (Vec3d{1, 3, 0}));
  Segmentd s{{0, 0, 0}, {3, 4, 0}};
  EXPECT_DOUBLE_EQ(s.length(), 5);
  EXPECT_EQ(s.center(), (Vec3d{1.5, 2, 0}));
}

}  // namespace
}  // namespace tessera
