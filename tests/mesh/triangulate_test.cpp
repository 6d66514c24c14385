// Tests for polygon triangulation — seed 000 "Polygonal Meshes": triangles kept, convex faces
// fanned, non-convex and collinear polygons ear-clipped with every triangle inside, attributes
// carried over; random simple polygons in random planes checked against their area and a
// point-in-polygon test.
#include "tessera/mesh/triangulate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tessera/mesh/normals.h"
#include "tessera/mesh/topology.h"

namespace tessera {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<uint32_t> corners(const std::vector<Vec3f>& p) {
  std::vector<uint32_t> face(p.size());
  for (uint32_t i = 0; i < face.size(); ++i) face[i] = i;
  std::vector<uint32_t> out(3 * (p.size() - 2));
  size_t t = triangulatePolygon(p, face, out);
  EXPECT_EQ(t, p.size() - 2);
  return out;
}

// Signed area of triangle (a, b, c) in the z = 0 plane.
double area2(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  return 0.5 * (double(b.x - a.x) * (c.y - a.y) - double(b.y - a.y) * (c.x - a.x));
}

double polygonArea(const std::vector<Vec2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// Crossing test: is q strictly inside the polygon?
bool inside(const std::vector<Vec2d>& p, Vec2d q) {
  bool in = false;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    if ((p[i].y > q.y) != (p[j].y > q.y) &&
        q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x)
      in = !in;
  return in;
}

TEST(Triangulate, TriangleAndConvexFacesAreFanned) {
  EXPECT_EQ(corners({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(corners({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}),
            (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  std::vector<Vec3f> pentagon;
  for (int i = 0; i < 5; ++i)
    pentagon.push_back({float(std::cos(2 * kPi * i / 5)), float(std::sin(2 * kPi * i / 5)), 0});
  EXPECT_EQ(corners(pentagon), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

//        3              an arrowhead, counter-clockwise: 0 (0,0) 1 (1,0.5) 2 (2,0) 3 (1,2).
//       / \             1 is a reflex corner, so both triangles must use the diagonal 1-3;
//      /   \            a fan from 0 would give (0 1 2), which lies outside the polygon.
//     /  1  \ .
//    / /   \ \ .
//   0         2
TEST(Triangulate, DartIsSplitAtItsReflexCorner) {
  std::vector<Vec3f> p = {{0, 0, 0}, {1, 0.5f, 0}, {2, 0, 0}, {1, 2, 0}};
  std::vector<uint32_t> t = corners(p);
  for (size_t k = 0; k < t.size(); k += 3) EXPECT_GT(area2(p[t[k]], p[t[k + 1]], p[t[k + 2]]), 0);
  // Both triangles use the diagonal 1-3.
  for (size_t k = 0; k < t.size(); k += 3) {
    std::vector<uint32_t> tri(t.begin() + k, t.begin() + k + 3);
    EXPECT_NE(std::find(tri.begin(), tri.end(), 1u), tri.end());
    EXPECT_NE(std::find(tri.begin(), tri.end(), 3u), tri.end());
  }
}

//   6---5---4        the square with a corner in the middle of every side: a fan from 0
//   |       |        would give the zero-area triangle (0 1 2). Ear clipping gives six
//   7       3        triangles of positive area that cover it (area 4).
//   |       |
//   0---1---2
TEST(Triangulate, CollinearCornersGiveNoZeroAreaTriangle) {
  std::vector<Vec3f> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0},
                          {2, 2, 0}, {1, 2, 0}, {0, 2, 0}, {0, 1, 0}};
  std::vector<uint32_t> t = corners(p);
  double total = 0;
  for (size_t k = 0; k < t.size(); k += 3) {
    double a = area2(p[t[k]], p[t[k + 1]], p[t[k + 2]]);
    EXPECT_GT(a, 0) << "triangle " << k / 3;
    total += a;
  }
  EXPECT_DOUBLE_EQ(total, 4);
}

// A comb: four teeth, three reflex notches.
//
//   9     7     5     3
//   | \   | \   | \   | \ .
//   |  \  |  \  |  \  |  \ .
//   |   \ 8   \ 6   \ 4   2
//   0---------------------1
TEST(Triangulate, CombStaysInsideItsOutline) {
  std::vector<Vec3f> p = {{0, 0, 0}, {8, 0, 0}};
  for (int k = 3; k >= 0; --k) {
    p.push_back({float(2 * k + 2), 1, 0});
    p.push_back({float(2 * k), 3, 0});
  }
  std::vector<Vec2d> poly;
  for (const Vec3f& q : p) poly.push_back({q.x, q.y});
  std::vector<uint32_t> t = corners(p);
  double total = 0;
  for (size_t k = 0; k < t.size(); k += 3) {
    const Vec3f &a = p[t[k]], &b = p[t[k + 1]], &c = p[t[k + 2]];
    EXPECT_GT(area2(a, b, c), 0);
    total += area2(a, b, c);
    Vec3f centroid = (a + b + c) / 3.0f;
    EXPECT_TRUE(inside(poly, {centroid.x, centroid.y}));
  }
  EXPECT_NEAR(total, polygonArea(poly), 1e-9);
}

TEST(Triangulate, SelfIntersectingPolygonStillGivesNMinusTwoTriangles) {
  // A figure-eight quad and a pentagram: no simple ears everywhere, but the face completes.
  corners({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}});
  std::vector<Vec3f> star;
  for (int i = 0; i < 5; ++i) {
    double a = 2 * kPi * (2 * i % 5) / 5;
    star.push_back({float(std::cos(a)), float(std::sin(a)), 0});
  }
  corners(star);
  // All points on one line: zero Newell normal, fanned.
  corners({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
}

// Random star-shaped (hence simple) polygons, rotated into random planes: n − 2 triangles, all
// oriented like the polygon, covering exactly its area, each centroid inside it.
TEST(Triangulate, RandomSimplePolygonsInRandomPlanes) {
  std::mt19937 rng(31337);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 4 + int(rng() % 20);
    // Angles increase with gaps below π, so the origin sees every corner: star-shaped.
    std::vector<Vec2d> poly(n);
    for (int i = 0; i < n; ++i) {
      double a = 2 * kPi * (i + 0.8 * unit(rng)) / n, r = 0.2 + unit(rng);
      poly[i] = {r * std::cos(a), r * std::sin(a)};
    }
    // Orthonormal frame (e1, e2, normal) from a random rotation.
    Vec3d axis = normalize(Vec3d{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5});
    Vec3d helper = std::fabs(axis.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    Vec3d e1 = normalize(cross(helper, axis)), e2 = cross(axis, e1);
    Vec3d origin{unit(rng) * 10, unit(rng) * 10, unit(rng) * 10};
    std::vector<Vec3f> p(n);
    for (int i = 0; i < n; ++i) p[i] = vecCast<float>(origin + e1 * poly[i].x + e2 * poly[i].y);
    std::vector<uint32_t> t = corners(p);
    // Back into the polygon's plane.
    auto flat = [&](uint32_t i) {
      Vec3d q = vecCast<double>(p[i]) - origin;
      return Vec2d{dot(q, e1), dot(q, e2)};
    };
    double total = 0;
    for (size_t k = 0; k < t.size(); k += 3) {
      Vec2d a = flat(t[k]), b = flat(t[k + 1]), c = flat(t[k + 2]);
      double area = 0.5 * cross(b - a, c - a);
      EXPECT_GT(area, -1e-9) << "trial " << trial;
      total += area;
      Vec2d centroid = (a + b + c) / 3.0;
      if (area > 1e-6) {
        EXPECT_TRUE(inside(poly, centroid)) << "trial " << trial;
      }
    }
    EXPECT_NEAR(total, polygonArea(poly), 1e-4) << "trial " << trial;
  }
}

// Segment intersection on integer points, touching included.
bool segmentsMeet(Vec2d a, Vec2d b, Vec2d c, Vec2d d) {
  auto o = [](Vec2d p, Vec2d q, Vec2d r) {
    double v = cross(q - p, r - p);
    return (v > 0) - (v < 0);
  };
  auto on = [](Vec2d p, Vec2d q, Vec2d r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  int o1 = o(a, b, c), o2 = o(a, b, d), o3 = o(c, d, a), o4 = o(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) ||
         (o4 == 0 && on(c, d, b));
}

bool isSimple(const std::vector<Vec2d>& p) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      Vec2d a = p[i], b = p[(i + 1) % n], c = p[j], d = p[(j + 1) % n];
      if (j == i + 1 || (i == 0 && j == n - 1)) {  // neighbours share one corner only
        Vec2d shared = j == i + 1 ? b : a, x = j == i + 1 ? a : b, y = j == i + 1 ? d : c;
        if (cross(x - shared, y - shared) == 0 && dot(x - shared, y - shared) > 0) return false;
        continue;
      }
      if (segmentsMeet(a, b, c, d)) return false;
    }
  return true;
}

// Random simple polygons on a small integer grid — so collinear corners are common — made by
// untangling random point orders with 2-opt moves. Arithmetic on them is exact, so the checks
// are strict: no forced ear, every triangle of non-zero area and oriented like the polygon,
// areas summing exactly to the polygon's, every centroid inside.
TEST(Triangulate, RandomGridPolygonsWithCollinearCorners) {
  std::mt19937 rng(8086);
  int tested = 0;
  for (int trial = 0; trial < 3000 && tested < 300; ++trial) {
    const int n = 4 + int(rng() % 12);
    std::vector<Vec2d> poly;
    while (int(poly.size()) < n) {
      Vec2d q{double(rng() % 7), double(rng() % 7)};
      if (std::find(poly.begin(), poly.end(), q) == poly.end()) poly.push_back(q);
    }
    for (int round = 0; round < 200; ++round) {  // 2-opt: reverse between crossing edges
      bool changed = false;
      for (int i = 0; i < n && !changed; ++i)
        for (int j = i + 2; j < n && !changed; ++j) {
          if (i == 0 && j == n - 1) continue;
          Vec2d a = poly[i], b = poly[i + 1], c = poly[j], d = poly[(j + 1) % n];
          if (segmentsMeet(a, b, c, d)) {
            std::reverse(poly.begin() + i + 1, poly.begin() + j + 1);
            changed = true;
          }
        }
      if (!changed) break;
    }
    if (!isSimple(poly) || polygonArea(poly) == 0) continue;
    ++tested;
    std::vector<Vec3f> p;
    for (Vec2d q : poly) p.push_back({float(q.x), float(q.y), 0});
    std::vector<uint32_t> face(n);
    for (int i = 0; i < n; ++i) face[i] = uint32_t(i);
    std::vector<uint32_t> t(3 * (n - 2));
    TriangulateStats stats;
    ASSERT_EQ(triangulatePolygon(p, face, t, &stats), size_t(n - 2));
    EXPECT_EQ(stats.forced_ears, 0u) << "trial " << trial;
    const double sign = polygonArea(poly) > 0 ? 1 : -1;
    double total = 0;
    for (size_t k = 0; k < t.size(); k += 3) {
      double a = area2(p[t[k]], p[t[k + 1]], p[t[k + 2]]);
      EXPECT_GT(a * sign, 0) << "trial " << trial << " triangle " << k / 3;
      total += a;
      Vec2d centroid = (poly[t[k]] + poly[t[k + 1]] + poly[t[k + 2]]) / 3.0;
      EXPECT_TRUE(inside(poly, centroid)) << "trial " << trial;
    }
    EXPECT_EQ(total, polygonArea(poly)) << "trial " << trial;
  }
  EXPECT_GE(tested, 200);
}

TEST(Triangulate, MeshAttributesAreCarriedOver) {
  //   3-------2
  //   |       |   quad (0 1 2 3) and triangle (1 4 2); per-corner uvs and face colours
  //   |       | 4
  //   0-------1
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0.5f, 0}};
  m.normals.assign(5, {0, 0, 1});
  m.addFace({0, 1, 2, 3});
  m.addFace({1, 4, 2});
  m.addFace({0, 1});  // invalid: dropped
  m.face_colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  m.corner_uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {5, 0}, {6, 0}, {7, 0}, {8, 0}, {9, 0}};
  TriangulateStats s;
  std::vector<uint32_t> from;
  TriangleMesh t = triangulate(m, &s, &from);
  EXPECT_EQ(s.faces_dropped, 1u);
  ASSERT_EQ(t.triangleCount(), 3u);
  EXPECT_EQ(t.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
  EXPECT_EQ(from, (std::vector<uint32_t>{0, 0, 1}));
  EXPECT_EQ(t.face_colors, (std::vector<Vec4f>{{1, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}}));
  EXPECT_EQ(
      t.corner_uvs,
      (std::vector<Vec2f>{{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}, {5, 0}, {6, 0}, {7, 0}}));
  EXPECT_EQ(t.normals, m.normals);
  EXPECT_EQ(t.positions, m.positions);
}

TEST(Triangulate, KeepsTopologyAndTriangleCount) {
  // A prism over the L-shaped hexagon: the L (0..5) at z = 0 facing down, the L (6..11) at
  // z = 1 facing up, six quad sides.
  const Vec3f l[6] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  PolygonMesh m;
  for (const Vec3f& q : l) m.positions.push_back(q);
  for (const Vec3f& q : l) m.positions.push_back(q + Vec3f{0, 0, 1});
  m.addFace({5, 4, 3, 2, 1, 0});    // bottom, facing down
  m.addFace({6, 7, 8, 9, 10, 11});  // top, facing up
  for (uint32_t i = 0; i < 6; ++i) {
    uint32_t j = (i + 1) % 6;
    m.addFace({i, j, j + 6, i + 6});
  }
  TopologyReport before = analyzeTopology(m);
  TriangleMesh t = triangulate(m);
  EXPECT_EQ(t.triangleCount(), before.triangles);
  TopologyReport after = analyzeTopology(toPolygonMesh(t));
  EXPECT_TRUE(after.closed);
  EXPECT_TRUE(after.oriented);
  EXPECT_EQ(after.euler, before.euler);
  EXPECT_EQ(after.genus, 0);
  // Every triangle faces the same way as its polygon.
  std::vector<uint32_t> from;
  t = triangulate(m, nullptr, &from);
  std::vector<Vec3f> fn = faceNormals(m);
  for (size_t k = 0; k < t.triangleCount(); ++k) {
    const uint32_t tri[3] = {t.indices[3 * k], t.indices[3 * k + 1], t.indices[3 * k + 2]};
    Vec3d n = newellVector(t.positions, tri);
    EXPECT_GT(dot(vecCast<float>(n), fn[from[k]]), 0) << "triangle " << k;
  }
}

}  // namespace
}  // namespace tessera
