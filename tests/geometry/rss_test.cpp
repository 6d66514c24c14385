// Rectangle swept spheres (src/tessera/geometry/rss.h). References that do not share the
// rectangle code's case analysis:
//   - rectangle–rectangle distance: each rectangle split into two triangles and the minimum of
//     the four triangle–triangle distances of distance.h (edge–triangle decomposition);
//   - the fit: every fitted point's distance to the rectangle (clamped in-plane coordinates) is
//     at most the radius;
//   - the lower bound: never above the distance between points sampled inside both RSS.
#include "tessera/geometry/rss.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "tessera/geometry/distance.h"
#include "tessera/geometry/obb_fit.h"

namespace tessera {
namespace {

using Rng = std::mt19937_64;

Vec3d corner(const Rssd& r, double s0, double s1) {
  return r.center + r.axis[0] * (s0 * r.length[0]) + r.axis[1] * (s1 * r.length[1]);
}

double referenceDistance(const Rssd& a, const Rssd& b) {
  auto halves = [](const Rssd& r) {
    const Vec3d p0 = corner(r, -1, -1), p1 = corner(r, 1, -1), p2 = corner(r, 1, 1),
                p3 = corner(r, -1, 1);
    return std::vector<Triangle3d>{{{p0, p1, p2}}, {{p0, p2, p3}}};
  };
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle3d& x : halves(a))
    for (const Triangle3d& y : halves(b)) best = std::min(best, distance(x, y).distance);
  return best;
}

// A random orthonormal frame (rows), right-handed.
Mat3<double> randomFrame(Rng& rng) {
  std::normal_distribution<double> n;
  Vec3d x{n(rng), n(rng), n(rng)}, y{n(rng), n(rng), n(rng)};
  x = normalize(x);
  y = normalize(y - x * dot(x, y));
  return Mat3<double>::fromRows(x, y, cross(x, y));
}

// Random rectangle pairs, with a share of the configurations where the case analysis has its
// boundaries: zero half-lengths (segments and points), parallel and coplanar rectangles,
// rectangles crossing each other, and corners snapped onto the other rectangle.
Rssd randomRectangle(Rng& rng, const Rssd* other) {
  std::uniform_real_distribution<double> u(-1, 1), len(0, 1);
  std::uniform_int_distribution<int> kind(0, 9);
  Rssd r;
  const Mat3<double> f = randomFrame(rng);
  for (int i = 0; i < 3; ++i) r.axis[i] = f[i];
  r.center = Vec3d{u(rng), u(rng), u(rng)} * 1.5;
  r.length[0] = len(rng);
  r.length[1] = len(rng);
  switch (other ? kind(rng) : 9) {
    case 0:  // a segment or a point
      r.length[0] = 0;
      if (len(rng) < 0.5) r.length[1] = 0;
      break;
    case 1:  // parallel
      for (int i = 0; i < 3; ++i) r.axis[i] = other->axis[i];
      break;
    case 2:  // coplanar
      for (int i = 0; i < 3; ++i) r.axis[i] = other->axis[i];
      r.center = other->center + other->axis[0] * u(rng) + other->axis[1] * u(rng);
      break;
    case 3:  // in the other's plane, rotated
      r.axis[2] = other->axis[2];
      r.axis[0] = normalize(other->axis[0] * u(rng) + other->axis[1] * u(rng));
      r.axis[1] = cross(r.axis[2], r.axis[0]);
      r.center = other->center + other->axis[0] * u(rng) + other->axis[1] * u(rng);
      break;
    case 4:  // centred on the other: they cross
      r.center = other->center + other->axis[0] * (0.3 * u(rng) * other->length[0]);
      break;
    default:
      break;
  }
  return r;
}

TEST(Rss, RectangleDistanceEqualsTheTriangleReference) {
  Rng rng(11);
  int zero = 0;
  for (int i = 0; i < 100000; ++i) {
    const Rssd a = randomRectangle(rng, nullptr);
    const Rssd b = randomRectangle(rng, &a);
    const double got = std::sqrt(rectangleDistanceSquared(a, b));
    const double want = referenceDistance(a, b);
    zero += want == 0;
    ASSERT_NEAR(got, want, 1e-12 * (1 + length(a.center) + length(b.center))) << "case " << i;
    // Symmetric.
    ASSERT_NEAR(std::sqrt(rectangleDistanceSquared(b, a)), got, 1e-12) << "case " << i;
  }
  EXPECT_GT(zero, 5000);  // the touching and crossing cases are exercised
}

TEST(Rss, HandBuiltRectangleDistances) {
  Rssd a;  // [−1, 1] × [−2, 2] in z = 0
  a.length[0] = 1;
  a.length[1] = 2;
  Rssd b = a;
  b.center = {0, 0, 3};  // parallel, above: the plane distance
  EXPECT_DOUBLE_EQ(rectangleDistanceSquared(a, b), 9.0);
  b.center = {5, 0, 0};  // coplanar, beside: edge to edge
  EXPECT_DOUBLE_EQ(rectangleDistanceSquared(a, b), 9.0);
  b.center = {4, 7, 0};  // coplanar, corner to corner: (2, 3)
  EXPECT_DOUBLE_EQ(rectangleDistanceSquared(a, b), 13.0);
  // b stands upright through a's centre: they cross.
  b.center = {0, 0, 0};
  b.axis[0] = {0, 0, 1};
  b.axis[1] = {0, 1, 0};
  b.axis[2] = {-1, 0, 0};
  EXPECT_EQ(rectangleDistanceSquared(a, b), 0.0);
  // The same, lifted so that its lower edge is 0.5 above a: edge to face.
  b.center = {0, 0, 1.5};
  EXPECT_DOUBLE_EQ(rectangleDistanceSquared(a, b), 0.25);
}

TEST(Rss, FittedRssHoldsItsPoints) {
  Rng rng(12);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 2000; ++trial) {
    const Mat3<double> f = randomFrame(rng);
    std::vector<Vec3d> points(1 + size_t(trial % 40));
    const Vec3d scale{1 + std::abs(n(rng)), 1 + std::abs(n(rng)), 0.3 * std::abs(n(rng))};
    for (Vec3d& p : points) p = Vec3d{n(rng) * scale.x, n(rng) * scale.y, n(rng) * scale.z};
    for (Vec3d& p : points) p = f[0] * p.x + f[1] * p.y + f[2] * p.z + Vec3d{3, -2, 1};
    const Rssd r = fitRss(fitObbToAxes(f, points), points);
    ASSERT_GE(r.length[0], 0);
    ASSERT_GE(r.length[1], 0);
    for (const Vec3d& p : points) {
      const Vec3d d = p - r.center;
      const double x = std::max(0.0, std::abs(dot(d, r.axis[0])) - r.length[0]);
      const double y = std::max(0.0, std::abs(dot(d, r.axis[1])) - r.length[1]);
      const double z = dot(d, r.axis[2]);
      ASSERT_LE(std::sqrt(x * x + y * y + z * z), r.radius + 1e-12) << "trial " << trial;
    }
  }
  // A flat point set gets radius 0 and its exact bounding rectangle.
  const std::vector<Vec3d> flat{{-1, 0, 0}, {2, 1, 0}, {0, -3, 0}};
  const Rssd r = fitRss(fitObbToAxes(Mat3<double>::identity(), flat), flat);
  EXPECT_EQ(r.radius, 0);
  EXPECT_DOUBLE_EQ(r.length[0], 1.5);
  EXPECT_DOUBLE_EQ(r.length[1], 2);
  EXPECT_DOUBLE_EQ(r.center.x, 0.5);
  EXPECT_DOUBLE_EQ(r.center.y, -1);
}

TEST(Rss, LowerBoundNeverExceedsTheDistanceOfHeldPoints) {
  Rng rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    Rssd a = randomRectangle(rng, nullptr), b = randomRectangle(rng, &a);
    a.radius = 0.3 * (u(rng) + 1);
    b.radius = 0.3 * (u(rng) + 1);
    const double bound = distanceLowerBound(a, b);
    ASSERT_GE(bound, 0);
    // The bound is the rectangles' distance less the radii, clamped at 0.
    ASSERT_NEAR(bound, std::max(0.0, referenceDistance(a, b) - a.radius - b.radius), 1e-11);
    // Points held by each RSS: a rectangle point plus an offset within the radius.
    auto held = [&](const Rssd& r) {
      Vec3d off{u(rng), u(rng), u(rng)};
      off = length(off) > 1 ? normalize(off) : off;
      return corner(r, u(rng), u(rng)) + off * r.radius;
    };
    for (int k = 0; k < 8; ++k) ASSERT_LE(bound, length(held(a) - held(b)) + 1e-12);
  }
}

}  // namespace
}  // namespace tessera
