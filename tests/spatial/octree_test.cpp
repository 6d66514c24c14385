// Octree (src/tessera/spatial/octree.cpp), with the scenes and queries of spatial_fixtures.h: box
// queries, closest and any hit equal the brute force over every item (exact equality of the
// triangle, t, u and v) on thousands of random boxes and rays — random soups, generated meshes,
// a lattice whose vertices lie on the split planes, and degenerate inputs (empty, coincident
// items, zero-area and duplicated triangles, NaN and infinite coordinates, one triangle over
// everything; axis-parallel rays, rays starting inside cells and on the surface) — and the
// tree's invariants: every leaf item overlaps its cell, every item overlapping a leaf's cell is
// in it, depth and reference budgets hold, builds are deterministic.
#include "tessera/spatial/octree.h"

#include <gtest/gtest.h>

#include "spatial_fixtures.h"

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
void expectLeavesExact(const Octree& tree, std::span<const Aabb> boxes) {
  if (tree.nodes().empty()) return;
  struct Entry {
    uint32_t node;
    Aabb cell;
  };
  std::vector<Entry> stack{{0, tree.bounds()}};
  while (!stack.empty()) {
    const Entry e = stack.back();
    stack.pop_back();
    const Octree::Node& n = tree.nodes()[e.node];
    if (!n.isLeaf()) {
      for (uint32_t oct = 0; oct < 8; ++oct)
        stack.push_back({n.child + oct, Octree::childCell(e.cell, oct)});
      continue;
    }
    std::set<uint32_t> in(tree.items().begin() + n.first, tree.items().begin() + n.first + n.count);
    ASSERT_EQ(in.size(), n.count);  // no item twice in a leaf
    for (uint32_t id : in) ASSERT_TRUE(boxes[id].overlaps(e.cell));
    for (size_t id = 0; id < boxes.size(); ++id)
      if (isStorable(boxes[id]) && boxes[id].overlaps(e.cell)) {
        ASSERT_TRUE(in.count(uint32_t(id))) << id;
      }
  }
}

// ---- Tests ------------------------------------------------------------------------------------

TEST(Octree, HandBuiltTreeSplitsStoresStraddlersTwiceAndKeepsTheBudget) {
  // Three boxes in the cube [0, 4]³ (centre 2): item 0 in the corner octant 0, item 1 in the
  // opposite octant 7, item 2 straddling x = 2 in the lower y and z halves (octants 0 and 1).
  // Octant 0 then holds {0, 2} > max_items, but splitting it would put item 0 (touching all
  // three centre planes x = y = z = 1) into all 8 grandchildren and item 2 into 4: 4 − 2 + 12
  // = 14 references > 4 · 3, so octant 0 stays a leaf.
  const std::vector<Aabb> boxes{
      {{0, 0, 0}, {1, 1, 1}}, {{3, 3, 3}, {4, 4, 4}}, {{1.5f, 0, 0}, {2.5f, 1, 1}}};
  const Octree tree = Octree::build(boxes, {1, 10, 4}).value();
  EXPECT_EQ(tree.bounds(), (Aabb{{0, 0, 0}, {4, 4, 4}}));
  ASSERT_EQ(tree.nodes().size(), 9u);
  EXPECT_EQ(tree.nodes()[0].child, 1u);
  const std::vector<std::pair<uint32_t, uint32_t>> leaves{{0, 2}, {2, 1}, {3, 0}, {3, 0},
                                                          {3, 0}, {3, 0}, {3, 0}, {3, 1}};
  for (uint32_t k = 0; k < 8; ++k) {
    EXPECT_TRUE(tree.nodes()[1 + k].isLeaf());
    EXPECT_EQ(tree.nodes()[1 + k].first, leaves[k].first) << k;
    EXPECT_EQ(tree.nodes()[1 + k].count, leaves[k].second) << k;
  }
  EXPECT_EQ(std::vector<uint32_t>(tree.items().begin(), tree.items().end()),
            (std::vector<uint32_t>{0, 2, 2, 1}));
  EXPECT_EQ(tree.depth(), 1u);
  // A larger budget lets octant 0 split.
  const Octree deeper = Octree::build(boxes, {1, 10, 8}).value();
  EXPECT_GT(deeper.depth(), 1u);
  expectLeavesExact(deeper, boxes);
  EXPECT_EQ(deeper.overlapping({{1.75f, 0.5f, 0.5f}, {1.8f, 0.6f, 0.6f}}),
            (std::vector<uint32_t>{2}));
  EXPECT_EQ(deeper.overlapping({{1, 1, 1}, {1.5f, 1, 1}}), (std::vector<uint32_t>{0, 2}));
}

TEST(Octree, LeavesHoldExactlyTheItemsOverlappingThemWithinDepthAndBudget) {
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o :
         {OctreeOptions{}, OctreeOptions{1, 6, 2}, OctreeOptions{4, kOctreeMaxDepth, 8}}) {
      const Octree tree = Octree::build(mesh, o).value();
      SCOPED_TRACE(name + " max_items " + std::to_string(o.max_items));
      size_t stored = 0;
      for (const Aabb& b : items.boxes) stored += isStorable(b);
      EXPECT_EQ(tree.skippedCount(), items.boxes.size() - stored);
      EXPECT_LE(tree.depth(), o.max_depth);
      EXPECT_LE(double(tree.items().size()), double(o.max_duplication) * double(stored) + 0.5);
      expectLeavesExact(tree, items.boxes);
      // The root cube holds every stored item.
      for (const Aabb& b : items.boxes)
        if (isStorable(b)) {
          ASSERT_TRUE(tree.bounds().contains(b.min));
          ASSERT_TRUE(tree.bounds().contains(b.max));
        }
    }
  }
}

TEST(Octree, BuildIsDeterministic) {
  const TriangleMesh m = randomSoup(2000, 11);
  const Octree a = Octree::build(m).value(), b = Octree::build(m).value();
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].child, b.nodes()[i].child);
    EXPECT_EQ(a.nodes()[i].first, b.nodes()[i].first);
    EXPECT_EQ(a.nodes()[i].count, b.nodes()[i].count);
  }
  EXPECT_TRUE(std::equal(a.items().begin(), a.items().end(), b.items().begin(), b.items().end()));
}

TEST(Octree, BoxQueriesEqualBruteForce) {
  uint32_t seed = 100;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o : {OctreeOptions{}, OctreeOptions{1, 8, 3}}) {
      const Octree tree = Octree::build(mesh, o).value();
      expectBoxesMatch(tree, items.boxes, items, name, ++seed, 3000);
    }
  }
}

TEST(Octree, ClosestAndAnyHitEqualBruteForce) {
  uint32_t seed = 200;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o : {OctreeOptions{}, OctreeOptions{1, 12, 4}}) {
      const Octree tree = Octree::build(mesh, o).value();
      const int hits = expectRaysMatch(tree, items, name, ++seed, 4000);
      if (name != "coincident" && name != "nonfinite") {
        EXPECT_GT(hits, 400) << name;
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(Octree, FarOriginsStayExact) {
  // Rays from 10⁴ scene sizes away aimed at vertices, edges and interiors: the watertight
  // test's rounding grows with the origin's distance, and so does the traversal's pad.
  std::mt19937 rng(91);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const char* name : {"lattice", "torus"}) {
    const TriangleMesh mesh = std::string(name) == "lattice" ? lattice() : *torus(1, 0.35f, 40, 16);
    const MeshItems items = itemsOf(mesh);
    for (const OctreeOptions& o : {OctreeOptions{}, OctreeOptions{1, 12, 4}}) {
      const Octree tree = Octree::build(mesh, o).value();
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

TEST(Octree, HugeCoordinatesKeepTheBuildFiniteAndTheAnswersExact) {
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
  const Octree s = Octree::build(m).value();
  expectBoxesMatch(s, items.boxes, items, "huge", 94, 1000);
  expectRaysMatch(s, items, "huge", 95, 1000);
}

TEST(Octree, BoxesOfAnyKindEqualBruteForce) {
  // Generic boxes: random sizes, points, flat boxes, with empty and non-finite ones mixed in.
  std::mt19937 rng(31);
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
  const Octree tree = Octree::build(boxes).value();
  EXPECT_FALSE(tree.hasTriangles());
  EXPECT_GT(tree.skippedCount(), 90u);
  expectLeavesExact(tree, boxes);
  MeshItems items;  // randomBox draws item boxes from here
  items.boxes = boxes;
  expectBoxesMatch(tree, boxes, items, "generic", 32, 5000);
}

TEST(Octree, EmptyInputAnswersNothing) {
  const Ray ray{{0, 0, -5}, {0, 0, 1}};
  const Aabb all{{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}};
  const Octree empty = Octree::build(TriangleMesh{}).value();
  EXPECT_TRUE(empty.nodes().empty());
  EXPECT_FALSE(empty.closestHit(ray));
  EXPECT_FALSE(empty.anyHit(ray));
  EXPECT_TRUE(empty.overlapping(all).empty());
  const Octree none = Octree::build(std::span<const Aabb>{}).value();
  EXPECT_TRUE(none.overlapping(all).empty());
  // Only non-finite triangles: all skipped.
  TriangleMesh nan;
  nan.positions = {{kNan, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  nan.addTriangle(0, 1, 2);
  const Octree skipped = Octree::build(nan).value();
  EXPECT_EQ(skipped.skippedCount(), 1u);
  EXPECT_TRUE(skipped.nodes().empty());
  EXPECT_FALSE(skipped.closestHit(ray));
}

TEST(Octree, CoincidentItemsStayInOneLeafAndClustersStopAtMaxDepth) {
  // All at one point: the root cube has no interior, so it is one leaf.
  const Octree one = Octree::build(coincident(5000)).value();
  EXPECT_EQ(one.nodes().size(), 1u);
  EXPECT_EQ(one.items().size(), 5000u);
  // 1000 coincident boxes in a corner plus one far away: the corner is split down to
  // max_depth (each split puts the cluster into one octant), never deeper.
  std::vector<Aabb> boxes(1000, Aabb{{0, 0, 0}, {0, 0, 0}});
  boxes.push_back({{1, 1, 1}, {1, 1, 1}});
  for (uint32_t depth : {0u, 1u, 7u, kOctreeMaxDepth}) {
    const Octree tree = Octree::build(boxes, {8, depth, 4}).value();
    EXPECT_EQ(tree.depth(), depth);
    EXPECT_LE(tree.nodes().size(), 1 + 8 * size_t(depth));
    EXPECT_EQ(tree.overlapping({{0, 0, 0}, {0, 0, 0}}).size(), 1000u);
  }
}

TEST(Octree, DuplicatedTrianglesHitTheSmallestId) {
  const TriangleMesh m = duplicated(50);
  const Octree tree = Octree::build(m, {1, 10, 4}).value();
  const std::optional<MeshHit> h = tree.closestHit({{0, 0, -1}, {0, 0, 1}});
  ASSERT_TRUE(h);
  EXPECT_EQ(h->triangle, 0u);
  EXPECT_EQ(*h, *closestHitBruteForce(itemsOf(m).triangles, {{0, 0, -1}, {0, 0, 1}}));
}

TEST(Octree, DegenerateRaysAndQueriesAnswerNothing) {
  const TriangleMesh m = *sphere(1, 16, 8);
  const Octree tree = Octree::build(m).value();
  const Vec3f o{0, 0, -3};
  EXPECT_TRUE(tree.closestHit({o, {0, 0, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 0}}));  // zero direction
  EXPECT_FALSE(tree.closestHit({{kNan, 0, -3}, {0, 0, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, kNan, 1}}));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, -1));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, kNan));
  EXPECT_FALSE(tree.closestHit({o, {0, 0, 1}}, 1.9f));  // stops before the sphere
  EXPECT_FALSE(tree.anyHit({o, {0, 0, 1}}, 1.9f));
  EXPECT_TRUE(tree.anyHit({o, {0, 0, 1}}, 2.1f));
  EXPECT_FALSE(tree.anyHit({{kInf, 0, 0}, {0, 0, 1}}));
  EXPECT_TRUE(tree.overlapping(Aabb{}).empty());
  EXPECT_TRUE(tree.overlapping({{kNan, 0, 0}, {1, 1, 1}}).empty());
}

TEST(Octree, BadMeshesAndOptionsGiveErrors) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 2);
  m.addTriangle(0, 2, 7);
  EXPECT_EQ(Octree::build(m).error(), "octree: triangle 1 uses vertex 7, the mesh has 3 vertices");
  m.indices.resize(4);
  EXPECT_EQ(Octree::build(m).error(), "octree: index count 4 is not a multiple of 3");
  const std::vector<Aabb> boxes{{{0, 0, 0}, {1, 1, 1}}};
  EXPECT_EQ(Octree::build(boxes, {0, 10, 4}).error(), "octree: max_items must be ≥ 1, got 0");
  EXPECT_EQ(Octree::build(boxes, {8, 21, 4}).error(), "octree: max_depth 21 is above the limit 20");
  EXPECT_EQ(Octree::build(boxes, {8, 10, 0.5f}).error(),
            "octree: max_duplication must be ≥ 1, got 0.5");
  EXPECT_FALSE(Octree::build(boxes, {8, 10, kNan}));
}

TEST(Octree, PaddedClipHoldsTheExactEntry) {
  // A ray grazing a box face: the padded clip keeps it, the exact slab test would too; a ray
  // a few pads away is rejected.
  detail::PaddedRay r;
  ASSERT_TRUE(detail::padRay({{-2, 1, 0.5f}, {1, 0, 0}}, kInf, 1, r));
  float t0 = 0, t1 = 0;
  EXPECT_TRUE(detail::clipPadded(r, {0, 0, 0}, {1, 1, 1}, t0, t1));
  EXPECT_LE(t0, 2.0f);
  EXPECT_GE(t1, 3.0f);
  ASSERT_TRUE(detail::padRay({{-2, 1.001f, 0.5f}, {1, 0, 0}}, kInf, 1, r));
  EXPECT_FALSE(detail::clipPadded(r, {0, 0, 0}, {1, 1, 1}, t0, t1));
  EXPECT_GT(r.pad, 0.0f);
  EXPECT_LT(r.pad, 1e-4f);
}

}  // namespace
}  // namespace tessera
