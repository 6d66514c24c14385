// Tests for the P-quadtree — seed 001 §4.2 (node error, spheres, restriction across nephews and
// chart borders), §4.3 (LOD atlas layout, index map), §5.1 (selection: parallel per node = the
// recursive traversal, normal-cone culling), §5.2 (triangulation with moved edge vertices: no
// T-junction cracks). References are independent of the code under test: adjacency and nephews
// from shared sample positions, errors by rasterizing the output mesh over the full-resolution
// samples, watertightness from directed-edge counts and the Euler characteristic.
#include "tessera/lod/pquadtree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <unordered_map>

#include "tessera/core/parallel.h"

namespace tessera {
namespace {

constexpr double kPi = std::numbers::pi;

PQuadtree terrainTree(int size, uint64_t seed, double roughness = 0.55) {
  auto map = diamondSquare(size, seed, roughness);
  EXPECT_TRUE(map) << map.error();
  auto image = heightFieldImage(*map, {1.0, 0.15 * (size - 1)});
  EXPECT_TRUE(image) << image.error();
  auto tree = PQuadtree::build(std::move(*image));
  EXPECT_TRUE(tree) << tree.error();
  return std::move(*tree);
}

PQuadtree fromImage(Expected<GeometryImage> image) {
  EXPECT_TRUE(image) << image.error();
  auto tree = PQuadtree::build(std::move(*image));
  EXPECT_TRUE(tree) << tree.error();
  return std::move(*tree);
}

struct RandomView {
  LodView view;
  double fov = 0, pixel_error = 0;
  int height = 0;
};

// A random camera around a box of half-size `extent` centred at the origin: eyes from inside to
// far outside, fields of view 15°–100°, pixel errors 0.3–8, image heights 120–1440.
RandomView randomView(std::mt19937& rng, double extent, bool cone_cull) {
  std::uniform_real_distribution<double> u01(0, 1);
  RandomView r;
  const double dist = extent * std::exp(std::log(0.05) + u01(rng) * std::log(8 / 0.05));
  const double theta = 2 * kPi * u01(rng), z = 2 * u01(rng) - 1;
  const double s = std::sqrt(1 - z * z);
  const Vec3d eye{dist * s * std::cos(theta), dist * z, dist * s * std::sin(theta)};
  r.fov = (15 + 85 * u01(rng)) * kPi / 180;
  r.pixel_error = 0.3 * std::pow(8 / 0.3, u01(rng));
  r.height = 120 + int(u01(rng) * 1320);
  auto v = makeLodView(eye, r.fov, r.height, r.pixel_error, cone_cull);
  EXPECT_TRUE(v) << v.error();
  r.view = *v;
  return r;
}

std::vector<uint8_t> select(const PQuadtree& t, const LodView& v) {
  std::vector<uint8_t> s(t.nodeCount());
  selectNodes(t, v, s);
  return s;
}

// Directed-edge bookkeeping of a triangle list.
struct EdgeReport {
  size_t degenerate = 0;          // triangles with a repeated vertex
  size_t duplicate_directed = 0;  // a directed edge used twice (non-manifold or flipped)
  std::vector<std::pair<uint32_t, uint32_t>> boundary;  // directed edges without their reverse
  size_t edges = 0;                                     // undirected
  size_t unreferenced = 0;
};
EdgeReport edgeReport(const TriangleMesh& m) {
  EdgeReport r;
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t* v = &m.indices[3 * t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) ++r.degenerate;
    for (int k = 0; k < 3; ++k) ++directed[{v[k], v[(k + 1) % 3]}];
  }
  std::set<std::pair<uint32_t, uint32_t>> undirected;
  for (const auto& [e, n] : directed) {
    if (n > 1) ++r.duplicate_directed;
    if (!directed.count({e.second, e.first})) r.boundary.push_back(e);
    undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
  }
  r.edges = undirected.size();
  std::vector<uint8_t> used(m.positions.size(), 0);
  for (uint32_t i : m.indices) used[i] = 1;
  r.unreferenced = size_t(std::count(used.begin(), used.end(), 0));
  return r;
}

// ---- Layout ----

TEST(PQuadtree, AtlasLayoutIsLevelMajorWithParentIndexMap) {
  const PQuadtree t = terrainTree(513, 3);
  EXPECT_EQ(t.nodeCount(), 87381u);  // (4^9 − 1) / 3, the seed's 513² size
  EXPECT_EQ(t.levelCount(), 9);
  EXPECT_EQ(t.root(0), 0u);  // level 0 at the origin
  EXPECT_EQ(t.parents()[0], kNoNode);
  for (int l = 0; l < 9; ++l) EXPECT_EQ(t.levelBegin(l), uint32_t(((1u << (2 * l)) - 1) / 3));
  for (uint32_t n = 0; n < t.nodeCount(); ++n) {
    const NodeCoord c = t.coords()[n];
    ASSERT_EQ(t.node(0, c.level, c.i, c.j), n);
    ASSERT_EQ(t.isLeaf(n), c.level == 8);
    if (c.level > 0) {
      const NodeCoord p = t.coords()[t.parents()[n]];
      ASSERT_EQ(p.level + 1, c.level);
      ASSERT_EQ(p.i, c.i / 2);
      ASSERT_EQ(p.j, c.j / 2);
      ASSERT_LT(t.parents()[n], n);  // parents precede children
    }
    if (!t.isLeaf(n)) {
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) ASSERT_EQ(t.parents()[t.child(n, a, b)], n);
    }
  }
}

TEST(PQuadtree, NeighboursAcrossCubeSphereChartsAreSymmetricAndShareTheirSide) {
  const PQuadtree t = fromImage(makeCubeSphere(17, 1.0f));
  EXPECT_EQ(t.nodeCount(), 6u * 85);
  for (uint32_t n = 0; n < t.nodeCount(); ++n)
    for (int side = 0; side < 4; ++side) {
      int facing = -1;
      const uint32_t m = t.neighbour(n, side, &facing);
      ASSERT_NE(m, kNoNode) << "a closed atlas has no border";
      int back = -1;
      ASSERT_EQ(t.neighbour(m, facing, &back), n);
      ASSERT_EQ(back, side);
      // The side's two corners (fan ring 2k and 2k+2) are the other's, as surface points.
      const auto fa = t.fanSamples(n), fb = t.fanSamples(m);
      auto corners = [](const std::array<uint32_t, 9>& f, int k) {
        return std::set<uint32_t>{f[size_t(k == 0 ? 8 : 2 * k)], f[size_t(2 * k + 2)]};
      };
      ASSERT_EQ(corners(fa, side), corners(fb, facing));
      ASSERT_EQ(fa[size_t(2 * side + 1)], fb[size_t(2 * facing + 1)]);
    }
}

// ---- Node data against brute force ----

// Boundary sample positions of every node (its four sides), for position-based adjacency.
std::vector<std::vector<std::array<uint32_t, 3>>> boundaryKeys(const PQuadtree& t) {
  std::vector<std::vector<std::array<uint32_t, 3>>> keys(t.nodeCount());
  for (uint32_t n = 0; n < t.nodeCount(); ++n) {
    const NodeCoord c = t.coords()[n];
    const int s = (t.chartSize(c.chart) - 1) >> c.level;
    const int u0 = c.i * s, v0 = c.j * s;
    for (int k = 0; k <= s; ++k)
      for (auto [u, v] :
           {std::pair{u0 + k, v0}, {u0 + k, v0 + s}, {u0, v0 + k}, {u0 + s, v0 + k}}) {
        const Vec3f p = t.position(t.sample(c.chart, u, v));
        std::array<uint32_t, 3> key;
        std::memcpy(key.data(), &p, 12);
        keys[n].push_back(key);
      }
    std::sort(keys[n].begin(), keys[n].end());
    keys[n].erase(std::unique(keys[n].begin(), keys[n].end()), keys[n].end());
  }
  return keys;
}

// Pairs of nodes of levels (l, l') whose boundaries share ≥ 2 surface points (a side segment).
std::set<std::pair<uint32_t, uint32_t>> edgeAdjacent(
    const PQuadtree& t, const std::vector<std::vector<std::array<uint32_t, 3>>>& keys,
    const std::vector<uint32_t>& a_nodes, const std::vector<uint32_t>& b_nodes) {
  std::map<std::array<uint32_t, 3>, std::vector<uint32_t>> where;
  for (uint32_t b : b_nodes)
    for (const auto& k : keys[b]) where[k].push_back(b);
  std::set<std::pair<uint32_t, uint32_t>> out;
  for (uint32_t a : a_nodes) {
    std::map<uint32_t, int> shared;
    for (const auto& k : keys[a]) {
      auto it = where.find(k);
      if (it != where.end())
        for (uint32_t b : it->second) ++shared[b];
    }
    for (const auto& [b, count] : shared)
      if (b != a && count >= 2) out.insert({a, b});
  }
  (void)t;
  return out;
}

// The deviation of every covered sample from the node's twelve possible fan triangles
// (parameter-space point-in-triangle, then the distance to the linear interpolation).
double bruteOwnError(const PQuadtree& t, uint32_t n) {
  const NodeCoord c = t.coords()[n];
  const int s = (t.chartSize(c.chart) - 1) >> c.level, h = s / 2;
  const int u0 = c.i * s, v0 = c.j * s;
  const int ru[9] = {h, h, s, s, s, h, 0, 0, 0}, rv[9] = {h, 0, 0, h, s, s, s, h, 0};
  auto P = [&](int u, int v) {
    const Vec3f p = t.position(t.sample(c.chart, u, v));
    return Vec3d{p.x, p.y, p.z};
  };
  std::vector<std::array<int, 3>> tris;
  for (int r = 1; r <= 8; ++r) tris.push_back({0, r, r % 8 + 1});
  for (int k = 0; k < 4; ++k) tris.push_back({0, k == 0 ? 8 : 2 * k, 2 * k + 2});
  double worst = 0;
  for (const auto& tr : tris) {
    const double x0 = ru[tr[0]], y0 = rv[tr[0]], x1 = ru[tr[1]], y1 = rv[tr[1]], x2 = ru[tr[2]],
                 y2 = rv[tr[2]];
    const double det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    const Vec3d A = P(u0 + int(x0), v0 + int(y0)), B = P(u0 + int(x1), v0 + int(y1)),
                C = P(u0 + int(x2), v0 + int(y2));
    for (int b = 0; b <= s; ++b)
      for (int a = 0; a <= s; ++a) {
        const double l1 = ((a - x0) * (y2 - y0) - (x2 - x0) * (b - y0)) / det;
        const double l2 = ((x1 - x0) * (b - y0) - (a - x0) * (y1 - y0)) / det;
        if (l1 < -1e-12 || l2 < -1e-12 || l1 + l2 > 1 + 1e-12) continue;
        const Vec3d q = A * (1 - l1 - l2) + B * l1 + C * l2;
        worst = std::max(worst, length(P(u0 + a, v0 + b) - q));
      }
  }
  return worst;
}

void checkRestrictedNodeData(const PQuadtree& t) {
  const auto keys = boundaryKeys(t);
  for (int l = 0; l + 1 < t.levelCount(); ++l) {
    std::vector<uint32_t> upper, lower;
    for (uint32_t n = t.levelBegin(l); n < t.levelBegin(l + 1); ++n) upper.push_back(n);
    for (uint32_t n = t.levelBegin(l + 1); n < t.levelBegin(l + 2); ++n) lower.push_back(n);
    // Nephews by geometry: level-(l+1) nodes sharing a side segment with A, not A's children.
    std::map<uint32_t, std::vector<uint32_t>> related;
    for (auto [a, b] : edgeAdjacent(t, keys, upper, lower))
      if (t.parents()[b] != a) related[a].push_back(b);
    size_t nephew_pairs = 0;
    for (uint32_t a : upper) {
      if (t.isLeaf(a)) continue;
      // The tree's own nephew lookup finds exactly these.
      std::set<uint32_t> mine;
      for (int side = 0; side < 4; ++side)
        for (uint32_t k : t.nephews(a, side))
          if (k != kNoNode && t.parents()[k] != a) mine.insert(k);  // (self-linked charts)
      const std::set<uint32_t> brute(related[a].begin(), related[a].end());
      ASSERT_EQ(mine, brute) << "node " << a;
      nephew_pairs += brute.size();
      std::vector<uint32_t> all = related[a];
      for (int x = 0; x < 2; ++x)
        for (int y = 0; y < 2; ++y) all.push_back(t.child(a, x, y));
      double expect = bruteOwnError(t, a);
      // Nine fan samples that are not nine distinct points (a self-linked chart's root): +∞.
      {
        const NodeCoord c = t.coords()[a];
        const int h = (t.chartSize(c.chart) - 1) >> (c.level + 1);
        std::set<std::array<float, 3>> points;
        for (int y = 0; y < 3; ++y)
          for (int x = 0; x < 3; ++x) {
            const Vec3f p = t.position(t.sample(c.chart, (2 * c.i + x) * h, (2 * c.j + y) * h));
            points.insert({p.x, p.y, p.z});
          }
        if (points.size() < 9) expect = std::numeric_limits<double>::infinity();
      }
      const Vec4f sa = t.spheres()[a];
      for (uint32_t k : all) {
        ASSERT_GE(t.errors()[a], t.errors()[k]) << "node " << a << " vs " << k;
        expect = std::max(expect, double(t.errors()[k]));
        const Vec4f sk = t.spheres()[k];
        const double d =
            std::sqrt(std::pow(double(sa.x) - sk.x, 2) + std::pow(double(sa.y) - sk.y, 2) +
                      std::pow(double(sa.z) - sk.z, 2));
        ASSERT_GE(double(sa.w), d + sk.w) << "sphere of " << a << " does not hold " << k;
      }
      if (std::isfinite(expect)) {
        ASSERT_NEAR(t.errors()[a], expect, 1e-6 * (1 + expect));
      } else {
        ASSERT_TRUE(std::isinf(t.errors()[a]));
      }
    }
    if (l + 2 < t.levelCount() && l >= 1) {
      EXPECT_GT(nephew_pairs, 0u);
    }
  }
  // Leaves: own error; every sphere holds its samples.
  for (uint32_t n = 0; n < t.nodeCount(); ++n) {
    if (t.isLeaf(n)) {
      ASSERT_NEAR(t.errors()[n], bruteOwnError(t, n), 1e-6);
    }
    const NodeCoord c = t.coords()[n];
    const int s = (t.chartSize(c.chart) - 1) >> c.level;
    const Vec4f sp = t.spheres()[n];
    for (int v = c.j * s; v <= c.j * s + s; ++v)
      for (int u = c.i * s; u <= c.i * s + s; ++u) {
        const Vec3f p = t.position(t.sample(c.chart, u, v));
        ASSERT_LE(std::sqrt(std::pow(double(p.x) - sp.x, 2) + std::pow(double(p.y) - sp.y, 2) +
                            std::pow(double(p.z) - sp.z, 2)),
                  double(sp.w));
      }
  }
}

TEST(PQuadtree, NodeErrorIsOwnDeviationRestrictedByChildrenAndNephews) {
  checkRestrictedNodeData(terrainTree(65, 11, 0.7));
}

TEST(PQuadtree, RestrictionCrossesChartBordersOfACubeSphere) {
  checkRestrictedNodeData(fromImage(makeCubeSphere(17, 2.0f)));
}

TEST(PQuadtree, TorusChartLinkedToItselfRefinesItsDegenerateRoot) {
  const PQuadtree t = fromImage(makeTorus(17, 2.0f, 0.7f, 1, 1));
  EXPECT_TRUE(std::isinf(t.errors()[0]));  // the root's four corners are one point
  checkRestrictedNodeData(t);
}

TEST(PQuadtree, PlanarHeightFieldHasZeroErrorAndOneNode) {
  // y = (u + 2v) / 256 on a 65² grid (x = u − 32, z = 32 − v): a tilted plane, exact in float.
  HeightMap map;
  map.width = map.height = 65;
  for (int v = 0; v < 65; ++v)
    for (int u = 0; u < 65; ++u) map.values.push_back(float(u + 2 * v) / 256);
  const PQuadtree t = fromImage(heightFieldImage(map, {1.0, 1.0}));
  for (float e : t.errors()) ASSERT_EQ(e, 0.0f);
  std::mt19937 rng(5);
  LodTriangulator tri;
  for (int k = 0; k < 20; ++k) {
    const RandomView r = randomView(rng, 40, false);
    const auto s = select(t, r.view);
    EXPECT_EQ(std::count(s.begin(), s.end(), kNodeSelected), 1);
    EXPECT_EQ(s[0], kNodeSelected);
    TriangleMesh m;
    tri.triangulate(t, s, m);
    EXPECT_EQ(m.triangleCount(), 4u);  // all four midpoints moved onto their corners
    EXPECT_EQ(m.positions.size(), 5u);
  }
}

// ---- Triangulation: a hand-made cut ----

// 9 × 9 samples, levels 0 (one node), 1 (2 × 2), 2 (4 × 4). The cut: level-1 nodes A, B, C and
// the four level-2 children of D. B's top midpoint and C's right midpoint touch D's children and
// are active; every other midpoint is moved onto its corner (seed Fig. 9):
//
//   v=8  +-------+---+---+        C = (0, 1), D = (1, 1) split in four
//        |   C   | d | d |
//   v=6  |       *---+---+        * active midpoints (4, 6) and (6, 4)
//        |       | d | d |
//   v=4  +-------+---*---+
//        |   A   |   B   |
//   v=0  +-------+-------+
//       u=0     u=4     u=8
TEST(PQuadtree, HandMadeCutActivatesOnlyMidpointsNextToFinerNodes) {
  HeightMap map;
  map.width = map.height = 9;
  for (int i = 0; i < 81; ++i) map.values.push_back(float((i * 37) % 11) / 8);
  const PQuadtree t = fromImage(heightFieldImage(map, {1.0, 1.0}));
  ASSERT_EQ(t.nodeCount(), 21u);
  std::vector<uint8_t> s(t.nodeCount(), kNodeOff);
  const uint32_t A = t.node(0, 1, 0, 0), B = t.node(0, 1, 1, 0), C = t.node(0, 1, 0, 1),
                 D = t.node(0, 1, 1, 1);
  s[A] = s[B] = s[C] = kNodeSelected;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) s[t.child(D, a, b)] = kNodeSelected;
  std::vector<uint32_t> owner;
  const TriangleMesh m = triangulateSelection(t, s, &owner);
  // Triangles: A 4, B 5, C 5, D's children 4 each. Vertices: the 3 × 3 level-1 corners, the
  // 3 centres of A, B, C, D's 5 other corners (incl. the two active midpoints), 4 centres.
  EXPECT_EQ(m.triangleCount(), 30u);
  EXPECT_EQ(m.positions.size(), 21u);
  auto uvOf = [&](uint32_t vtx) {
    const Vec3f p = m.positions[vtx];
    return std::pair<int, int>{int(std::lround(p.x + 4)), int(std::lround(4 - p.z))};
  };
  std::set<std::pair<int, int>> used;
  for (uint32_t i : m.indices) used.insert(uvOf(i));
  EXPECT_TRUE(used.count({6, 4}));
  EXPECT_TRUE(used.count({4, 6}));
  for (auto moved : {std::pair{2, 0}, {4, 2}, {2, 4}, {0, 2}, {6, 0}, {8, 2}, {0, 6}, {2, 8}})
    EXPECT_FALSE(used.count(moved)) << moved.first << "," << moved.second;
  // A's fan is exactly (centre, ring 2, 4), (c, 4, 6), (c, 6, 8), (c, 8, 2), counter-clockwise.
  std::vector<std::array<std::pair<int, int>, 3>> a_tris;
  for (size_t k = 0; k < m.triangleCount(); ++k)
    if (owner[k] == A)
      a_tris.push_back(
          {uvOf(m.indices[3 * k]), uvOf(m.indices[3 * k + 1]), uvOf(m.indices[3 * k + 2])});
  using T = std::array<std::pair<int, int>, 3>;
  EXPECT_EQ(a_tris, (std::vector<T>{T{{{2, 2}, {4, 0}, {4, 4}}}, T{{{2, 2}, {4, 4}, {0, 4}}},
                                    T{{{2, 2}, {0, 4}, {0, 0}}}, T{{{2, 2}, {0, 0}, {4, 0}}}}));
  // A disc: only the border is boundary, V − E + F = 1.
  const EdgeReport r = edgeReport(m);
  EXPECT_EQ(r.duplicate_directed, 0u);
  EXPECT_EQ(r.boundary.size(), 10u);
  EXPECT_EQ(int64_t(m.positions.size()) - int64_t(r.edges) + int64_t(m.triangleCount()), 1);
}

// ---- Random views ----

void checkHeightFieldWatertight(const PQuadtree& t, const TriangleMesh& m, double half) {
  const EdgeReport r = edgeReport(m);
  ASSERT_EQ(r.degenerate, 0u);
  ASSERT_EQ(r.duplicate_directed, 0u);
  ASSERT_EQ(r.unreferenced, 0u);
  double length_sum = 0;
  for (auto [a, b] : r.boundary) {
    const Vec3f p = m.positions[a], q = m.positions[b];
    const bool on_border = (p.x == q.x && std::abs(p.x) == float(half)) ||
                           (p.z == q.z && std::abs(p.z) == float(half));
    ASSERT_TRUE(on_border) << "interior boundary edge (" << p.x << "," << p.z << ")-(" << q.x << ","
                           << q.z << ")";
    length_sum += std::abs(double(p.x) - q.x) + std::abs(double(p.z) - q.z);
  }
  EXPECT_DOUBLE_EQ(length_sum, 8 * half);  // the whole border, once
  EXPECT_EQ(int64_t(m.positions.size()) - int64_t(r.edges) + int64_t(m.triangleCount()), 1);
  (void)t;
}

TEST(PQuadtree, AdaptiveTerrainMeshIsWatertightFor60RandomViews) {
  const PQuadtree t = terrainTree(257, 7);
  std::mt19937 rng(12111);
  LodTriangulator tri;
  size_t min_nodes = SIZE_MAX, max_nodes = 0;
  for (int k = 0; k < 60; ++k) {
    const RandomView r = randomView(rng, 128, false);
    const auto s = select(t, r.view);
    TriangleMesh m;
    const TriangulateStats st = tri.triangulate(t, s, m);
    min_nodes = std::min(min_nodes, st.nodes);
    max_nodes = std::max(max_nodes, st.nodes);
    SCOPED_TRACE(k);
    checkHeightFieldWatertight(t, m, 128);
  }
  EXPECT_LT(min_nodes, 50u);    // the views span coarse …
  EXPECT_GT(max_nodes, 3000u);  // … to fine cuts
}

void checkClosed(const TriangleMesh& m, int euler) {
  const EdgeReport r = edgeReport(m);
  ASSERT_EQ(r.degenerate, 0u);
  ASSERT_EQ(r.duplicate_directed, 0u);
  ASSERT_EQ(r.boundary.size(), 0u);
  ASSERT_EQ(r.unreferenced, 0u);
  ASSERT_EQ(int64_t(m.positions.size()) - int64_t(r.edges) + int64_t(m.triangleCount()), euler);
}

TEST(PQuadtree, CubeSphereOfSixChartsGivesAClosedGenusZeroMeshFor60RandomViews) {
  const PQuadtree t = fromImage(makeCubeSphere(65, 10.0f));
  std::mt19937 rng(2024);
  LodTriangulator tri;
  for (int k = 0; k < 60; ++k) {
    const RandomView r = randomView(rng, 10, false);
    TriangleMesh m;
    tri.triangulate(t, select(t, r.view), m);
    SCOPED_TRACE(k);
    checkClosed(m, 2);
  }
}

TEST(PQuadtree, TorusAtlasesGiveClosedGenusOneMeshes) {
  for (auto [around, tube] : {std::pair{1, 1}, {4, 2}}) {
    const PQuadtree t = fromImage(makeTorus(33, 3.0f, 1.2f, around, tube));
    std::mt19937 rng(around * 10 + tube);
    LodTriangulator tri;
    for (int k = 0; k < 50; ++k) {
      const RandomView r = randomView(rng, 4, false);
      TriangleMesh m;
      tri.triangulate(t, select(t, r.view), m);
      SCOPED_TRACE(k);
      checkClosed(m, 0);
    }
  }
}

TEST(PQuadtree, TwoModelsInOneAtlas) {
  auto terrain = heightFieldImage(*diamondSquare(33, 4), {1.0, 5.0});
  auto sphere = makeCubeSphere(17, 6.0f);
  ASSERT_TRUE(terrain && sphere);
  const GeometryImage parts[2] = {*terrain, *sphere};
  const PQuadtree t = fromImage(mergeGeometryImages(parts));
  EXPECT_EQ(t.chartCount(), 7u);
  EXPECT_EQ(t.nodeCount(), 341u + 6 * 85);
  EXPECT_EQ(t.chartSize(0), 33);  // sorted by size
  std::mt19937 rng(99);
  for (int k = 0; k < 20; ++k) {
    const RandomView r = randomView(rng, 16, false);
    const TriangleMesh m = triangulateSelection(t, select(t, r.view));
    const EdgeReport e = edgeReport(m);
    ASSERT_EQ(e.duplicate_directed, 0u);
    // Only the terrain's border (|x| or |z| = 16 and y ≤ 5) is boundary.
    for (auto [a, b] : e.boundary) {
      const Vec3f p = m.positions[a];
      ASSERT_TRUE(std::abs(p.x) == 16 || std::abs(p.z) == 16) << p.x << " " << p.y << " " << p.z;
    }
  }
}

// Parallel per-node selection = the recursive traversal, bit for bit, and the same on 1 and 2
// threads (selection and triangulated mesh), with and without cone culling.
void checkParallelEqualsRecursive(const PQuadtree& t, double extent, uint32_t seed, int views) {
  std::mt19937 rng(seed);
  LodTriangulator tri;
  for (int k = 0; k < views; ++k) {
    const RandomView r = randomView(rng, extent, k % 2 == 0);
    std::vector<uint8_t> rec(t.nodeCount()), par1(t.nodeCount()), par2(t.nodeCount());
    selectNodesRecursive(t, r.view, rec);
    TriangleMesh m1, m2;
    {
      ThreadLimit one(1);
      selectNodes(t, r.view, par1);
      tri.triangulate(t, par1, m1);
    }
    {
      ThreadLimit two(2);
      selectNodes(t, r.view, par2);
      tri.triangulate(t, par2, m2);
    }
    ASSERT_EQ(rec, par1) << "view " << k;
    ASSERT_EQ(par1, par2) << "view " << k;
    ASSERT_EQ(m1.indices, m2.indices);
    ASSERT_EQ(m1.positions, m2.positions);
    ASSERT_EQ(m1.normals, m2.normals);
  }
}

TEST(PQuadtree, ParallelSelectionIsTheRecursiveCutOnAnyThreadCount) {
  checkParallelEqualsRecursive(terrainTree(513, 21), 256, 77, 60);
  checkParallelEqualsRecursive(fromImage(makeCubeSphere(65, 3.0f)), 3, 78, 30);
}

TEST(PQuadtree, FarAndDegenerateViewsStillGiveTheSameCut) {
  const PQuadtree t = terrainTree(129, 2);
  std::vector<uint8_t> rec(t.nodeCount()), par(t.nodeCount());
  for (double d : {0.0, 1e-3, 1.0, 1e4, 1e8, 1e12, 1e30})
    for (double p : {1e-6, 0.5, 1e6}) {
      auto v = makeLodView({d * 0.3, d * 0.5 + 10, -d}, 1.0, 720, p, true);
      ASSERT_TRUE(v);
      selectNodesRecursive(t, *v, rec);
      selectNodes(t, *v, par);
      ASSERT_EQ(rec, par) << d << " " << p;
    }
}

// Brute-force restriction: selected nodes whose boundaries share a side segment (≥ 2 surface
// points) differ by at most one level.
void checkRestrictedCut(const PQuadtree& t, double extent, uint32_t seed, int views) {
  const auto keys = boundaryKeys(t);
  std::mt19937 rng(seed);
  size_t level_pairs_seen = 0;
  for (int k = 0; k < views; ++k) {
    const RandomView r = randomView(rng, extent, false);
    const auto s = select(t, r.view);
    std::vector<uint32_t> sel;
    for (uint32_t n = 0; n < t.nodeCount(); ++n)
      if (s[n]) sel.push_back(n);
    for (auto [a, b] : edgeAdjacent(t, keys, sel, sel)) {
      const int la = t.coords()[a].level, lb = t.coords()[b].level;
      ASSERT_LE(std::abs(la - lb), 1) << "view " << k << ": nodes " << a << ", " << b;
      level_pairs_seen += la != lb;
    }
  }
  EXPECT_GT(level_pairs_seen, 0u);
}

TEST(PQuadtree, AdjacentSelectedNodesDifferByAtMostOneLevel) {
  checkRestrictedCut(terrainTree(129, 5), 64, 31, 60);
  checkRestrictedCut(fromImage(makeCubeSphere(33, 1.0f)), 1, 32, 40);
}

// The adaptive mesh against the full-resolution height field, by rasterizing every output
// triangle over the grid in xz: every sample is covered, and its vertical distance to the mesh is
// ≤ the node's allowed error κ·d (κ = P · 2 tan(fovy/2) / H, d the distance to the node's
// sphere), or ≤ the node's own error for a leaf that did not pass.
TEST(PQuadtree, MeshVerticalErrorIsWithinTheScreenSpaceBound) {
  const int n = 129;
  const PQuadtree t = terrainTree(n, 17, 0.65);
  const double mid = (n - 1) / 2.0;
  std::mt19937 rng(4242);
  size_t forced = 0, tight = 0;
  for (int k = 0; k < 50; ++k) {
    const RandomView r = randomView(rng, mid, false);
    std::vector<uint32_t> owner;
    const TriangleMesh m = triangulateSelection(t, select(t, r.view), &owner);
    const double kappa = r.pixel_error * 2 * std::tan(r.fov / 2) / r.height;
    std::vector<uint8_t> covered(size_t(n) * n, 0);
    for (size_t tr = 0; tr < m.triangleCount(); ++tr) {
      const uint32_t node = owner[tr];
      const Vec4f sp = t.spheres()[node];
      const Vec3d e = r.view.eye;
      const double d = std::max(0.0, std::sqrt(std::pow(e.x - sp.x, 2) + std::pow(e.y - sp.y, 2) +
                                               std::pow(e.z - sp.z, 2)) -
                                         sp.w);
      double bound = kappa * d;
      if (t.errors()[node] > bound) {
        ASSERT_TRUE(t.isLeaf(node)) << "an interior node above its allowed error was selected";
        bound = t.errors()[node];
        ++forced;
      }
      const Vec3f a = m.positions[m.indices[3 * tr]], b = m.positions[m.indices[3 * tr + 1]],
                  c = m.positions[m.indices[3 * tr + 2]];
      const double det =
          (double(b.x) - a.x) * (double(c.z) - a.z) - (double(c.x) - a.x) * (double(b.z) - a.z);
      ASSERT_NE(det, 0);
      double worst = 0;
      // The triangle's bounding box in (u, v) = (x + mid, mid − z).
      const int u_lo = int(std::floor(std::min({a.x, b.x, c.x}) + mid)),
                u_hi = int(std::ceil(std::max({a.x, b.x, c.x}) + mid));
      const int v_lo = int(std::floor(mid - std::max({a.z, b.z, c.z}))),
                v_hi = int(std::ceil(mid - std::min({a.z, b.z, c.z})));
      for (int v = std::max(v_lo, 0); v <= std::min(v_hi, n - 1); ++v)
        for (int u = std::max(u_lo, 0); u <= std::min(u_hi, n - 1); ++u) {
          const double x = u - mid, z = mid - v;
          const double l1 =
              ((x - a.x) * (double(c.z) - a.z) - (double(c.x) - a.x) * (z - a.z)) / det;
          const double l2 =
              ((double(b.x) - a.x) * (z - a.z) - (x - a.x) * (double(b.z) - a.z)) / det;
          if (l1 < -1e-9 || l2 < -1e-9 || l1 + l2 > 1 + 1e-9) continue;
          covered[size_t(v) * n + u] = 1;
          const double y = a.y + l1 * (double(b.y) - a.y) + l2 * (double(c.y) - a.y);
          const double h = t.position(t.sample(0, u, v)).y;
          worst = std::max(worst, std::abs(h - y));
        }
      ASSERT_LE(worst, bound + 1e-4) << "view " << k << " node " << node;
      ASSERT_LE(worst, double(t.errors()[node]) + 1e-4);
      tight += worst > 0.5 * bound && bound > 0;
    }
    ASSERT_EQ(std::count(covered.begin(), covered.end(), 0), 0) << "a sample has no triangle";
  }
  EXPECT_GT(tight, 0u);  // the bound is not vacuous
  EXPECT_GT(forced, 0u);
}

using Triple = std::array<std::array<float, 3>, 3>;
std::vector<Triple> positionTriples(const TriangleMesh& m, const std::vector<uint32_t>* owner,
                                    const std::vector<uint8_t>* keep_state) {
  std::vector<Triple> out;
  for (size_t tr = 0; tr < m.triangleCount(); ++tr) {
    if (keep_state && (*keep_state)[(*owner)[tr]] != kNodeSelected) continue;
    Triple q;
    for (int k = 0; k < 3; ++k) {
      const Vec3f p = m.positions[m.indices[3 * tr + size_t(k)]];
      q[size_t(k)] = {p.x, p.y, p.z};
    }
    std::rotate(q.begin(), std::min_element(q.begin(), q.end()), q.end());  // keep orientation
    out.push_back(q);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void checkCulledMesh(const PQuadtree& t, const std::vector<uint8_t>& off,
                     const std::vector<uint8_t>& on) {
  std::vector<uint32_t> owner;
  const TriangleMesh full = triangulateSelection(t, off, &owner);
  const TriangleMesh culled = triangulateSelection(t, on);
  const EdgeReport r = edgeReport(culled);
  ASSERT_EQ(r.degenerate, 0u);
  ASSERT_EQ(r.duplicate_directed, 0u);
  ASSERT_EQ(r.unreferenced, 0u);
  ASSERT_EQ(positionTriples(culled, nullptr, nullptr), positionTriples(full, &owner, &on));
}

// Normal-cone culling removes only nodes whose every triangle faces away from the eye.
TEST(PQuadtree, ConeCulledNodesAreEntirelyBackFacing) {
  const PQuadtree t = fromImage(makeCubeSphere(65, 5.0f));
  std::mt19937 rng(8);
  size_t culled_total = 0;
  for (int k = 0; k < 30; ++k) {
    RandomView r = randomView(rng, 5, false);
    const auto off = select(t, r.view);
    r.view.cone_cull = true;
    const auto on = select(t, r.view);
    std::vector<uint32_t> owner;
    const TriangleMesh m = triangulateSelection(t, off, &owner);
    std::set<uint32_t> culled;
    for (uint32_t n = 0; n < t.nodeCount(); ++n) {
      ASSERT_EQ(on[n] != kNodeOff, off[n] != kNodeOff);  // culling does not change the cut
      if (on[n] == kNodeCulled) culled.insert(n);
    }
    culled_total += culled.size();
    for (size_t tr = 0; tr < m.triangleCount(); ++tr) {
      if (!culled.count(owner[tr])) continue;
      const Vec3f a = m.positions[m.indices[3 * tr]], b = m.positions[m.indices[3 * tr + 1]],
                  c = m.positions[m.indices[3 * tr + 2]];
      const Vec3d A{a.x, a.y, a.z}, B{b.x, b.y, b.z}, C{c.x, c.y, c.z};
      const Vec3d normal = cross(B - A, C - A);
      ASSERT_GT(dot(normal, A - r.view.eye), 0) << "a culled triangle faces the eye";
    }
    // The culled mesh is the unculled one without the culled nodes' triangles (compared as
    // position triples), with no degenerate triangle and no unreferenced vertex.
    checkCulledMesh(t, off, on);
  }
  EXPECT_GT(culled_total, 100u);
}

TEST(PQuadtree, ConeCulledTerrainMeshIsTheUnculledMeshWithoutTheCulledNodes) {
  // Terrain views from low and from below give culled nodes next to drawn ones, whose shared
  // points the culled nodes own (the case a fuzzer found).
  const PQuadtree t = terrainTree(129, 3, 0.7);
  std::mt19937 rng(77);
  size_t culled_total = 0;
  for (int k = 0; k < 60; ++k) {
    RandomView r = randomView(rng, 64, false);
    const auto off = select(t, r.view);
    r.view.cone_cull = true;
    const auto on = select(t, r.view);
    culled_total += size_t(std::count(on.begin(), on.end(), kNodeCulled));
    SCOPED_TRACE(k);
    checkCulledMesh(t, off, on);
  }
  EXPECT_GT(culled_total, 100u);
}

TEST(PQuadtree, BuildIsTheSameOnOneAndTwoThreads) {
  auto build = [](int threads) {
    ThreadLimit limit(threads);
    return terrainTree(257, 9);
  };
  const PQuadtree a = build(1), b = build(2);
  ASSERT_EQ(a.nodeCount(), b.nodeCount());
  EXPECT_TRUE(std::equal(a.errors().begin(), a.errors().end(), b.errors().begin()));
  EXPECT_TRUE(std::equal(a.spheres().begin(), a.spheres().end(), b.spheres().begin()));
  EXPECT_TRUE(std::equal(a.cones().begin(), a.cones().end(), b.cones().begin()));
}

TEST(PQuadtree, LodViewKappaFromPixelErrorFieldOfViewAndHeight) {
  auto v = makeLodView({1, 2, 3}, 50 * kPi / 180, 720, 1.5, false);
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->kappa, 1.5 * 2 * std::tan(25 * kPi / 180) / 720, 1e-15);
  EXPECT_EQ(v->eye.y, 2);
  EXPECT_FALSE(v->cone_cull);
  EXPECT_FALSE(makeLodView({0, 0, 0}, 1.0, 720, 0.0));
  EXPECT_FALSE(makeLodView({0, 0, 0}, 4.0, 720, 1.0));
  EXPECT_FALSE(makeLodView({NAN, 0, 0}, 1.0, 720, 1.0));
  EXPECT_FALSE(makeLodView({0, 0, 0}, 1.0, 0, 1.0));
}

TEST(PQuadtree, BuildRejectsAChartWhoseFinestNodeIsDegenerate) {
  // One 3 × 3 chart whose left side is linked to its right side: a cylinder one node around.
  GeometryImage image;
  image.charts.push_back({3, std::vector<Vec3f>(9), {}});
  for (int i = 0; i < 9; ++i)
    image.charts[0].positions[size_t(i)] = {float(i % 3), 0, float(i / 3)};
  image.links.assign(1, {});
  image.links[0][kSideLeft] = {0, kSideRight, false};
  image.links[0][kSideRight] = {0, kSideLeft, false};
  auto tree = PQuadtree::build(image);
  ASSERT_FALSE(tree);
  EXPECT_NE(tree.error().find("chart 0: a finest node"), std::string::npos) << tree.error();
  EXPECT_TRUE(PQuadtree::build(*makeTorus(5, 2.0f, 0.5f, 1, 1)));
}

TEST(PQuadtree, BuildRejectsABadGeometryImage) {
  GeometryImage image;
  EXPECT_FALSE(PQuadtree::build(image));
  image.charts.push_back(Chart{6, std::vector<Vec3f>(36), {}});
  auto r = PQuadtree::build(image);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("size 6"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace tessera
