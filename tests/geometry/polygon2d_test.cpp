// Tests for 2D polygons — seed 004 slides 10–12: the crossing test's vertex cases (slide 10's
// red and blue rays, horizontal edges, boundary points) by hand, the winding numbers of slide
// 11's star, the winding number against an angle-sum reference on random self-intersecting
// polygons, and tessellation against a brute-force area (all pairwise crossings, then the
// exact slab integral of the inside length) and point containment on a few hundred random
// polygons under both rules, with holes.
#include "tessera/geometry/polygon2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

namespace tessera {
namespace {

using Contours = std::vector<Contour2d>;

Contour2d square(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};  // counter-clockwise for x0 < x1, y0 < y1
}

Contour2d reversed(Contour2d c) {
  std::reverse(c.begin(), c.end());
  return c;
}

// {5/2} star of circumradius r, counter-clockwise: vertex k at 90° + 144°·k.
Contour2d pentagram(double r) {
  Contour2d c;
  for (int k = 0; k < 5; ++k) {
    const double a = std::numbers::pi / 2 + k * 4 * std::numbers::pi / 5;
    c.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return c;
}

TEST(Polygon2d, SignedAreaAndOrientation) {
  const Contour2d sq = square(0, 0, 2, 3);
  EXPECT_EQ(signedArea(sq), 6.0);
  EXPECT_EQ(signedArea(reversed(sq)), -6.0);
  EXPECT_EQ(orientation(sq), Orientation::kCounterClockwise);
  EXPECT_EQ(orientation(reversed(sq)), Orientation::kClockwise);
  EXPECT_EQ(orientation(Contour2d{{0, 0}, {1, 1}, {2, 2}}), Orientation::kDegenerate);
  EXPECT_EQ(orientation(Contour2d{{0, 0}, {1, 1}}), Orientation::kDegenerate);
  const Contours with_hole = {square(0, 0, 4, 4), reversed(square(1, 1, 2, 2))};
  EXPECT_EQ(signedArea(with_hole), 15.0);
  // A bow tie's two lobes have opposite orientation: zero signed area.
  EXPECT_EQ(signedArea(Contour2d{{0, 0}, {2, 2}, {2, 0}, {0, 2}}), 0.0);
}

// Slide 10, red case: the ray passes through a vertex where the boundary goes on across it.
//
//        (0,1)
//        /   \            p = (-0.5, 0): the ray meets the vertex (1,0) once → 1 crossing.
//  (-1,0)  p  (1,0)       q = (-2, 0): through both side vertices, once each → 2 crossings.
//        \   /
//        (0,-1)
TEST(Polygon2d, RayThroughAVertexWhereTheBoundaryCrossesCountsOnce) {
  const Contours diamond = {{{0, -1}, {1, 0}, {0, 1}, {-1, 0}}};
  EXPECT_EQ(crossingNumber(diamond, {-0.5, 0}), 1);
  EXPECT_EQ(windingNumber(diamond, {-0.5, 0}), 1);
  EXPECT_EQ(crossingNumber(diamond, {-2, 0}), 2);
  EXPECT_EQ(windingNumber(diamond, {-2, 0}), 0);
  EXPECT_TRUE(pointInPolygon(diamond, {-0.5, 0}, FillRule::kEvenOdd));
  EXPECT_FALSE(pointInPolygon(diamond, {-2, 0}, FillRule::kEvenOdd));
}

// Slide 10, blue case: the ray touches a vertex where the boundary turns back — counted twice
// (or not at all), never once.
//
//  (0,4)         (6,4)
//    | \         / |      The notch (3,1) is a local minimum of the top boundary. From p = (1,1)
//    |  \  p    /  |     the ray meets it on both of its edges (2) and the right side (1): 3.
//    |   \(3,1)/   |     From q = (-1,4) the ray runs along the tops (both ends turn back): 0.
//  (0,0)---------(6,0)
TEST(Polygon2d, RayTouchingAnExtremumCountsTwiceOrNotAtAll) {
  const Contours w = {{{0, 0}, {6, 0}, {6, 4}, {3, 1}, {0, 4}}};
  EXPECT_EQ(crossingNumber(w, {1, 1}), 3);
  EXPECT_TRUE(pointInPolygon(w, {1, 1}, FillRule::kEvenOdd));
  EXPECT_EQ(crossingNumber(w, {-1, 4}), 0);
  // The apex of a triangle touched from the left: both edges below the ray.
  const Contours tri = {{{0, 0}, {4, 0}, {2, 2}}};
  EXPECT_EQ(crossingNumber(tri, {-5, 2}), 0);
  // Its base vertices from the left, on the base line: (0,0) and (4,0) are turn-backs of the
  // boundary seen from the ray's line and count 0 or 2 → (-5,0) is outside, (1,0) inside.
  EXPECT_EQ(crossingNumber(tri, {-5, 0}), 2);
  EXPECT_EQ(crossingNumber(tri, {1, 0}), 1);
}

// Horizontal edges on the ray: the boundary passing across through a horizontal step counts once;
// a plateau it turns back from counts 0 or 2.
//
//  (0,2)--(2,2)                     (2,2)--(4,2)
//    |      |                      /          \      trapezoid: from (-1,2) along the top: 0
//    |    (2,1)----(4,1)         /              \    crossings; from (-1,0) along the base: 2;
//    |                |       (0,0)-----------(6,0)  from (1,0): 1 (the base is inside).
//  (0,0)-----------(4,0)
//  L shape: from (-1,1) the ray crosses the left side and the step at x = 2, once: 2 crossings;
//  (1,1) is inside, (3,1) is on the lower part's top edge and outside.
TEST(Polygon2d, HorizontalEdgesOnTheRay) {
  const Contours l_shape = {{{0, 0}, {4, 0}, {4, 1}, {2, 1}, {2, 2}, {0, 2}}};
  EXPECT_EQ(crossingNumber(l_shape, {-1, 1}), 2);
  EXPECT_TRUE(pointInPolygon(l_shape, {1, 1}, FillRule::kEvenOdd));
  EXPECT_FALSE(pointInPolygon(l_shape, {3, 1}, FillRule::kEvenOdd));
  EXPECT_TRUE(pointInPolygon(l_shape, {3, 0.5}, FillRule::kEvenOdd));
  const Contours trapezoid = {{{0, 0}, {6, 0}, {4, 2}, {2, 2}}};
  EXPECT_EQ(crossingNumber(trapezoid, {-1, 2}), 0);
  EXPECT_EQ(crossingNumber(trapezoid, {-1, 0}), 2);
  EXPECT_EQ(crossingNumber(trapezoid, {1, 0}), 1);
  EXPECT_EQ(crossingNumber(trapezoid, {3, 2}), 0);
}

// Left and bottom edges are inside, right and top edges outside, so of two polygons sharing an
// edge exactly one contains each of its points.
TEST(Polygon2d, BoundaryPointsBelongToExactlyOneOfTwoNeighbours) {
  const Contours left = {square(0, 0, 2, 2)};
  const Contours right = {square(2, 0, 4, 2)};
  const Contours above = {square(0, 2, 2, 4)};
  EXPECT_TRUE(pointInPolygon(left, {0, 1}, FillRule::kEvenOdd));
  EXPECT_TRUE(pointInPolygon(left, {1, 0}, FillRule::kEvenOdd));
  EXPECT_TRUE(pointInPolygon(left, {0, 0}, FillRule::kEvenOdd));
  EXPECT_FALSE(pointInPolygon(left, {2, 2}, FillRule::kEvenOdd));
  for (double y : {0.0, 0.5, 1.0, 1.5}) {
    EXPECT_FALSE(pointInPolygon(left, {2, y}, FillRule::kNonZero)) << y;
    EXPECT_TRUE(pointInPolygon(right, {2, y}, FillRule::kNonZero)) << y;
  }
  for (double x : {0.0, 0.5, 1.0, 1.5}) {
    EXPECT_FALSE(pointInPolygon(left, {x, 2}, FillRule::kNonZero)) << x;
    EXPECT_TRUE(pointInPolygon(above, {x, 2}, FillRule::kNonZero)) << x;
  }
}

// Slide 11: in the star, A (a tip) has winding 1, C (the centre) 2, B (outside) 0; even-odd
// leaves the centre out. Reversing the contour negates the winding numbers.
TEST(Polygon2d, WindingNumbersOfTheStar) {
  const Contours star = {pentagram(1)};
  const Vec2d a{0, 0.8}, b{1.5, 0}, c{0, 0};
  EXPECT_EQ(windingNumber(star, a), 1);
  EXPECT_EQ(windingNumber(star, c), 2);
  EXPECT_EQ(windingNumber(star, b), 0);
  EXPECT_EQ(crossingNumber(star, c) % 2, 0);
  EXPECT_TRUE(pointInPolygon(star, c, FillRule::kNonZero));
  EXPECT_FALSE(pointInPolygon(star, c, FillRule::kEvenOdd));
  EXPECT_TRUE(pointInPolygon(star, a, FillRule::kEvenOdd));
  const Contours back = {reversed(pentagram(1))};
  EXPECT_EQ(windingNumber(back, a), -1);
  EXPECT_EQ(windingNumber(back, c), -2);
  // A square traversed twice: winding 2, crossing number 2.
  Contour2d twice = square(0, 0, 1, 1);
  const Contour2d once = twice;
  twice.insert(twice.end(), once.begin(), once.end());
  EXPECT_EQ(windingNumber(Contours{twice}, {0.5, 0.5}), 2);
  EXPECT_EQ(crossingNumber(Contours{twice}, {0.5, 0.5}), 2);
}

// Random polygon of n vertices in [0, 1]², self-intersecting in general.
Contour2d randomContour(std::mt19937& rng, int n, double scale = 1) {
  std::uniform_real_distribution<double> u(0, scale);
  Contour2d c;
  for (int i = 0; i < n; ++i) c.push_back({u(rng), u(rng)});
  return c;
}

// Independent winding number: the total turning angle of p → boundary, over 2π.
int64_t angleSumWinding(const Contours& contours, Vec2d p) {
  double total = 0;
  for (const Contour2d& c : contours)
    for (size_t i = 0; i < c.size(); ++i) {
      const Vec2d a = c[i] - p, b = c[(i + 1) % c.size()] - p;
      total += std::atan2(cross(a, b), dot(a, b));
    }
  return std::llround(total / (2 * std::numbers::pi));
}

TEST(Polygon2d, WindingNumberMatchesTheAngleSumOnRandomPolygons) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  int nonzero = 0, big = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Contours poly = {randomContour(rng, 3 + trial % 12)};
    if (trial % 3 == 0) poly.push_back(randomContour(rng, 4));
    for (int k = 0; k < 50; ++k) {
      const Vec2d p{u(rng), u(rng)};
      const RayCrossings r = rayCrossings(std::span<const Contour2d>(poly), p);
      ASSERT_EQ(r.winding, angleSumWinding(poly, p)) << trial << " " << k;
      ASSERT_EQ(r.crossings % 2, std::abs(r.winding) % 2);
      nonzero += r.winding != 0;
      big += std::abs(r.winding) > 1;
    }
  }
  EXPECT_GT(nonzero, 1500);
  EXPECT_GT(big, 100);  // the random polygons do wind more than once somewhere
}

// ---- Tessellation -------------------------------------------------------------------------

// Brute-force area of the region filled under the rule: every vertex height and every pairwise
// crossing height (O(n²)) cut the plane into slabs without events, where the inside length
// L(y) is linear, so L at the slab's middle (from pointInPolygon between consecutive
// crossings) times its height is exact.
double referenceArea(const Contours& poly, FillRule rule) {
  struct E {
    Vec2d a, b;
  };
  std::vector<E> edges;
  std::vector<double> ys;
  for (const Contour2d& c : poly)
    for (size_t i = 0; i < c.size(); ++i) {
      edges.push_back({c[i], c[(i + 1) % c.size()]});
      ys.push_back(c[i].y);
    }
  for (size_t i = 0; i < edges.size(); ++i)
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Vec2d r = edges[i].b - edges[i].a, s = edges[j].b - edges[j].a;
      const double den = cross(r, s);
      if (den == 0) continue;
      const Vec2d qp = edges[j].a - edges[i].a;
      const double t = cross(qp, s) / den, v = cross(qp, r) / den;
      if (t >= 0 && t <= 1 && v >= 0 && v <= 1) ys.push_back(edges[i].a.y + t * r.y);
    }
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  double area = 0;
  for (size_t k = 0; k + 1 < ys.size(); ++k) {
    const double ym = 0.5 * (ys[k] + ys[k + 1]);
    std::vector<double> xs;
    for (const E& e : edges) {
      if ((e.a.y < ym) == (e.b.y < ym)) continue;
      xs.push_back(e.a.x + (ym - e.a.y) / (e.b.y - e.a.y) * (e.b.x - e.a.x));
    }
    std::sort(xs.begin(), xs.end());
    double length = 0;
    for (size_t i = 0; i + 1 < xs.size(); ++i)
      if (pointInPolygon(poly, {0.5 * (xs[i] + xs[i + 1]), ym}, rule)) length += xs[i + 1] - xs[i];
    area += length * (ys[k + 1] - ys[k]);
  }
  return area;
}

double triangleArea(const Triangle2d& t) {
  return 0.5 * cross(t.b - t.a, t.c - t.a);
}

bool strictlyInside(const Triangle2d& t, Vec2d p) {
  return cross(t.b - t.a, p - t.a) > 0 && cross(t.c - t.b, p - t.b) > 0 &&
         cross(t.a - t.c, p - t.c) > 0;
}

double totalArea(const std::vector<Triangle2d>& tris) {
  double a = 0;
  for (const Triangle2d& t : tris) a += triangleArea(t);
  return a;
}

// Every triangle counter-clockwise with area; the sum equals the reference; random points lie
// in exactly one triangle when inside under the rule and in none otherwise.
void checkTessellation(const Contours& poly, FillRule rule, std::mt19937& rng, Vec2d lo, Vec2d hi,
                       int points, const std::string& what) {
  const std::vector<Triangle2d> tris = tessellate(poly, rule);
  for (const Triangle2d& t : tris) ASSERT_GT(triangleArea(t), 0) << what;
  const double ref = referenceArea(poly, rule);
  const double scale = (hi.x - lo.x) * (hi.y - lo.y);
  ASSERT_NEAR(totalArea(tris), ref, 1e-9 * scale) << what;
  std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y);
  for (int k = 0; k < points; ++k) {
    const Vec2d p{ux(rng), uy(rng)};
    int count = 0;
    for (const Triangle2d& t : tris) count += strictlyInside(t, p);
    ASSERT_EQ(count, pointInPolygon(poly, p, rule) ? 1 : 0) << what << " point " << k;
  }
}

TEST(Tessellate, SquareWithHoleUnderBothRules) {
  std::mt19937 rng(1);
  const Contour2d outer = square(0, 0, 4, 4), hole = square(1, 1, 3, 3);
  // A clockwise hole: removed by both rules.
  const Contours cw = {outer, reversed(hole)};
  EXPECT_DOUBLE_EQ(totalArea(tessellate(cw, FillRule::kEvenOdd)), 12.0);
  EXPECT_DOUBLE_EQ(totalArea(tessellate(cw, FillRule::kNonZero)), 12.0);
  // The same orientation: winding 2 in the hole, filled by non-zero only.
  const Contours ccw = {outer, hole};
  EXPECT_DOUBLE_EQ(totalArea(tessellate(ccw, FillRule::kEvenOdd)), 12.0);
  EXPECT_DOUBLE_EQ(totalArea(tessellate(ccw, FillRule::kNonZero)), 16.0);
  checkTessellation(cw, FillRule::kNonZero, rng, {-1, -1}, {5, 5}, 2000, "cw hole");
  checkTessellation(ccw, FillRule::kEvenOdd, rng, {-1, -1}, {5, 5}, 2000, "ccw hole");
  // A square is one trapezoid, 2 triangles; the holed square 4 trapezoids (below, left of,
  // right of and above the hole); the ccw hole under non-zero one trapezoid again.
  EXPECT_EQ(tessellate(Contours{outer}, FillRule::kNonZero).size(), 2u);
  EXPECT_EQ(tessellate(cw, FillRule::kNonZero).size(), 8u);
  EXPECT_EQ(tessellate(ccw, FillRule::kNonZero).size(), 2u);
}

TEST(Tessellate, PentagramAreasAreTheStarAndTheStarWithoutItsCentre) {
  std::mt19937 rng(2);
  const double r = 1;
  const double inner = r * std::cos(2 * std::numbers::pi / 5) / std::cos(std::numbers::pi / 5);
  // The star's outline is the decagon of alternating radii r and inner (a simple polygon).
  Contour2d decagon;
  for (int k = 0; k < 10; ++k) {
    const double a = std::numbers::pi / 2 + k * std::numbers::pi / 5;
    const double rad = k % 2 == 0 ? r : inner;
    decagon.push_back({rad * std::cos(a), rad * std::sin(a)});
  }
  double star_area = 0;
  for (int k = 0; k < 10; ++k)
    star_area += 0.5 * cross(decagon[size_t(k)], decagon[size_t(k + 1) % 10]);
  const double pentagon_area = 2.5 * inner * inner * std::sin(2 * std::numbers::pi / 5);
  const Contours star = {pentagram(r)};
  EXPECT_NEAR(totalArea(tessellate(star, FillRule::kNonZero)), star_area, 1e-12);
  EXPECT_NEAR(totalArea(tessellate(star, FillRule::kEvenOdd)), star_area - pentagon_area, 1e-12);
  checkTessellation(star, FillRule::kNonZero, rng, {-1, -1}, {1, 1}, 3000, "star nonzero");
  checkTessellation(star, FillRule::kEvenOdd, rng, {-1, -1}, {1, 1}, 3000, "star evenodd");
}

TEST(Tessellate, BowTieGivesBothLobes) {
  const Contours bow = {{{0, 0}, {2, 2}, {2, 0}, {0, 2}}};
  for (FillRule rule : {FillRule::kEvenOdd, FillRule::kNonZero}) {
    const auto tris = tessellate(bow, rule);
    EXPECT_DOUBLE_EQ(totalArea(tris), 2.0);
    for (const Triangle2d& t : tris) {
      EXPECT_GT(triangleArea(t), 0);
      const Vec2d centroid = (t.a + t.b + t.c) / 3.0;
      EXPECT_TRUE(pointInPolygon(bow, centroid, rule));
    }
  }
}

TEST(Tessellate, DegenerateInputs) {
  EXPECT_TRUE(tessellate(Contours{}, FillRule::kNonZero).empty());
  EXPECT_TRUE(tessellate(Contours{{}}, FillRule::kNonZero).empty());
  EXPECT_TRUE(tessellate(Contours{{{0, 0}, {1, 1}, {2, 2}}}, FillRule::kNonZero).empty());
  EXPECT_TRUE(tessellate(Contours{{{0, 0}, {3, 0}, {1, 0}}}, FillRule::kEvenOdd).empty());
  // The same square twice: even-odd cancels it, non-zero keeps it once.
  const Contours twice = {square(0, 0, 1, 1), square(0, 0, 1, 1)};
  EXPECT_TRUE(tessellate(twice, FillRule::kEvenOdd).empty());
  EXPECT_DOUBLE_EQ(totalArea(tessellate(twice, FillRule::kNonZero)), 1.0);
  // Repeated vertices and a zero-width spike.
  const Contours spiky = {{{0, 0}, {0, 0}, {2, 0}, {2, 2}, {1, 2}, {1, 5}, {1, 2}, {0, 2}}};
  EXPECT_DOUBLE_EQ(totalArea(tessellate(spiky, FillRule::kNonZero)), 4.0);
}

TEST(Tessellate, RandomSelfIntersectingPolygonsWithHoles) {
  std::mt19937 rng(12111);
  for (int trial = 0; trial < 300; ++trial) {
    Contours poly = {randomContour(rng, 3 + trial % 14)};
    if (trial % 4 == 1) poly.push_back(randomContour(rng, 3 + trial % 5));
    if (trial % 4 == 2) {  // a nested pair, as an outline with a hole
      poly = {square(0, 0, 1, 1), reversed(randomContour(rng, 5))};
      for (Vec2d& p : poly[1]) p = Vec2d{0.2, 0.2} + p * 0.6;
    }
    for (FillRule rule : {FillRule::kEvenOdd, FillRule::kNonZero})
      checkTessellation(poly, rule, rng, {0, 0}, {1, 1}, 300,
                        "trial " + std::to_string(trial) +
                            (rule == FillRule::kEvenOdd ? " evenodd" : " nonzero"));
  }
}

// Integer coordinates on a small grid: shared vertices, crossings at vertices, collinear and
// overlapping edges, horizontal edges everywhere.
TEST(Tessellate, RandomGridPolygonsFullOfDegeneracies) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> g(0, 4);
  for (int trial = 0; trial < 300; ++trial) {
    Contours poly(1 + trial % 2);
    for (Contour2d& c : poly)
      for (int i = 0; i < 3 + trial % 9; ++i) c.push_back({double(g(rng)), double(g(rng))});
    for (FillRule rule : {FillRule::kEvenOdd, FillRule::kNonZero})
      checkTessellation(poly, rule, rng, {0, 0}, {4, 4}, 200,
                        "grid trial " + std::to_string(trial));
  }
}

TEST(Tessellate, LargeSimplePolygonIsNearLinear) {
  // A 20 000-gon with jittered radius: n log n work, about 2 triangles a vertex.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(0.9999, 1.0001);
  const int n = 20000;
  Contour2d c;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    const double rad = jitter(rng);
    c.push_back({rad * std::cos(a), rad * std::sin(a)});
  }
  std::vector<Triangle2d> tris;
  TessellateStats stats;
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(tessellate(Contours{c}, FillRule::kNonZero, tris, {}, &stats).isOk());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NEAR(totalArea(tris), signedArea(c), 1e-9);
  EXPECT_LT(tris.size(), size_t(3 * n));
  EXPECT_LT(stats.work, uint64_t(30 * n));  // a few edges active per slab
  EXPECT_LT(seconds, 5.0);
}

TEST(Tessellate, WorkLimitStopsWithAMessage) {
  std::mt19937 rng(4);
  const Contours poly = {randomContour(rng, 200)};  // thousands of crossings
  std::vector<Triangle2d> tris;
  TessellateOptions o;
  o.max_work = 1000;
  TessellateStats stats;
  const Status s = tessellate(poly, FillRule::kNonZero, tris, o, &stats);
  ASSERT_FALSE(s.isOk());
  EXPECT_NE(s.message().find("more than 1000 edge visits"), std::string::npos) << s.message();
  EXPECT_LE(stats.work, 1000u + 200u);
  o.max_work = 0;
  tris.clear();
  ASSERT_TRUE(tessellate(poly, FillRule::kNonZero, tris, o, &stats).isOk());
  EXPECT_GT(stats.crossings, 1000u);
}

}  // namespace
}  // namespace tessera
