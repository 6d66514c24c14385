// Tests of the moving-triangle first contact and contact set (seed 002 §11;
// src/tessera/geometry/moving_triangles.cpp) against independent references.
//
// Times. g(t) = distance(U(t), V(t)) (distance.h: closest points, no separating axes) is convex
// in t — the distance from a point moving on a line to the fixed Minkowski difference — so a
// golden-section search finds where it is least (stopping early once g's Lipschitz bound
// |w_V − w_U| proves it positive). When it reaches 0 the first contact is the false → true
// transition of the stationary testIntersection(TriangleT, TriangleT) on [0, t*], the last one
// the true → false transition on [t*, t_max], both by bisection. For two degenerate triangles,
// which the stationary test does not take, the predicate is g ≤ 1e−12 instead. A 32-step
// stepping of the stationary test cross-checks the interval on every case.
//
// Contact sets. At t_first the contact set C = U ∩ V is convex and each of its vertices is a
// vertex of one triangle on the other or where an edge of one meets an edge or the face of the
// other. The reference collects exactly those candidates with distance.h (vertices within δ of
// the other triangle, closest pairs of edge–edge and edge–triangle pairs at distance ≤ δ), so
// C = hull(candidates). Checked: every returned point lies on both moved triangles (returned ⊂
// C) and every candidate lies within 1e−8 of the returned point / segment / polygon (C ⊂
// returned), i.e. the two sets agree up to a small Hausdorff distance — which also pins the
// kind (a polygon's candidates are not within 1e−8 of a segment).
//
// Constructed families put the triangles in a known contact at a known time t0 (vertex on face,
// crossing edges, edge on face, face on face, collinear edges, each separated by a plane before
// t0 so t0 is the first contact), including t0 = 0 (touching at the start).
#include "tessera/geometry/moving_triangles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "tessera/geometry/distance.h"
#include "tessera/geometry/separating_axis.h"

namespace tessera {
namespace {

Triangle3d tri(Vec3d a, Vec3d b, Vec3d c) {
  return {{a, b, c}};
}

template <typename T>
TriangleT<T> moved(const TriangleT<T>& t, const Vec3<T>& w, T time) {
  return {{t.v[0] + w * time, t.v[1] + w * time, t.v[2] + w * time}};
}

// Distance from x to the returned contact set (point, segment, or fan of the polygon).
template <typename T>
T distanceToContact(const Vec3<T>& x, const TriangleContact<T>& c) {
  if (c.count == 1) return distance(x, c.points[0]);
  if (c.count == 2)
    return distance(x, TriangleT<T>{{c.points[0], c.points[1], c.points[1]}}).distance;
  T best = std::numeric_limits<T>::infinity();
  for (int i = 1; i + 1 < c.count; ++i)
    best = std::min(
        best, distance(x, TriangleT<T>{{c.points[0], c.points[i], c.points[i + 1]}}).distance);
  return best;
}

// The reference candidates for the vertices of u ∩ v (see the file comment).
std::vector<Vec3d> contactCandidates(const Triangle3d& u, const Triangle3d& v, double delta) {
  std::vector<Vec3d> out;
  for (int i = 0; i < 3; ++i) {
    if (distance(u.v[i], v).distance <= delta) out.push_back(u.v[i]);
    if (distance(v.v[i], u).distance <= delta) out.push_back(v.v[i]);
  }
  for (int i = 0; i < 3; ++i) {
    const Segmentd e{u.v[i], u.v[(i + 1) % 3]}, f{v.v[i], v.v[(i + 1) % 3]};
    for (const DistanceResult<double>& r : {distance(e, v), distance(f, u)})
      if (r.distance <= delta) out.push_back((r.closest[0] + r.closest[1]) * 0.5);
    for (int j = 0; j < 3; ++j) {
      const DistanceResult<double> r = distance(e, Segmentd{v.v[j], v.v[(j + 1) % 3]});
      if (r.distance <= delta) out.push_back((r.closest[0] + r.closest[1]) * 0.5);
    }
  }
  return out;
}

// ---------------------------------------------------------------- hand-built cases

const Triangle3d kFloor = tri({0, 0, 0}, {4, 0, 0}, {0, 4, 0});  // z = 0, normal +z

void expectPoints(const TriangleContact<double>& c, std::vector<Vec3d> want, double tol = 1e-12) {
  ASSERT_EQ(c.count, int(want.size()));
  for (const Vec3d& w : want) {
    double best = 1e300;
    for (int i = 0; i < c.count; ++i) best = std::min(best, distance(w, c.points[i]));
    EXPECT_LE(best, tol) << "missing (" << w.x << ", " << w.y << ", " << w.z << ")";
  }
}

TEST(MovingTriangles, VertexHitsFaceAtOnePoint) {
  // U's lowest vertex (1, 1, 2) falls at 1 per unit time onto the floor: contact at t = 2.
  const Triangle3d u = tri({1, 1, 2}, {1, 1, 5}, {3, 1, 5});
  const auto c = findFirstContact(u, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 2.0);
  EXPECT_EQ(c->side, ContactSide::kLeft);  // V below U along the axis of TFirst, (0, 0, 16)
  EXPECT_EQ(c->axis, (Vec3d{0, 0, -1}));   // from U towards V
  // Along the axis at t = 2: U projects to 0, −3, −3 (two at the minimum: M21, the tied pair
  // ordered {1, 2} so that index {1, 2, 0} is even), the floor to 0, 0, 0 (M3). U's maximum end,
  // vertex 0, meets the floor's minimum end, its face.
  EXPECT_EQ(c->config_u.map, ProjectionMap::kM21);
  EXPECT_EQ(c->config_u.index[0], 1);
  EXPECT_EQ(c->config_u.index[1], 2);
  EXPECT_EQ(c->config_u.index[2], 0);
  EXPECT_EQ(c->config_u.min, -3.0);
  EXPECT_EQ(c->config_u.max, 0.0);
  EXPECT_EQ(c->config_v.map, ProjectionMap::kM3);
  EXPECT_EQ(c->kind, ContactKind::kPoint);
  expectPoints(*c, {{1, 1, 0}}, 0);
  const MovingContact<double> m = testFirstContact(u, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 5.0);
  EXPECT_TRUE(m.intersects);
  EXPECT_EQ(m.t_first, 2.0);
  EXPECT_EQ(m.t_last, c->t_last);
  // Same relative motion split between both: same time, the point moves with the floor.
  const auto d = findFirstContact(u, Vec3d{0, 0, -0.5}, kFloor, Vec3d{0, 0, 0.5}, 5.0);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->t_first, 2.0);
  expectPoints(*d, {{1, 1, 1}}, 0);
}

TEST(MovingTriangles, EdgeCrossesEdgeAtOnePoint) {
  // U's edge along x at z = 1 (its apex above) falls onto V's edge along y at z = 0 (V's apex
  // below): the edges cross at the origin at t = 1.
  const Triangle3d u = tri({-1, 0, 1}, {1, 0, 1}, {0, 1, 3});
  const Triangle3d v = tri({0, -1, 0}, {0, 1, 0}, {0.5, 0, -2});
  const auto c = findFirstContact(u, Vec3d{0, 0, -1}, v, Vec3d{0, 0, 0}, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  EXPECT_EQ(c->kind, ContactKind::kPoint);
  // The axis is e_0 × f_0 ∥ z, oriented U → V: −z. U's edge 0–1 is its maximum end (M12, index
  // {2, 0, 1}, an even permutation), V's edge 0–1 its minimum end (M21).
  EXPECT_EQ(c->axis, (Vec3d{0, 0, -1}));
  EXPECT_EQ(c->config_u.map, ProjectionMap::kM12);
  EXPECT_EQ(c->config_u.index[0], 2);
  EXPECT_EQ(c->config_u.index[1], 0);
  EXPECT_EQ(c->config_u.index[2], 1);
  EXPECT_EQ(c->config_v.map, ProjectionMap::kM21);
  expectPoints(*c, {{0, 0, 0}});
}

TEST(MovingTriangles, EdgeLandsOnFaceAlongASegment) {
  // U's edge y = 1, z = 1, x ∈ [1, 4] falls at 2 per unit time; the floor's hypotenuse
  // x + y ≤ 4 cuts it at x = 3: the contact is (1, 1, 0)–(3, 1, 0) at t = 0.5.
  const Triangle3d u = tri({1, 1, 1}, {4, 1, 1}, {2, 1, 4});
  const auto c = findFirstContact(u, Vec3d{0, 0, -2}, kFloor, Vec3d{0, 0, 0}, 1.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 0.5);
  EXPECT_EQ(c->kind, ContactKind::kSegment);
  EXPECT_EQ(c->config_u.map, ProjectionMap::kM12);  // the edge at U's maximum along −z
  EXPECT_EQ(c->config_v.map, ProjectionMap::kM3);
  expectPoints(*c, {{1, 1, 0}, {3, 1, 0}});
}

TEST(MovingTriangles, FaceLandsOnFaceInAHexagon) {
  // Star of David: "down" falls onto "up" (z = 0); their overlap is the hexagon below, and no
  // vertex of either lies inside the other.
  const Triangle3d up = tri({0, 0, 0}, {6, 0, 0}, {3, 6, 0});
  const Triangle3d down = tri({3, -2, 1}, {6, 4, 1}, {0, 4, 1});
  const auto c = findFirstContact(down, Vec3d{0, 0, -1}, up, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  EXPECT_EQ(c->kind, ContactKind::kPolygon);
  EXPECT_EQ(c->config_u.map, ProjectionMap::kM3);
  EXPECT_EQ(c->config_v.map, ProjectionMap::kM3);
  expectPoints(*c, {{2, 0, 0}, {4, 0, 0}, {5, 2, 0}, {4, 4, 0}, {2, 4, 0}, {1, 2, 0}});
  // In order, counter-clockwise about the axis (U → V is −z).
  for (int i = 0; i < c->count; ++i) {
    const Vec3d& a = c->points[i];
    const Vec3d& b = c->points[(i + 1) % c->count];
    const Vec3d& d = c->points[(i + 2) % c->count];
    EXPECT_GT(dot(cross(b - a, d - b), c->axis), 0) << i;
  }
}

TEST(MovingTriangles, ParallelEdgesSlideIntoASegment) {
  // Coplanar (z = 0): U's top edge y = −1, x ∈ [1, 6] moves by (0.5, 1) per unit time onto the
  // floor's edge y = 0, x ∈ [0, 4]: at t = 1 the edges overlap on x ∈ [1.5, 4]. All 9 edge
  // crosses are ∥ z here; the in-plane normal n × f finds the contact.
  const Triangle3d u = tri({1, -1, 0}, {3, -3, 0}, {6, -1, 0});
  auto c = findFirstContact(u, Vec3d{0.5, 1, 0}, kFloor, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  EXPECT_EQ(c->kind, ContactKind::kSegment);
  expectPoints(*c, {{1.5, 0, 0}, {4, 0, 0}});
  // Tilted: U's apex leaves the plane; the parallel edges still meet along the same segment.
  const Triangle3d tilted = tri({1, -1, 0}, {3, -3, 2}, {6, -1, 0});
  c = findFirstContact(tilted, Vec3d{0.5, 1, 0}, kFloor, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  EXPECT_EQ(c->kind, ContactKind::kSegment);
  expectPoints(*c, {{1.5, 0, 0}, {4, 0, 0}});
  // Sliding along the line only (no approach): they are apart forever.
  EXPECT_FALSE(findFirstContact(u, Vec3d{1, 0, 0}, kFloor, Vec3d{0, 0, 0}, 10.0).has_value());
}

TEST(MovingTriangles, NoContactWithinTMax) {
  const Triangle3d u = tri({1, 1, 2}, {1, 1, 5}, {3, 1, 5});
  // Too late: the contact at t = 2 is after t_max.
  EXPECT_FALSE(findFirstContact(u, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 1.9).has_value());
  EXPECT_FALSE(testFirstContact(u, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 1.9).intersects);
  EXPECT_TRUE(testFirstContact(u, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 2.0).intersects);
  // Moving apart; passing above in a parallel plane (speed 0 along the separating normal).
  EXPECT_FALSE(findFirstContact(u, Vec3d{0, 0, 1}, kFloor, Vec3d{0, 0, 0}, 100.0).has_value());
  EXPECT_FALSE(findFirstContact(u, Vec3d{1, 2, 0}, kFloor, Vec3d{0, 0, 0}, 100.0).has_value());
  // Missing sideways: falls past the floor's hypotenuse.
  const Triangle3d beside = tri({3, 3, 2}, {3, 3, 5}, {5, 3, 5});
  EXPECT_FALSE(
      findFirstContact(beside, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 100.0).has_value());
}

TEST(MovingTriangles, AlreadyIntersectingAtZero) {
  // Piercing: the intersection segment at t = 0 (findIntersection), whatever the motion.
  const Triangle3d pierce = tri({1, 0.5, -1}, {1, 0.5, 1}, {1, 4.5, -1});
  auto c = findFirstContact(pierce, Vec3d{3, 0, 1}, kFloor, Vec3d{0, 0, 0}, 1.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 0.0);
  EXPECT_EQ(c->side, ContactSide::kOverlapping);
  EXPECT_EQ(c->axis, (Vec3d{0, 0, 0}));
  EXPECT_EQ(c->kind, ContactKind::kSegment);
  expectPoints(*c, {{1, 0.5, 0}, {1, 2.5, 0}});
  // Until it leaves: x = 1 + 3t passes the floor's far corner region at x + 0.5 = 4 → t = 5/6.
  EXPECT_NEAR(c->t_last, 2.5 / 3, 1e-12);
  // Coplanar overlap: the hexagon at t = 0.
  const Triangle3d up = tri({0, 0, 0}, {6, 0, 0}, {3, 6, 0});
  const Triangle3d down = tri({3, -2, 0}, {6, 4, 0}, {0, 4, 0});
  c = findFirstContact(up, Vec3d{0, 0, 1}, down, Vec3d{0, 0, 0}, 1.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 0.0);
  EXPECT_EQ(c->t_last, 0.0);  // leaving the plane at once
  EXPECT_EQ(c->kind, ContactKind::kPolygon);
  expectPoints(*c, {{2, 0, 0}, {4, 0, 0}, {5, 2, 0}, {4, 4, 0}, {2, 4, 0}, {1, 2, 0}});
  // Only touching (overlap 0 along the normal): the contact axis is ±z, both faces M3.
  EXPECT_EQ(std::abs(c->axis.z), 1.0);
  EXPECT_EQ(c->config_u.map, ProjectionMap::kM3);
  EXPECT_GT(dot(cross(c->points[1] - c->points[0], c->points[2] - c->points[0]), c->axis), 0);
  // Touching at t = 0 and moving apart: a contact at the single instant 0.
  c = findFirstContact(tri({1, 1, 0}, {1, 1, 3}, {3, 1, 3}), Vec3d{0, 0, 1}, kFloor, Vec3d{0, 0, 0},
                       1.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 0.0);
  EXPECT_EQ(c->t_last, 0.0);
  EXPECT_EQ(c->kind, ContactKind::kPoint);
  expectPoints(*c, {{1, 1, 0}}, 0);
}

TEST(MovingTriangles, DegenerateInputsAreAnswered) {
  const Triangle3d u = tri({1, 1, 2}, {1, 1, 5}, {3, 1, 5});
  const Triangle3d pierce = tri({1, 0.5, -1}, {1, 0.5, 1}, {1, 4.5, -1});
  // Zero relative velocity: apart stays apart; intersecting is a contact from 0 forever.
  EXPECT_FALSE(findFirstContact(u, Vec3d{0, 0, 0}, kFloor, Vec3d{0, 0, 0}, 10.0).has_value());
  EXPECT_FALSE(findFirstContact(u, Vec3d{1, 2, 3}, kFloor, Vec3d{1, 2, 3}, 10.0).has_value());
  auto c = findFirstContact(pierce, Vec3d{1, 2, 3}, kFloor, Vec3d{1, 2, 3}, 10.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 0.0);
  EXPECT_TRUE(std::isinf(c->t_last));
  // t_max = 0 is the stationary test.
  EXPECT_FALSE(findFirstContact(u, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 0.0).has_value());
  EXPECT_TRUE(findFirstContact(pierce, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 0.0).has_value());

  // A segment (repeated vertex) and three collinear vertices land flat on the floor: their
  // M3 "face" is a segment, clipped to the floor.
  for (const Triangle3d& s :
       {tri({1, 1, 1}, {3, 1, 1}, {1, 1, 1}), tri({1, 1, 1}, {2, 1, 1}, {3, 1, 1})}) {
    c = findFirstContact(s, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 2.0);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->t_first, 1.0);
    EXPECT_EQ(c->kind, ContactKind::kSegment);
    expectPoints(*c, {{1, 1, 0}, {3, 1, 0}});
  }
  // A point triangle falls on the floor; the floor moves up onto a point.
  const Triangle3d dot3 = tri({1, 1, 1}, {1, 1, 1}, {1, 1, 1});
  c = findFirstContact(dot3, Vec3d{0, 0, -1}, kFloor, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  expectPoints(*c, {{1, 1, 0}}, 0);
  c = findFirstContact(kFloor, Vec3d{0, 0, 0.5}, dot3, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 2.0);
  expectPoints(*c, {{1, 1, 1}}, 0);

  // Both degenerate. Crossing segments meet at one point.
  const Triangle3d sx = tri({-1, 0, 1}, {1, 0, 1}, {-1, 0, 1});
  const Triangle3d sy = tri({0, -1, 0}, {0, 1, 0}, {0, 1, 0});
  c = findFirstContact(sx, Vec3d{0, 0, -1}, sy, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  expectPoints(*c, {{0, 0, 0}});
  EXPECT_FALSE(findFirstContact(sx, Vec3d{0, 2, -1}, sy, Vec3d{0, 0, 0}, 2.0).has_value());
  // Parallel segments close sideways into an overlap; one offset in z passes by (only the
  // extra perpendicular axes of the common direction see that).
  const Triangle3d p1 = tri({0, 1, 0}, {2, 1, 0}, {0, 1, 0});
  const Triangle3d p2 = tri({1, 0, 0}, {3, 0, 0}, {3, 0, 0});
  c = findFirstContact(p1, Vec3d{0, -1, 0}, p2, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  EXPECT_EQ(c->kind, ContactKind::kSegment);
  expectPoints(*c, {{1, 0, 0}, {2, 0, 0}});
  EXPECT_FALSE(findFirstContact(tri({0, 1, 1}, {2, 1, 1}, {0, 1, 1}), Vec3d{0, -1, 0}, p2,
                                Vec3d{0, 0, 0}, 2.0)
                   .has_value());
  // Collinear segments head-on; overlapping collinear segments at t = 0.
  c = findFirstContact(tri({-3, 0, 0}, {-1, 0, 0}, {-3, 0, 0}), Vec3d{1, 0, 0}, p2, Vec3d{0, 0, 0},
                       5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 2.0);
  expectPoints(*c, {{1, 0, 0}});
  c = findFirstContact(tri({0, 0, 0}, {2, 0, 0}, {0, 0, 0}), Vec3d{0, 1, 0}, p2, Vec3d{0, 0, 0},
                       5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 0.0);
  EXPECT_EQ(c->kind, ContactKind::kSegment);
  expectPoints(*c, {{1, 0, 0}, {2, 0, 0}});
  // Two points: meet head-on, or pass by.
  const Triangle3d o = tri({0, 0, 0}, {0, 0, 0}, {0, 0, 0});
  const Triangle3d x = tri({1, 0, 0}, {1, 0, 0}, {1, 0, 0});
  c = findFirstContact(o, Vec3d{1, 0, 0}, x, Vec3d{0, 0, 0}, 2.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->t_first, 1.0);
  expectPoints(*c, {{1, 0, 0}}, 0);
  EXPECT_FALSE(findFirstContact(o, Vec3d{1, 0.1, 0}, x, Vec3d{0, 0, 0}, 2.0).has_value());

  // Float instantiation.
  const Triangle3 uf{{{1, 1, 2}, {1, 1, 5}, {3, 1, 5}}};
  const Triangle3 floorf{{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}}};
  const auto cf = findFirstContact(uf, Vec3f{0, 0, -1}, floorf, Vec3f{0, 0, 0}, 5.0f);
  ASSERT_TRUE(cf.has_value());
  EXPECT_EQ(cf->t_first, 2.0f);
  EXPECT_EQ(cf->points[0], (Vec3f{1, 1, 0}));
  EXPECT_FALSE(testFirstContact(uf, Vec3f{0, 0, -1}, floorf, Vec3f{0, 0, 0}, 1.5f).intersects);
}

// The seed's GetConfiguration table, transcribed branch by branch.
ProjectionConfig<double> seedConfiguration(double d0, double d1, double d2) {
  using M = ProjectionMap;
  ProjectionConfig<double> c;
  auto set = [&](M m, int i0, int i1, int i2, double lo, double hi) {
    c.map = m, c.index[0] = i0, c.index[1] = i1, c.index[2] = i2, c.min = lo, c.max = hi;
  };
  if (d0 <= d1) {
    if (d1 <= d2)
      set(d0 != d1 ? (d1 != d2 ? M::kM11 : M::kM12) : (d1 != d2 ? M::kM21 : M::kM3), 0, 1, 2, d0,
          d2);
    else if (d0 <= d2)
      d0 != d2 ? set(M::kM11, 0, 2, 1, d0, d1) : set(M::kM21, 2, 0, 1, d0, d1);
    else
      set(d0 != d1 ? M::kM11 : M::kM12, 2, 0, 1, d2, d1);
  } else if (d2 <= d1) {
    d2 != d1 ? set(M::kM11, 2, 1, 0, d2, d0) : set(M::kM21, 1, 2, 0, d2, d0);
  } else if (d2 <= d0) {
    set(d2 != d0 ? M::kM11 : M::kM12, 1, 2, 0, d1, d0);
  } else {
    set(M::kM11, 1, 0, 2, d1, d2);
  }
  return c;
}

TEST(MovingTriangles, ProjectionConfigMatchesTheSeedTable) {
  // Every ordering with ties of three projections onto the x axis.
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int d = 0; d < 3; ++d) {
        const Triangle3d t = tri({double(a), 7, 1}, {double(b), -2, 3}, {double(d), 5, -4});
        const ProjectionConfig<double> got = projectionConfig(Vec3d{1, 0, 0}, t);
        const ProjectionConfig<double> want = seedConfiguration(a, b, d);
        EXPECT_EQ(got.map, want.map) << a << b << d;
        if (want.map != ProjectionMap::kM3) {
          for (int i = 0; i < 3; ++i) EXPECT_EQ(got.index[i], want.index[i]) << a << b << d;
        }
        EXPECT_EQ(got.min, want.min);
        EXPECT_EQ(got.max, want.max);
      }
  // The tolerance merges near-ties; a middle value within it of both ends goes to the nearer.
  const Triangle3d t = tri({0, 0, 0}, {1e-9, 0, 0}, {1, 0, 0});
  EXPECT_EQ(projectionConfig(Vec3d{1, 0, 0}, t).map, ProjectionMap::kM11);
  EXPECT_EQ(projectionConfig(Vec3d{1, 0, 0}, t, 1e-8).map, ProjectionMap::kM21);
  EXPECT_EQ(projectionConfig(Vec3d{1, 0, 0}, t, 2.0).map, ProjectionMap::kM3);
  EXPECT_EQ(projectionConfig(Vec3d{1, 0, 0}, tri({0, 0, 0}, {0.7, 0, 0}, {1, 0, 0}), 0.5).map,
            ProjectionMap::kM12);
}

// ---------------------------------------------------------------- randomized

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(g); }
  Vec3d point(double r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
  Vec3d unit() {
    std::normal_distribution<double> n;
    Vec3d v{n(g), n(g), n(g)};
    while (lengthSquared(v) < 1e-12) v = {n(g), n(g), n(g)};
    return normalize(v);
  }
  // A vector with x·n ≥ margin (reflected into the half-space, then pushed off its plane).
  Vec3d above(const Vec3d& n, double r, double margin) {
    Vec3d x = point(r);
    if (dot(x, n) < 0) x = x - n * (2 * dot(x, n));
    return x + n * margin;
  }
  Triangle3d triangle(const Vec3d& c, double r) {
    return {{c + point(r), c + point(r), c + point(r)}};
  }
  // Not too thin: height over longest edge ≥ 0.1.
  Triangle3d fatTriangle(const Vec3d& c, double r) {
    for (;;) {
      const Triangle3d t = triangle(c, r);
      double l = 0;
      for (int i = 0; i < 3; ++i) l = std::max(l, lengthSquared(t.v[(i + 1) % 3] - t.v[i]));
      if (length(t.normalTimesTwiceArea()) >= 0.1 * l) return t;
    }
  }
  Vec3d barycentric(const Triangle3d& t, double margin) {
    double a, b;
    do a = uniform(margin, 1), b = uniform(margin, 1);
    while (a + b > 1 - margin);
    return t.at(a, b);
  }
};

enum Family {
  kGeneral,
  kVertexFace,
  kEdgeEdge,
  kEdgeFace,
  kFaceFace,
  kCollinearEdges,
  kOneDegenerate,
  kBothDegenerate,
  kFamilies
};
const char* const kFamilyName[kFamilies] = {"general",        "vertex-face",    "edge-edge",
                                            "edge-face",      "face-face",      "collinear edges",
                                            "one degenerate", "both degenerate"};

struct Case {
  Triangle3d u, v;
  Vec3d wu, wv;
  double tmax = 1;
  double t0 = -1;  // constructed contact time (−1: unknown)
  // Collinear-edge family: the expected overlap segment.
  bool hasSegment = false;
  Vec3d s0, s1;
};

// Moves a configuration given at its contact time t0 back to t = 0.
void backFrom(Case& k, const Triangle3d& u1, const Triangle3d& v1) {
  k.u = moved(u1, k.wu, -k.t0);
  k.v = moved(v1, k.wv, -k.t0);
}

// U approaches V with relative velocity w_rel (w_rel·m ≤ −margin for the separating normal m
// pointing from V to U).
// t0 = 0 (touching at the start) only where the contact lasts beyond t0: a contact for one
// instant at t = 0 may be missed by rounding (the stationary test at t = 0 decides it).
void approach(Rng& rng, Case& k, const Vec3d& m, bool mayStartTouching = true) {
  k.tmax = rng.uniform(0.5, 2);
  k.t0 = mayStartTouching && rng.integer(0, 19) == 0 ? 0.0 : rng.uniform(0.05, 0.95) * k.tmax;
  k.wv = rng.point(1);
  k.wu = k.wv - rng.above(m, 1.5, 0.1);
}

Case makeCase(Rng& rng, Family f) {
  Case k;
  switch (f) {
    case kGeneral: {
      k.u = rng.triangle({0, 0, 0}, 1);
      k.v = rng.triangle(rng.point(1.2), 1);
      k.wu = rng.point(2);
      k.wv = rng.point(2);
      k.tmax = rng.uniform(0.5, 2);
      break;
    }
    case kVertexFace: {
      const Triangle3d v1 = rng.fatTriangle(rng.point(0.5), 1);
      const Vec3d n = normalize(v1.normalTimesTwiceArea());
      const Vec3d p = rng.barycentric(v1, 0.05);
      const Triangle3d u1 = tri(p, p + rng.above(n, 1, 0.05), p + rng.above(n, 1, 0.05));
      approach(rng, k, n);
      backFrom(k, u1, v1);
      break;
    }
    case kEdgeEdge: {
      const Vec3d p = rng.point(0.5);
      Vec3d e = rng.unit(), g = rng.unit();
      while (length(cross(e, g)) < 0.1) g = rng.unit();
      const Vec3d n = normalize(cross(e, g));
      const Triangle3d u1 =
          tri(p - e * rng.uniform(0.1, 1), p + e * rng.uniform(0.1, 1), p + rng.above(n, 1, 0.05));
      const Triangle3d v1 =
          tri(p - g * rng.uniform(0.1, 1), p + g * rng.uniform(0.1, 1), p - rng.above(n, 1, 0.05));
      approach(rng, k, n);
      backFrom(k, u1, v1);
      break;
    }
    case kEdgeFace: {
      const Triangle3d v1 = rng.fatTriangle(rng.point(0.5), 1);
      const Vec3d n = normalize(v1.normalTimesTwiceArea());
      const Vec3d p0 = rng.barycentric(v1, 0.05);
      Vec3d d = rng.unit();
      d = normalize(d - n * dot(d, n));
      const Vec3d p1 = p0 + d * rng.uniform(0.2, 1.5);
      const Triangle3d u1 = tri(p0, p1, p0 + rng.above(n, 1, 0.05));
      approach(rng, k, n);
      backFrom(k, u1, v1);
      break;
    }
    case kFaceFace: {
      const Triangle3d v1 = rng.fatTriangle(rng.point(0.5), 1);
      const Vec3d n = normalize(v1.normalTimesTwiceArea());
      const Vec3d q = rng.barycentric(v1, 0.05);
      auto inPlane = [&] {
        const Vec3d x = rng.point(1);
        return x - n * dot(x, n);
      };
      const Vec3d a = inPlane(), b = inPlane();
      const Triangle3d u1 = tri(q + a, q + b, q - a - b);  // q is its centroid
      approach(rng, k, n, false);
      backFrom(k, u1, v1);
      break;
    }
    case kCollinearEdges: {
      const Triangle3d v1 = rng.fatTriangle(rng.point(0.5), 1);
      const int j = rng.integer(0, 2);
      const Vec3d q0 = v1.v[j], f = v1.v[(j + 1) % 3] - q0, c = v1.v[(j + 2) % 3];
      const Vec3d fh = normalize(f), n = normalize(v1.normalTimesTwiceArea());
      const Vec3d h = normalize((c - q0) - fh * dot(c - q0, fh));  // into V, in its plane
      const double phi = rng.integer(0, 2) == 0 ? 0.0 : rng.uniform(-1.2, 1.2);
      const Vec3d dir = -h * std::cos(phi) + n * std::sin(phi);
      const double s0 = rng.uniform(-0.5, 0.6), s1 = std::max(s0, 0.0) + rng.uniform(0.2, 1.0);
      const Triangle3d u1 = tri(q0 + f * s0, q0 + f * s1,
                                q0 + f * rng.uniform(-0.5, 1.5) + dir * rng.uniform(0.2, 1));
      approach(rng, k, normalize(dir - h), false);
      backFrom(k, u1, v1);
      k.hasSegment = true;
      k.s0 = q0 + f * std::max(s0, 0.0);
      k.s1 = q0 + f * std::min(s1, 1.0);
      break;
    }
    case kOneDegenerate:
    case kBothDegenerate: {
      auto degenerate = [&](const Vec3d& c) {
        Triangle3d t = rng.triangle(c, 1);
        switch (rng.integer(0, 3)) {
          case 0:  // segment
            t.v[2] = t.v[0];
            break;
          case 1: {  // segment, the repeated vertex anywhere
            const int i = rng.integer(0, 2);
            t.v[i] = t.v[(i + rng.integer(1, 2)) % 3];
            break;
          }
          case 2:  // nearly collinear (not exactly: a sliver)
            t.v[2] = lerp(t.v[0], t.v[1], rng.uniform(0, 1));
            break;
          default:  // point
            t.v[1] = t.v[2] = t.v[0];
            break;
        }
        return t;
      };
      const bool both = f == kBothDegenerate;
      if (rng.integer(0, 1)) {  // random motion
        k.u = degenerate({0, 0, 0});
        k.v = both ? degenerate(rng.point(0.8)) : rng.triangle(rng.point(0.8), 1);
        k.wu = rng.point(2);
        k.wv = rng.point(2);
        k.tmax = rng.uniform(0.5, 2);
      } else if (!both) {  // a point, or a segment from a point of V's face upwards, lands on V
        const Triangle3d v1 = rng.fatTriangle(rng.point(0.5), 1);
        const Vec3d n = normalize(v1.normalTimesTwiceArea());
        const Vec3d p = rng.barycentric(v1, 0.05);
        const bool point = rng.integer(0, 2) == 0;
        const Vec3d q = point ? p : p + rng.above(n, 1, 0.05);
        approach(rng, k, n, !point);  // a point passes through V at once
        backFrom(k, tri(p, q, rng.integer(0, 1) ? p : q), v1);
      } else {  // two segments (or a segment and a point) crossing at p at t0: one instant
        const Vec3d p = rng.point(0.5);
        auto through = [&] {
          if (rng.integer(0, 3) == 0) return tri(p, p, p);
          const Vec3d e = rng.unit();
          const Vec3d a = p - e * rng.uniform(0.1, 1), b = p + e * rng.uniform(0.1, 1);
          return tri(a, b, a);
        };
        const Triangle3d u1 = through(), v1 = through();
        approach(rng, k, rng.unit(), false);
        backFrom(k, u1, v1);
      }
      if (both) {  // exactly degenerate only
        if (!k.u.isDegenerate()) k.u.v[2] = k.u.v[1];
        if (!k.v.isDegenerate()) k.v.v[2] = k.v.v[1];
      }
      if (rng.integer(0, 1)) std::swap(k.u, k.v), std::swap(k.wu, k.wv);
      break;
    }
    default:
      break;
  }
  return k;
}

// The reference interval (see the file comment).
struct Reference {
  enum Kind { kApart, kContact, kBand } kind = kBand;
  double first = 0, last = 0;
  bool lastIsTMax = false;
};

double gapAt(const Case& k, double t) {
  return distance(moved(k.u, k.wu, t), moved(k.v, k.wv, t)).distance;
}

Reference referenceTimes(const Case& k, bool stationaryOk) {
  constexpr double kFar = 1e-9, kNear = 1e-12;
  auto meets = [&](double t) {
    return stationaryOk ? testIntersection(moved(k.u, k.wu, t), moved(k.v, k.wv, t))
                        : gapAt(k, t) <= kNear;
  };
  Reference r;
  const double lip = length(k.wv - k.wu);
  // Golden section for the least gap; exits at a zero or once the gap is provably > kFar.
  const double phi = (std::sqrt(5.0) - 1) / 2;
  double a = 0, b = k.tmax, c = b - phi * (b - a), d = a + phi * (b - a);
  double gc = gapAt(k, c), gd = gapAt(k, d), best = 0, gBest = gapAt(k, 0);
  const double gEnd = gapAt(k, k.tmax);
  if (gEnd < gBest) best = k.tmax, gBest = gEnd;
  for (int it = 0; it < 200 && gBest > 0; ++it) {
    if (gc < gBest) best = c, gBest = gc;
    if (gd < gBest) best = d, gBest = gd;
    if (gBest == 0 || b - a < 1e-12 * k.tmax) break;
    if (std::min(gc, gd) - lip * (b - a) > kFar) break;
    if (gc < gd) {
      b = d, d = c, gd = gc;
      c = b - phi * (b - a), gc = gapAt(k, c);
    } else {
      a = c, c = d, gc = gd;
      d = a + phi * (b - a), gd = gapAt(k, d);
    }
  }
  // A contact the stationary test misses by rounding (e.g. parallel faces meeting for an
  // instant): bisect on the gap instead.
  if (stationaryOk && !testIntersection(moved(k.u, k.wu, best), moved(k.v, k.wv, best)) &&
      gBest <= kNear)
    return referenceTimes(k, false);
  if (!meets(best)) {
    r.kind = gBest > kFar ? Reference::kApart : Reference::kBand;
    return r;
  }
  r.kind = Reference::kContact;
  // The time next to `hi` where meets() changes between lo and hi (meets(lo) != meets(hi)), to
  // 1e−12·t_max. The stationary test is bisected; the gap predicate is a level set of a convex
  // function, piecewise linear near a contact, so the Illinois variant of regula falsi
  // (alternating with bisection, which bounds the steps) finds it in a few steps.
  auto transition = [&](double lo, double hi) {
    if (stationaryOk) {
      const bool atHi = meets(hi);
      for (int i = 0; i < 42; ++i) {
        const double mid = (lo + hi) / 2;
        (meets(mid) == atHi ? hi : lo) = mid;
      }
      return hi;
    }
    double flo = gapAt(k, lo) - kNear, fhi = gapAt(k, hi) - kNear;
    for (int i = 0, side = 0; i < 200 && std::abs(hi - lo) > 1e-12 * k.tmax; ++i) {
      double m = (lo * fhi - hi * flo) / (fhi - flo);  // every other step bisects
      if (i % 2 || !(m > std::min(lo, hi) && m < std::max(lo, hi))) m = (lo + hi) / 2;
      const double fm = gapAt(k, m) - kNear;
      if ((fm <= 0) == (fhi <= 0)) {
        hi = m, fhi = fm;
        if (side == -1) flo /= 2;
        side = -1;
      } else {
        lo = m, flo = fm;
        if (side == 1) fhi /= 2;
        side = 1;
      }
    }
    return hi;
  };
  r.first = meets(0) ? 0.0 : transition(0, best);
  if (meets(k.tmax))
    r.last = k.tmax, r.lastIsTMax = true;
  else
    r.last = transition(k.tmax, best);
  return r;
}

struct FamilyStats {
  int cases = 0, contacts = 0, atZero = 0, band = 0, illTimed = 0;
  int kinds[3] = {0, 0, 0};
};

constexpr double kTimeTol = 1e-9;  // absolute; times are O(1)
constexpr double kOnTol = 1e-9;    // returned points on both moved triangles
constexpr double kSetTol = 1e-8;   // reference candidates within this of the returned set

void checkCase(const Case& k, Family fam, int index, FamilyStats& st, int& failures) {
  auto fail = [&](const char* what, double got, double want) {
    if (++failures <= 20)
      ADD_FAILURE() << kFamilyName[fam] << " case " << index << ": " << what << " got " << got
                    << " want " << want;
  };
  ++st.cases;
  const MovingContact<double> m = testFirstContact(k.u, k.wu, k.v, k.wv, k.tmax);
  const std::optional<TriangleContact<double>> c = findFirstContact(k.u, k.wu, k.v, k.wv, k.tmax);
  if (m.intersects != c.has_value()) return fail("test vs find", m.intersects, c.has_value());
  if (c && (c->t_first != m.t_first || c->t_last != m.t_last))
    return fail("test vs find time", m.t_first, c->t_first);
  const bool stationaryOk = !(k.u.isDegenerate() && k.v.isDegenerate());
  const Reference ref = referenceTimes(k, stationaryOk);

  // Coarse stepping: every sampled contact lies in [t_first, t_last].
  for (int s = 0; s <= 32; ++s) {
    const double t = k.tmax * s / 32;
    if (stationaryOk && testIntersection(moved(k.u, k.wu, t), moved(k.v, k.wv, t))) {
      if (!c) return fail("stepping found a contact at", t, -1);
      if (c->t_first > t + kTimeTol || c->t_last < t - kTimeTol)
        return fail("stepped contact outside [t_first, t_last] at", t, c->t_first);
    }
  }
  if (k.t0 >= 0) {  // constructed: first contact at t0
    if (!c) return fail("constructed contact missed, t0", -1, k.t0);
    if (std::abs(c->t_first - k.t0) > kTimeTol) return fail("t_first vs t0", c->t_first, k.t0);
  }
  if (ref.kind == Reference::kBand) {
    ++st.band;
  } else if (ref.kind == Reference::kApart) {
    if (c) return fail("contact where the reference is apart, t_first", c->t_first, -1);
  } else {
    if (!c) return fail("no contact, reference first", -1, ref.first);
    const bool firstOk = std::abs(c->t_first - ref.first) <= kTimeTol;
    const bool lastOk = ref.lastIsTMax ? c->t_last >= k.tmax - kTimeTol
                                       : std::abs(c->t_last - ref.last) <= kTimeTol;
    if (!firstOk || !lastOk) {
      // Ill-conditioned (grazing) times: accepted only if both times are touching instants.
      const double t = firstOk ? std::min(c->t_last, k.tmax) : c->t_first;
      const double tr = firstOk ? ref.last : ref.first;
      if (gapAt(k, t) > 1e-10 || gapAt(k, tr) > 1e-10)
        return fail(firstOk ? "t_last" : "t_first", t, tr);
      ++st.illTimed;
    }
  }
  if (!c) return;
  ++st.contacts;
  st.atZero += c->t_first == 0;
  ++st.kinds[int(c->kind)];
  // Contact set against the geometry at t_first.
  const Triangle3d um = moved(k.u, k.wu, c->t_first), vm = moved(k.v, k.wv, c->t_first);
  for (int i = 0; i < c->count; ++i) {
    const double du = distance(c->points[i], um).distance, dv = distance(c->points[i], vm).distance;
    if (du > kOnTol || dv > kOnTol) return fail("contact point off a triangle by", du + dv, 0);
  }
  for (const Vec3d& p : contactCandidates(um, vm, 1e-10)) {
    const double d = distanceToContact(p, *c);
    if (d > kSetTol) return fail("reference candidate away from the contact set by", d, 0);
  }
  if (k.hasSegment && c->t_first > 0) {
    const Vec3d s0 = k.s0 + k.wv * (c->t_first - k.t0), s1 = k.s1 + k.wv * (c->t_first - k.t0);
    if (c->kind != ContactKind::kSegment) return fail("collinear edges: kind", int(c->kind), 1);
    const double e = std::min(std::max(distance(c->points[0], s0), distance(c->points[1], s1)),
                              std::max(distance(c->points[0], s1), distance(c->points[1], s0)));
    if (e > 1e-9) return fail("collinear edges: overlap segment off by", e, 0);
  }
}

TEST(MovingTriangles, FirstContactMatchesStationaryReferenceOnRandomCases) {
  Rng rng(20260227);
  constexpr int kCounts[kFamilies] = {56000, 10000, 10000, 8000, 3000, 3000, 8000, 4000};
  FamilyStats stats[kFamilies];
  int failures = 0, total = 0;
  for (int f = 0; f < kFamilies; ++f) {
    for (int i = 0; i < kCounts[f]; ++i, ++total)
      checkCase(makeCase(rng, Family(f)), Family(f), i, stats[f], failures);
    const FamilyStats& s = stats[f];
    std::printf(
        "[ %-15s ] %6d cases, %6d contacts (%5d at t = 0; %5d points, %5d segments, %5d "
        "polygons), %d band, %d ill-timed\n",
        kFamilyName[f], s.cases, s.contacts, s.atZero, s.kinds[0], s.kinds[1], s.kinds[2], s.band,
        s.illTimed);
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GE(total, 100000);
  // Every family makes contacts of the kinds it is built for.
  EXPECT_GT(stats[kGeneral].contacts, 10000);
  EXPECT_GT(stats[kGeneral].atZero, 1000);
  EXPECT_EQ(stats[kVertexFace].contacts, kCounts[kVertexFace]);
  EXPECT_GT(stats[kEdgeEdge].kinds[int(ContactKind::kPoint)], kCounts[kEdgeEdge] * 9 / 10);
  EXPECT_GT(stats[kEdgeFace].kinds[int(ContactKind::kSegment)], kCounts[kEdgeFace] * 9 / 10);
  EXPECT_GT(stats[kFaceFace].kinds[int(ContactKind::kPolygon)], kCounts[kFaceFace] * 9 / 10);
  EXPECT_GT(stats[kCollinearEdges].kinds[int(ContactKind::kSegment)],
            kCounts[kCollinearEdges] * 9 / 10);
  EXPECT_GT(stats[kOneDegenerate].contacts, 1000);
  EXPECT_GT(stats[kBothDegenerate].contacts, 100);
  int band = 0, ill = 0;
  for (const FamilyStats& s : stats) band += s.band, ill += s.illTimed;
  EXPECT_LE(band + ill, total / 1000);
}

TEST(MovingTriangles, FloatAgreesWithDoubleOnRandomCases) {
  Rng rng(777);
  int compared = 0, failures = 0, differ = 0;
  for (int i = 0; i < 20000; ++i) {
    const Family f = Family(i % kFamilies);
    const Case k = makeCase(rng, f);
    auto tf = [](const Triangle3d& t) {
      return Triangle3{{vecCast<float>(t.v[0]), vecCast<float>(t.v[1]), vecCast<float>(t.v[2])}};
    };
    const Triangle3 u = tf(k.u), v = tf(k.v);
    const Vec3f wu = vecCast<float>(k.wu), wv = vecCast<float>(k.wv);
    const float tmax = float(k.tmax);
    const auto cf = findFirstContact(u, wu, v, wv, tmax);
    // The double answer for the float-rounded input.
    auto td = [](const Triangle3& t) {
      return Triangle3d{
          {vecCast<double>(t.v[0]), vecCast<double>(t.v[1]), vecCast<double>(t.v[2])}};
    };
    const Triangle3d ud = td(u), vd = td(v);
    const Vec3d wud = vecCast<double>(wu), wvd = vecCast<double>(wv);
    const auto cd = findFirstContact(ud, wud, vd, wvd, double(tmax));
    // Whether they meet at all may differ only where the contact hangs on exact coincidence
    // (collinear edges, crossing segments), which rounding to float removes.
    if (cf.has_value() != cd.has_value() && f != kCollinearEdges && f != kBothDegenerate) ++differ;
    if (!cf || !cd) continue;
    ++compared;
    const Triangle3d um = moved(ud, wud, double(cf->t_first)),
                     vm = moved(vd, wvd, double(cf->t_first));
    const double dt = std::abs(double(cf->t_first) - cd->t_first);
    double off = 0;
    for (int j = 0; j < cf->count; ++j) {
      const Vec3d p = vecCast<double>(cf->points[j]);
      off = std::max({off, distance(p, um).distance, distance(p, vm).distance});
    }
    // Times within 1e−4 unless the contact is grazing (the float point still touches both).
    // The float tolerance is ~32·ε·(R + D/sinθ): allow 4096·ε·R.
    double r = 1;
    for (const Triangle3d* t : {&ud, &vd, &um, &vm})
      for (const Vec3d& x : t->v) r = std::max({r, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
    const double offTol = 4096 * std::numeric_limits<float>::epsilon() * r;
    if ((dt > 1e-4 && distance(um, vm).distance > offTol) || off > offTol) {
      if (++failures <= 20)
        ADD_FAILURE() << kFamilyName[f] << " case " << i << ": dt " << dt << ", off " << off;
    }
  }
  std::printf("[ float ] %d contacts compared, %d found by one precision only\n", compared, differ);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(compared, 8000);
  EXPECT_LE(differ, 20);
}

}  // namespace
}  // namespace tessera
