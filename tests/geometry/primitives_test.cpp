#include <gtest/gtest.h>

#include <random>

#include "tessera/geometry/aabb.h"
#include "tessera/geometry/capsule.h"
#include "tessera/geometry/convex_polyhedron.h"
#include "tessera/geometry/obb.h"
#include "tessera/geometry/plane.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/sphere.h"
#include "tessera/geometry/triangle.h"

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

TEST(Triangle, AreaNormalAndBarycentricPoints) {
  const Triangle3d t{{{0, 0, 0}, {2, 0, 0}, {0, 3, 0}}};
  EXPECT_DOUBLE_EQ(t.area(), 3.0);
  EXPECT_EQ(t.normalTimesTwiceArea(), (Vec3d{0, 0, 6}));
  EXPECT_EQ(t.at(0.5, 0.5), (Vec3d{1, 1.5, 0}));
  EXPECT_EQ(t.centroid(), (Vec3d{2.0 / 3, 1, 0}));
  EXPECT_TRUE((Triangle3d{{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}}).isDegenerate());
}

TEST(Obb, LocalCoordinatesCornersAndContainment) {
  Obbd b;
  b.center = {1, 2, 3};
  const double s = std::sqrt(0.5);
  b.axis[0] = {s, s, 0};
  b.axis[1] = {-s, s, 0};
  b.axis[2] = {0, 0, 1};
  b.extent = {2, 1, 0.5};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3d local{3 * u(rng), 3 * u(rng), 3 * u(rng)};
    const Vec3d p = b.toWorld(local);
    const Vec3d back = b.toLocal(p);
    EXPECT_NEAR(back.x, local.x, 1e-12);
    EXPECT_NEAR(back.y, local.y, 1e-12);
    EXPECT_NEAR(back.z, local.z, 1e-12);
    EXPECT_EQ(b.contains(p),
              std::abs(local.x) <= 2 && std::abs(local.y) <= 1 && std::abs(local.z) <= 0.5)
        << i;
  }
  for (int k = 0; k < 8; ++k) {
    const Vec3d q = b.toLocal(b.corner(k));
    EXPECT_NEAR(std::abs(q.x), 2, 1e-12);
    EXPECT_NEAR(q.z, (k & 4) ? 0.5 : -0.5, 1e-12);
  }
  const Obbd a = Obbd::fromAabb(Aabbd{{0, 0, 0}, {2, 4, 6}});
  EXPECT_EQ(a.center, (Vec3d{1, 2, 3}));
  EXPECT_EQ(a.extent, (Vec3d{1, 2, 3}));
  EXPECT_TRUE(Obbd{}.isEmpty());
}

TEST(ConvexPolyhedron, DeriveGivesOutwardPlanesAndEachEdgeOnce) {
  ConvexPolyhedrond cube;
  for (int k = 0; k < 8; ++k)
    cube.vertices.push_back({double(k & 1), double((k >> 1) & 1), double(k >> 2)});
  cube.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  cube.derive();
  ASSERT_EQ(cube.planes.size(), 6u);
  EXPECT_EQ(cube.edges.size(), 12u);
  for (const Planed& p : cube.planes) {
    EXPECT_NEAR(length(p.normal), 1, 1e-12);
    // Outward: the centre is behind every face plane.
    EXPECT_LT(p.signedDistance({0.5, 0.5, 0.5}), 0);
    for (const Vec3d& v : cube.vertices) EXPECT_LE(p.signedDistance(v), 1e-12);
  }
  const Capsuled c{{{0, 0, 0}, {0, 0, 2}}, 0.5};
  EXPECT_DOUBLE_EQ(c.segment.length(), 2.0);
}

}  // namespace
}  // namespace tessera
