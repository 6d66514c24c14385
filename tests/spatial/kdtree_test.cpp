// kd-trees (src/tessera/spatial/kdtree.cpp). Item trees in all three split modes: box
// queries, closest and any hit equal the brute force over every item exactly (triangle, t, u,
// v) on thousands of random boxes and rays over the scenes of octree_test.cpp (random soups,
// generated meshes, a lattice on the split planes, coincident, zero-area, duplicated and
// non-finite triangles, one triangle over everything; axis-parallel rays, rays inside cells and
// on the surface); hand-built trees with exact nodes; the invariants (leaf items overlap their
// cells and every overlapping item is there, depth and reference budgets). Point trees:
// k-nearest and radius queries equal a brute-force scan exactly, ties included.
#include "tessera/spatial/kdtree.h"

#include <gtest/gtest.h>

#include "spatial_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

using namespace spatial_test;  // tests/spatial/spatial_fixtures.h

// Every leaf item overlaps the leaf's cell, and every stored item overlapping it is there.
void expectLeavesExact(const KdTree& tree, std::span<const Aabb> boxes) {
  if (tree.nodes().empty()) return;
  struct Entry {
    uint32_t node;
    Aabb cell;
  };
  std::vector<Entry> stack{{0, tree.bounds()}};
  while (!stack.empty()) {
    const Entry e = stack.back();
    stack.pop_back();
    const KdTree::Node& n = tree.nodes()[e.node];
    if (!n.isLeaf()) {
      ASSERT_LT(n.axis, 3);
      ASSERT_GT(n.split, e.cell.min[n.axis]);  // strictly inside the cell
      ASSERT_LT(n.split, e.cell.max[n.axis]);
      Aabb below = e.cell, above = e.cell;
      below.max[n.axis] = above.min[n.axis] = n.split;
      stack.push_back({n.child, below});
      stack.push_back({n.child + 1, above});
      continue;
    }
    std::set<uint32_t> in(tree.items().begin() + n.first, tree.items().begin() + n.first + n.count);
    ASSERT_EQ(in.size(), n.count);
    for (uint32_t id : in) ASSERT_TRUE(boxes[id].overlaps(e.cell));
    for (size_t id = 0; id < boxes.size(); ++id)
      if (isStorable(boxes[id]) && boxes[id].overlaps(e.cell)) {
        ASSERT_TRUE(in.count(uint32_t(id))) << id;
      }
  }
}

const char* modeName(KdSplit s) {
  switch (s) {
    case KdSplit::kSpatialMedian:
      return "spatial median";
    case KdSplit::kObjectMedian:
      return "object median";
    case KdSplit::kSah:
      return "SAH";
  }
  return "?";
}

constexpr KdSplit kModes[] = {KdSplit::kSpatialMedian, KdSplit::kObjectMedian, KdSplit::kSah};

KdTreeOptions withSplit(KdSplit s, uint32_t max_items = 2) {
  KdTreeOptions o;
  o.split = s;
  o.max_items = max_items;
  return o;
}

// ---- Item trees -------------------------------------------------------------------------------

TEST(KdTree, SpatialMedianAlternatesAxesAndPassesOverSplitsThatSeparateNothing) {
  // Four unit boxes in a row along x: [0,1], [2,3], [4,5], [6,7] (y, z in [0, 1]).
  //   depth 0 (x): the middle 3.5 separates {0, 1} | {2, 3};
  //   depth 1 (y, then z): every box straddles y = 0.5 and z = 0.5, so x again: 1.75, 5.25.
  std::vector<Aabb> boxes;
  for (int i = 0; i < 4; ++i) boxes.push_back({{2.0f * i, 0, 0}, {2.0f * i + 1, 1, 1}});
  const KdTree tree = KdTree::build(boxes, withSplit(KdSplit::kSpatialMedian, 1)).value();
  ASSERT_EQ(tree.nodes().size(), 7u);
  const auto inner = [&](uint32_t i, uint8_t axis, float split, uint32_t child) {
    EXPECT_EQ(tree.nodes()[i].axis, axis) << i;
    EXPECT_EQ(tree.nodes()[i].split, split) << i;
    EXPECT_EQ(tree.nodes()[i].child, child) << i;
  };
  inner(0, 0, 3.5f, 1);
  inner(1, 0, 1.75f, 3);
  inner(2, 0, 5.25f, 5);
  for (uint32_t i = 3; i < 7; ++i) {
    EXPECT_TRUE(tree.nodes()[i].isLeaf());
    EXPECT_EQ(tree.nodes()[i].first, i - 3);
    EXPECT_EQ(tree.nodes()[i].count, 1u);
  }
  EXPECT_EQ(std::vector<uint32_t>(tree.items().begin(), tree.items().end()),
            (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(tree.depth(), 2u);
}

TEST(KdTree, ObjectMedianBalancesAndStoresTheStraddlerOnBothSides) {
  // Box centres 0.5, 2.5, 4.5, 6.5 along x: the median (index 2) is 4.5, through box 2, which
  // then lies on both sides; below {0, 1, 2}, above {2, 3}.
  std::vector<Aabb> boxes;
  for (int i = 0; i < 4; ++i) boxes.push_back({{2.0f * i, 0, 0}, {2.0f * i + 1, 1, 1}});
  const KdTree tree = KdTree::build(boxes, withSplit(KdSplit::kObjectMedian, 3)).value();
  ASSERT_EQ(tree.nodes().size(), 3u);
  EXPECT_EQ(tree.nodes()[0].axis, 0);
  EXPECT_EQ(tree.nodes()[0].split, 4.5f);
  EXPECT_EQ(std::vector<uint32_t>(tree.items().begin(), tree.items().end()),
            (std::vector<uint32_t>{0, 1, 2, 2, 3}));
}

TEST(KdTree, SahCutsBetweenClustersAndMakesALeafWhereSplittingDoesNotPay) {
  // Two clusters of 50 small boxes at x ≈ 0 and x ≈ 10: the root plane lies in the gap.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 100; ++i) {
    const Vec3f c{u(rng) + (i < 50 ? 0.0f : 10.0f), u(rng), u(rng)};
    boxes.push_back({c, c + Vec3f{0.01f, 0.01f, 0.01f}});
  }
  const KdTree tree = KdTree::build(boxes, withSplit(KdSplit::kSah)).value();
  ASSERT_FALSE(tree.nodes()[0].isLeaf());
  EXPECT_EQ(tree.nodes()[0].axis, 0);
  EXPECT_GT(tree.nodes()[0].split, 1.01f);
  EXPECT_LT(tree.nodes()[0].split, 10.0f);
  expectLeavesExact(tree, boxes);
  // Twenty boxes that all cover the same cube: any plane sends all of them both ways.
  const std::vector<Aabb> same(20, Aabb{{0, 0, 0}, {1, 1, 1}});
  const KdTree leaf = KdTree::build(same, withSplit(KdSplit::kSah)).value();
  EXPECT_EQ(leaf.nodes().size(), 1u);
  EXPECT_EQ(leaf.items().size(), 20u);
  // Expensive traversal: no split pays for 3 items.
  KdTreeOptions costly = withSplit(KdSplit::kSah, 1);
  costly.traversal_cost = 100;
  const KdTree flat = KdTree::build(std::span(boxes).first(3), costly).value();
  EXPECT_EQ(flat.nodes().size(), 1u);
}

TEST(KdTree, LeavesHoldExactlyTheItemsOverlappingThemWithinDepthAndBudget) {
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    size_t stored = 0;
    for (const Aabb& b : items.boxes) stored += isStorable(b);
    for (KdSplit mode : kModes) {
      for (uint32_t max_items : {1u, 4u}) {
        const KdTreeOptions o = withSplit(mode, max_items);
        const KdTree tree = KdTree::build(mesh, o).value();
        SCOPED_TRACE(name + " " + modeName(mode) + " max_items " + std::to_string(max_items));
        EXPECT_EQ(tree.skippedCount(), items.boxes.size() - stored);
        const double auto_depth = 8 + 1.3 * std::log2(double(std::max<size_t>(stored, 1)));
        EXPECT_LE(tree.depth(), uint32_t(std::lround(auto_depth)));
        EXPECT_LE(double(tree.items().size()), double(o.max_duplication) * double(stored) + 0.5);
        expectLeavesExact(tree, items.boxes);
      }
    }
  }
  // An explicit max_depth is kept.
  KdTreeOptions shallow = withSplit(KdSplit::kSpatialMedian, 1);
  shallow.max_depth = 3;
  EXPECT_EQ(KdTree::build(randomSoup(500, 9), shallow)->depth(), 3u);
}

TEST(KdTree, BuildIsDeterministic) {
  const TriangleMesh m = randomSoup(2000, 12);
  for (KdSplit mode : kModes) {
    const KdTree a = KdTree::build(m, withSplit(mode)).value();
    const KdTree b = KdTree::build(m, withSplit(mode)).value();
    ASSERT_EQ(a.nodes().size(), b.nodes().size());
    for (size_t i = 0; i < a.nodes().size(); ++i) {
      EXPECT_EQ(a.nodes()[i].axis, b.nodes()[i].axis);
      EXPECT_EQ(a.nodes()[i].split, b.nodes()[i].split);
      EXPECT_EQ(a.nodes()[i].child, b.nodes()[i].child);
      EXPECT_EQ(a.nodes()[i].first, b.nodes()[i].first);
      EXPECT_EQ(a.nodes()[i].count, b.nodes()[i].count);
    }
    EXPECT_TRUE(std::equal(a.items().begin(), a.items().end(), b.items().begin(), b.items().end()));
  }
}

TEST(KdTree, BoxQueriesEqualBruteForce) {
  uint32_t seed = 300;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (KdSplit mode : kModes) {
      const KdTree tree = KdTree::build(mesh, withSplit(mode)).value();
      expectBoxesMatch(tree, items.boxes, items, name + " " + modeName(mode), ++seed, 2000);
    }
  }
}

TEST(KdTree, ClosestAndAnyHitEqualBruteForce) {
  uint32_t seed = 400;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (KdSplit mode : kModes) {
      for (uint32_t max_items : {1u, 4u}) {
        const KdTree tree = KdTree::build(mesh, withSplit(mode, max_items)).value();
        const int hits = expectRaysMatch(tree, items, name + " " + modeName(mode), ++seed,
                                         max_items == 1 ? 3000 : 1500);
        if (name != "coincident" && name != "nonfinite") {
          EXPECT_GT(hits, 150) << name;
        }
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
}

TEST(KdTree, FarOriginsStayExact) {
  // Rays from 10⁴ scene sizes away aimed at vertices, edges and interiors: the watertight
  // test's rounding grows with the origin's distance, and so does the traversal's pad.
  std::mt19937 rng(91);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const char* name : {"lattice", "torus"}) {
    const TriangleMesh mesh = std::string(name) == "lattice" ? lattice() : *torus(1, 0.35f, 40, 16);
    const MeshItems items = itemsOf(mesh);
    for (const KdTreeOptions& o :
         {withSplit(KdSplit::kSpatialMedian, 1), withSplit(KdSplit::kSah, 1)}) {
      const KdTree tree = KdTree::build(mesh, o).value();
      int hits = 0;
      for (int i = 0; i < 1500; ++i) {
        const Vec3f target = pointOn(items.triangles[rng() % items.triangles.size()], rng);
        Vec3f d{u(rng), u(rng), u(rng)};
        if (i % 3 == 0) d = {0, 0, u(rng) < 0 ? -1.0f : 1.0f};
        const Ray ray{target - normalize(d) * 2e4f, d};
        const std::optional<MeshHit> b = closestHitBruteForce(items.triangles, ray);
        ASSERT_EQ(tree.closestHit(ray), b) << name << " " << i << " " << describe(ray, kInf);
        ASSERT_EQ(tree.anyHit(ray), b.has_value()) << name << " " << i;
        hits += b.has_value();
      }
      EXPECT_GT(hits, 1000) << name;
    }
  }
}

TEST(KdTree, HugeCoordinatesKeepTheBuildFiniteAndTheAnswersExact) {
  // Two triangles near ±3·10³⁸ (extents beyond the largest float) among a small soup.
  TriangleMesh m = randomSoup(300, 93);
  const uint32_t b = uint32_t(m.positions.size());
  m.positions.push_back({-3e38f, -3e38f, 0});
  m.positions.push_back({3e38f, -3e38f, 1});
  m.positions.push_back({0, 3e38f, -1});
  m.positions.push_back({3e38f, 3e38f, 3e38f});
  m.positions.push_back({3e38f, 3e38f - 1e32f, 3e38f});
  m.positions.push_back({3e38f - 1e32f, 3e38f, 3e38f});
  m.addTriangle(b, b + 1, b + 2);
  m.addTriangle(b + 3, b + 4, b + 5);
  const MeshItems items = itemsOf(m);
  const KdTree s = KdTree::build(m).value();
  expectBoxesMatch(s, items.boxes, items, "huge", 94, 1000);
  expectRaysMatch(s, items, "huge", 95, 1000);
}

TEST(KdTree, BoxesOfAnyKindEqualBruteForce) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> u(-1, 1), s(0, 0.2f);
  std::vector<Aabb> boxes;
  for (int i = 0; i < 3000; ++i) {
    const Vec3f c{u(rng), u(rng), u(rng)};
    Vec3f h{s(rng), s(rng), s(rng)};
    if (i % 7 == 0) h = {0, 0, 0};
    if (i % 11 == 0) h.y = 0;
    boxes.push_back({c - h, c + h});
    if (i % 97 == 0) boxes.back() = Aabb{};
    if (i % 89 == 0) boxes.back().min.z = kNan;
    if (i % 83 == 0) boxes.back().max.x = kInf;
  }
  MeshItems items;  // randomBox draws item boxes from here
  items.boxes = boxes;
  for (KdSplit mode : kModes) {
    const KdTree tree = KdTree::build(boxes, withSplit(mode)).value();
    EXPECT_FALSE(tree.hasTriangles());
    EXPECT_GT(tree.skippedCount(), 90u);
    expectLeavesExact(tree, boxes);
    expectBoxesMatch(tree, boxes, items, modeName(mode), 42, 3000);
  }
}

TEST(KdTree, EmptyAndCoincidentInputs) {
  const Ray ray{{0, 0, -5}, {0, 0, 1}};
  const Aabb all{{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}};
  for (KdSplit mode : kModes) {
    const KdTree empty = KdTree::build(TriangleMesh{}, withSplit(mode)).value();
    EXPECT_TRUE(empty.nodes().empty());
    EXPECT_FALSE(empty.closestHit(ray));
    EXPECT_FALSE(empty.anyHit(ray));
    EXPECT_TRUE(empty.overlapping(all).empty());
    // All at one point: no cell has an interior, one leaf.
    const KdTree one = KdTree::build(coincident(5000), withSplit(mode)).value();
    EXPECT_EQ(one.nodes().size(), 1u);
    EXPECT_EQ(one.overlapping(all).size(), 5000u);
    // A cluster of coincident boxes beside one other box: bounded by the depth limit.
    std::vector<Aabb> boxes(1000, Aabb{{0, 0, 0}, {0, 0, 0}});
    boxes.push_back({{1, 1, 1}, {1, 1, 1}});
    KdTreeOptions o = withSplit(mode, 8);
    o.max_depth = 30;
    const KdTree cluster = KdTree::build(boxes, o).value();
    EXPECT_LE(cluster.depth(), 30u);
    EXPECT_EQ(cluster.overlapping({{0, 0, 0}, {0, 0, 0}}).size(), 1000u);
  }
}

TEST(KdTree, DegenerateRaysAndQueriesAnswerNothing) {
  const KdTree tree = KdTree::build(*sphere(1, 16, 8)).value();
  const Vec3f o{0, 0, -3};
  EXPECT_TRUE(tree.closestHit({o, {0, 0, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 0}}));
  EXPECT_FALSE(tree.closestHit({{kNan, 0, -3}, {0, 0, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, -1));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, kNan));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, 1.9f));
  EXPECT_FALSE(tree.anyHit({o, {0, 0, 1}}, 1.9f));
  EXPECT_TRUE(tree.anyHit({o, {0, 0, 1}}, 2.1f));
  EXPECT_TRUE(tree.overlapping(Aabb{}).empty());
  EXPECT_TRUE(tree.overlapping({{kNan, 0, 0}, {1, 1, 1}}).empty());
}

TEST(KdTree, BadMeshesAndOptionsGiveErrors) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 5);
  EXPECT_EQ(KdTree::build(m).error(), "kd-tree: triangle 0 uses vertex 5, the mesh has 3 vertices");
  const std::vector<Aabb> boxes{{{0, 0, 0}, {1, 1, 1}}};
  KdTreeOptions o;
  o.max_items = 0;
  EXPECT_EQ(KdTree::build(boxes, o).error(), "kd-tree: max_items must be ≥ 1, got 0");
  o = {};
  o.max_depth = 49;
  EXPECT_EQ(KdTree::build(boxes, o).error(), "kd-tree: max_depth 49 is above the limit 48");
  o = {};
  o.sah_bins = 1;
  EXPECT_EQ(KdTree::build(boxes, o).error(), "kd-tree: sah_bins 1 is outside 2 … 256");
  o = {};
  o.intersection_cost = -1;
  EXPECT_EQ(KdTree::build(boxes, o).error(),
            "kd-tree: SAH costs must be positive and finite, got 1 and -1");
  o = {};
  o.max_duplication = kNan;
  EXPECT_EQ(KdTree::build(boxes, o).error(), "kd-tree: max_duplication must be ≥ 1, got nan");
}

// ---- Point trees ------------------------------------------------------------------------------

std::vector<PointNeighbour> bruteNearest(std::span<const Vec3f> points, const Vec3f& q,
                                         uint32_t k) {
  std::vector<PointNeighbour> all;
  if (!isFinite(q)) return all;
  for (size_t i = 0; i < points.size(); ++i)
    if (isFinite(points[i])) all.push_back({uint32_t(i), lengthSquared(points[i] - q)});
  std::sort(all.begin(), all.end(), isNearer);
  if (all.size() > k) all.resize(k);
  return all;
}

std::vector<uint32_t> bruteRadius(std::span<const Vec3f> points, const Vec3f& q, float r) {
  std::vector<uint32_t> out;
  if (!(r >= 0) || !isFinite(q)) return out;
  for (size_t i = 0; i < points.size(); ++i)
    if (isFinite(points[i]) && lengthSquared(points[i] - q) <= r * r) out.push_back(uint32_t(i));
  return out;
}

// Random points, a lattice (many equal distances: ties), a coincident cluster, NaNs.
std::vector<std::pair<std::string, std::vector<Vec3f>>> pointSets() {
  std::vector<std::pair<std::string, std::vector<Vec3f>>> sets;
  std::mt19937 rng(51);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3f> random;
  for (int i = 0; i < 5000; ++i) random.push_back({u(rng), u(rng), u(rng)});
  sets.emplace_back("random", random);
  std::vector<Vec3f> grid;
  for (int z = 0; z < 12; ++z)
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) grid.push_back({float(x) / 4, float(y) / 4, float(z) / 4});
  sets.emplace_back("lattice", grid);
  std::vector<Vec3f> cluster(800, Vec3f{0.5f, 0.5f, 0.5f});
  for (int i = 0; i < 200; ++i) cluster.push_back({u(rng), u(rng), u(rng)});
  sets.emplace_back("cluster", cluster);
  std::vector<Vec3f> nan = random;
  for (size_t i = 0; i < nan.size(); i += 13) nan[i].x = kNan;
  for (size_t i = 3; i < nan.size(); i += 29) nan[i].z = kInf;
  sets.emplace_back("nonfinite", nan);
  sets.emplace_back("one", std::vector<Vec3f>{{1, 2, 3}});
  return sets;
}

TEST(KdPointTree, NearestAndRadiusEqualBruteForceTiesIncluded) {
  std::mt19937 rng(52);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f), r(0, 0.6f);
  for (const auto& [name, points] : pointSets()) {
    for (uint32_t leaf : {1u, 8u}) {
      const KdPointTree tree = KdPointTree::build(points, {leaf}).value();
      SCOPED_TRACE(name + " leaf " + std::to_string(leaf));
      std::vector<PointNeighbour> got;
      std::vector<uint32_t> in;
      for (int i = 0; i < 1500; ++i) {
        Vec3f q{u(rng), u(rng), u(rng)};
        if (i % 5 == 0) q = points[rng() % points.size()];  // on a point (distance 0, ties)
        if (i % 7 == 0) q = {std::round(q.x * 8) / 8, std::round(q.y * 8) / 8, 0.125f};
        const uint32_t k = std::array<uint32_t, 5>{1, 2, 7, 40, 6000}[i % 5];
        tree.nearest(q, k, got);
        ASSERT_EQ(got, bruteNearest(points, q, k)) << i;
        const float radius = i % 11 == 0 ? 0.0f : r(rng);
        tree.withinRadius(q, radius, in);
        ASSERT_EQ(in, bruteRadius(points, q, radius)) << i;
      }
    }
  }
}

TEST(KdPointTree, HalvesAtTheMedianSoTheDepthIsLogarithmic) {
  for (const auto& [name, points] : pointSets()) {
    const KdPointTree tree = KdPointTree::build(points, {1}).value();
    const size_t n = points.size() - tree.skippedCount();
    EXPECT_LE(tree.depth(), uint32_t(std::ceil(std::log2(double(n)))) + 1) << name;
    // Every node's points lie in its cell; the children split the parent's range at the middle.
    struct Entry {
      uint32_t node;
      Aabb cell;
    };
    std::vector<Entry> stack{{0, tree.bounds()}};
    while (!stack.empty()) {
      const Entry e = stack.back();
      stack.pop_back();
      const KdPointTree::Node& nd = tree.nodes()[e.node];
      for (uint32_t i = nd.first; i < nd.first + nd.count; ++i)
        ASSERT_TRUE(e.cell.contains(tree.points()[i])) << name;
      if (nd.isLeaf()) {
        if (nd.count > 1) {  // only coincident points stay together
          for (uint32_t i = nd.first; i < nd.first + nd.count; ++i)
            ASSERT_EQ(tree.points()[i], tree.points()[nd.first]) << name;
        }
        continue;
      }
      const KdPointTree::Node& b = tree.nodes()[nd.child];
      const KdPointTree::Node& a = tree.nodes()[nd.child + 1];
      EXPECT_EQ(b.first, nd.first);
      EXPECT_EQ(b.count, nd.count / 2);
      EXPECT_EQ(a.first, nd.first + b.count);
      EXPECT_EQ(a.count, nd.count - b.count);
      Aabb below = e.cell, above = e.cell;
      below.max[nd.axis] = above.min[nd.axis] = nd.split;
      stack.push_back({nd.child, below});
      stack.push_back({nd.child + 1, above});
    }
  }
}

TEST(KdPointTree, DegenerateQueriesAndErrors) {
  const std::vector<Vec3f> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  const KdPointTree tree = KdPointTree::build(points, {1}).value();
  EXPECT_TRUE(tree.nearest({0, 0, 0}, 0).empty());
  EXPECT_TRUE(tree.nearest({kNan, 0, 0}, 3).empty());
  EXPECT_TRUE(tree.withinRadius({0, 0, 0}, -1).empty());
  EXPECT_TRUE(tree.withinRadius({0, 0, 0}, kNan).empty());
  EXPECT_EQ(tree.withinRadius({0, 0, 0}, kInf), (std::vector<uint32_t>{0, 1, 2, 3}));
  // Equal distances: the smaller index first.
  EXPECT_EQ(tree.nearest({1, 0, 0}, 2), (std::vector<PointNeighbour>{{1, 0.0f}, {3, 0.0f}}));
  EXPECT_EQ(tree.nearest({0.5f, 0.5f, 0}, 4)[0].index, 0u);
  const KdPointTree empty = KdPointTree::build(std::span<const Vec3f>{}).value();
  EXPECT_TRUE(empty.nearest({0, 0, 0}, 5).empty());
  EXPECT_TRUE(empty.withinRadius({0, 0, 0}, 5).empty());
  EXPECT_EQ(KdPointTree::build(points, {0}).error(), "kd point tree: leaf_points must be ≥ 1");
}

}  // namespace
}  // namespace tessera
