// Point queries and the penetration estimate on OBB trees (src/tessera/collision/
// penetration.h), against references that share nothing with the tree code:
//   - inside: the generalised winding number, the sum of the signed solid angles of all
//     triangles seen from the point (Van Oosterom–Strackee), rounded;
//   - closest point: the minimum point–triangle distance over all triangles;
//   - penetration: every vertex of each mesh tested by the winding number and measured by the
//     all-triangles distance; and the analytic overlap of two spheres.
#include "tessera/collision/penetration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tessera/core/quat.h"
#include "tessera/geometry/distance.h"
#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

std::vector<Triangle3d> triangles(const TriangleMesh& m, const Pose& p = {}) {
  std::vector<Triangle3d> out(m.triangleCount());
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Vec3f& q = m.positions[m.indices[3 * i + size_t(k)]];
      out[i].v[k] = p.rotation * Vec3d{q.x, q.y, q.z} + p.translation;
    }
  return out;
}

double windingNumber(const std::vector<Triangle3d>& tris, const Vec3d& p) {
  double sum = 0;
  for (const Triangle3d& t : tris) {
    const Vec3d a = t.v[0] - p, b = t.v[1] - p, c = t.v[2] - p;
    const double la = length(a), lb = length(b), lc = length(c);
    const double num = dot(a, cross(b, c));
    const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * std::numbers::pi);
}

bool insideReference(const std::vector<Triangle3d>& tris, const Vec3d& p) {
  return std::abs(windingNumber(tris, p)) > 0.5;
}

double distanceReference(const std::vector<Triangle3d>& tris, const Vec3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle3d& t : tris) best = std::min(best, distance(p, t).distance);
  return best;
}

Pose randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Quat<double> q =
      Quat<double>::fromAxisAngle(normalize(Vec3d{u(rng), u(rng), u(rng) + 1e-3}), 3.2 * u(rng));
  return {q.toMatrix(), Vec3d{u(rng), u(rng), u(rng)} * spread};
}

TEST(PointQueries, ContainsAndClosestPointEqualTheReferences) {
  const TriangleMesh m = *torus(1, 0.4f, 32, 14);
  const std::vector<Triangle3d> tris = triangles(m);
  for (bool aligned : {false, true}) {
    const ObbTree tree = *ObbTree::build(m, {ObbSplit::kMean, 1, aligned});
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    int inside = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3d p{u(rng), u(rng), 0.5 * u(rng)};
      const bool want = insideReference(tris, p);
      ASSERT_EQ(containsPoint(tree, p), want) << "point " << i;
      inside += want;
      const PointDistance d = closestPoint(tree, p);
      ASSERT_NEAR(d.distance, distanceReference(tris, p), 1e-12) << "point " << i;
      ASSERT_NEAR(length(d.closest - p), d.distance, 1e-12);
      ASSERT_NEAR(distance(d.closest, tris[d.triangle]).distance, 0, 1e-12);
    }
    EXPECT_GT(inside, 300);
    EXPECT_LT(inside, 2000);
  }
  const ObbTree empty = *ObbTree::build(TriangleMesh{});
  EXPECT_FALSE(containsPoint(empty, {0, 0, 0}));
  EXPECT_TRUE(std::isinf(closestPoint(empty, {0, 0, 0}).distance));
}

TEST(Penetration, EqualsTheDeepestVertexByBruteForce) {
  const TriangleMesh a = *torus(1, 0.35f, 20, 10);
  const TriangleMesh b = *sphere(0.7f, 14, 9);
  const ObbTree ta = *ObbTree::build(a), tb = *ObbTree::build(b);
  std::mt19937 rng(9);
  int deep = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Pose pa = randomPose(rng, 0.2), pb = randomPose(rng, 1.6);
    const std::vector<Triangle3d> wa = triangles(a, pa), wb = triangles(b, pb);
    double want = 0;
    for (const Triangle3d& t : wa)
      for (const Vec3d& v : t.v)
        if (insideReference(wb, v)) want = std::max(want, distanceReference(wb, v));
    for (const Triangle3d& t : wb)
      for (const Vec3d& v : t.v)
        if (insideReference(wa, v)) want = std::max(want, distanceReference(wa, v));
    const Penetration got = penetration(ta, pa, tb, pb);
    ASSERT_NEAR(got.depth, want, 1e-9) << "trial " << trial;
    if (got.depth > 0) {
      ++deep;
      EXPECT_NEAR(length(got.point - got.surface), got.depth, 1e-9);
      // The surface point is on the other mesh.
      const std::vector<Triangle3d>& other = got.a_inside_b ? wb : wa;
      EXPECT_NEAR(distanceReference(other, got.surface), 0, 1e-9);
    }
  }
  EXPECT_GT(deep, 10);
}

// Two spheres whose centres are d apart overlap by r_a + r_b − d; the estimate finds it to
// the tessellation (vertices lie on the spheres, faces up to the sagitta inside).
TEST(Penetration, TwoSpheresGiveTheirOverlap) {
  const float ra = 1.0f, rb = 0.6f;
  const TriangleMesh a = *sphere(ra, 96, 64), b = *sphere(rb, 96, 64);
  const ObbTree ta = *ObbTree::build(a), tb = *ObbTree::build(b);
  for (double d : {1.5, 1.3, 1.0, 0.7}) {
    Pose pb;
    pb.translation = normalize(Vec3d{0.3, -0.5, 0.8}) * d;
    const Penetration p = penetration(ta, {}, tb, pb);
    EXPECT_NEAR(p.depth, ra + rb - d, 0.01 * (ra + rb - d) + 2e-3) << "d = " << d;
  }
  // Apart: no penetration.
  Pose far;
  far.translation = {2.0, 0, 0};
  EXPECT_EQ(penetration(ta, {}, tb, far).depth, 0);
  // b wholly inside a: the deepest vertex of b, at the far side from a's surface.
  Pose in;
  in.translation = {0.1, 0, 0};
  const Penetration nested = penetration(ta, {}, tb, in);
  EXPECT_NEAR(nested.depth, 0.5, 0.01);
  EXPECT_FALSE(nested.a_inside_b);
}

}  // namespace
}  // namespace tessera
