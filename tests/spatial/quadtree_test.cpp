// Quadtree (src/tessera/spatial/quadtree.cpp): a hand-built tree with exact nodes; range and
// nearest queries equal a brute-force scan exactly (ties to the smaller index) over random,
// clustered, lattice, coincident and non-finite points and boxes; the invariants (every item
// inside its node's cell, subtree ranges nested, a node's own items fit in no child, depth
// limits hold); errors.
#include "tessera/spatial/quadtree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>

namespace tessera {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

bool storable(const Box2& b) {
  return isFinite(b.min) && isFinite(b.max) && !b.isEmpty();
}

std::vector<uint32_t> bruteRange(std::span<const Box2> boxes, const Box2& range) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < boxes.size(); ++i)
    if (storable(boxes[i]) && boxes[i].overlaps(range)) out.push_back(uint32_t(i));
  return out;
}

std::optional<QuadtreeNearest> bruteNearest(std::span<const Box2> boxes, const Vec2f& q) {
  std::optional<QuadtreeNearest> best;
  if (!isFinite(q)) return best;
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (!storable(boxes[i])) continue;
    const float d = distanceSquared(boxes[i], q);
    if (!best || d < best->distance_squared) best = QuadtreeNearest{uint32_t(i), d};
  }
  return best;
}

std::vector<Box2> pointBoxes(std::span<const Vec2f> points) {
  std::vector<Box2> boxes;
  for (const Vec2f& p : points) boxes.push_back(Box2::fromPoint(p));
  return boxes;
}

// Point sets: uniform, a dense cluster inside a sparse field, a lattice whose coordinates lie on
// the split lines (ties in distance), coincident points, non-finite coordinates.
std::vector<std::pair<std::string, std::vector<Vec2f>>> pointSets() {
  std::mt19937 rng(61);
  std::uniform_real_distribution<float> u(-1, 1), small(-1e-3f, 1e-3f);
  std::vector<std::pair<std::string, std::vector<Vec2f>>> sets;
  std::vector<Vec2f> uniform;
  for (int i = 0; i < 5000; ++i) uniform.push_back({u(rng), u(rng)});
  sets.emplace_back("uniform", uniform);
  std::vector<Vec2f> cluster;
  for (int i = 0; i < 3000; ++i) cluster.push_back({0.3f + small(rng), -0.2f + small(rng)});
  for (int i = 0; i < 300; ++i) cluster.push_back({u(rng), u(rng)});
  sets.emplace_back("cluster", cluster);
  std::vector<Vec2f> lattice;
  for (int y = 0; y <= 32; ++y)
    for (int x = 0; x <= 32; ++x) lattice.push_back({-1 + float(x) / 16, -1 + float(y) / 16});
  sets.emplace_back("lattice", lattice);
  sets.emplace_back("coincident", std::vector<Vec2f>(2000, Vec2f{0.5f, 0.25f}));
  std::vector<Vec2f> nan = uniform;
  for (size_t i = 0; i < nan.size(); i += 9) nan[i].y = kNan;
  for (size_t i = 4; i < nan.size(); i += 31) nan[i].x = -kInf;
  sets.emplace_back("nonfinite", nan);
  sets.emplace_back("one", std::vector<Vec2f>{{0.1f, 0.2f}});
  return sets;
}

// Box sets: random sizes (many straddling split lines), flat boxes, points, with empty and
// non-finite boxes mixed in, and one box over everything.
std::vector<Box2> randomBoxes(uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1), e(-3.5f, -0.5f);
  std::vector<Box2> boxes;
  for (int i = 0; i < n; ++i) {
    const Vec2f c{u(rng), u(rng)};
    Vec2f h{std::pow(10.0f, e(rng)), std::pow(10.0f, e(rng))};
    if (i % 9 == 0) h.x = 0;
    if (i % 13 == 0) h = {0, 0};
    boxes.push_back({c - h, c + h});
    if (i % 101 == 0) boxes.back() = Box2{};
    if (i % 103 == 0) boxes.back().max.y = kNan;
  }
  boxes.push_back({{-1, -1}, {1, 1}});
  return boxes;
}

Box2 randomRange(std::mt19937& rng, std::span<const Box2> boxes) {
  std::uniform_real_distribution<float> u(-1.2f, 1.2f), e(-3, 0.2f);
  const Vec2f c{u(rng), u(rng)};
  switch (rng() % 8) {
    case 0:
      return Box2::fromPoint(c);
    case 1:
      return boxes[rng() % boxes.size()];
    case 2: {  // on lattice lines
      const float x = std::round(c.x * 16) / 16, y = std::round(c.y * 16) / 16;
      return {{x, y}, {x + 0.125f, y}};
    }
    case 3:
      return {{-kInf, -kInf}, {kInf, kInf}};
    case 4:
      return rng() % 2 ? Box2{} : Box2{{kNan, 0}, {1, 1}};
    default: {
      const Vec2f h{std::pow(10.0f, e(rng)), std::pow(10.0f, e(rng))};
      return {c - h, c + h};
    }
  }
}

void expectQueriesMatch(const Quadtree& tree, std::span<const Box2> boxes, uint32_t seed,
                        int queries) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  std::vector<uint32_t> got;
  for (int i = 0; i < queries; ++i) {
    const Box2 range = randomRange(rng, boxes);
    tree.inRange(range, got);
    ASSERT_EQ(got, bruteRange(boxes, range)) << i;
    Vec2f q{u(rng), u(rng)};
    if (i % 4 == 0) q = boxes[rng() % boxes.size()].min;  // on an item
    if (i % 6 == 0) q = {std::round(q.x * 16) / 16, std::round(q.y * 32) / 32};
    if (i % 97 == 0) q.x = kNan;
    ASSERT_EQ(tree.nearest(q), bruteNearest(boxes, q)) << i;
  }
}

// Every item inside its node's cell; a node's own items fit in no child; the children's ranges
// follow the own items in quadrant order; a leaf over max_items is at max_depth or unsplittable.
void expectInvariants(const Quadtree& tree, std::span<const Box2> boxes, const QuadtreeOptions& o) {
  if (tree.nodes().empty()) return;
  struct Entry {
    uint32_t node, depth;
    Box2 cell;
  };
  std::vector<Entry> stack{{0, 0, tree.bounds()}};
  size_t seen = 0;
  while (!stack.empty()) {
    const Entry e = stack.back();
    stack.pop_back();
    const Quadtree::Node& n = tree.nodes()[e.node];
    ASSERT_LE(e.depth, o.max_depth);
    for (uint32_t k = n.first; k < n.first + n.total; ++k)
      ASSERT_TRUE(e.cell.contains(boxes[tree.items()[k]]));
    seen += n.own;
    if (n.isLeaf()) {
      ASSERT_EQ(n.own, n.total);
      if (n.total > o.max_items && e.depth < o.max_depth) {
        // Unsplittable: the cell has no interior, or nothing fits in a child.
        for (uint32_t q = 0; q < 4; ++q)
          for (uint32_t k = n.first; k < n.first + n.total; ++k) {
            const Box2 c = Quadtree::childCell(e.cell, q);
            if (c.min.x < c.max.x && c.min.y < c.max.y) {
              ASSERT_FALSE(c.contains(boxes[tree.items()[k]]));
            }
          }
      }
      continue;
    }
    uint32_t at = n.first + n.own;
    for (uint32_t q = 0; q < 4; ++q) {
      const Box2 c = Quadtree::childCell(e.cell, q);
      for (uint32_t k = n.first; k < n.first + n.own; ++k)
        ASSERT_FALSE(c.contains(boxes[tree.items()[k]]));
      const Quadtree::Node& ch = tree.nodes()[n.child + q];
      ASSERT_EQ(ch.first, at);
      at += ch.total;
      stack.push_back({n.child + q, e.depth + 1, c});
    }
    ASSERT_EQ(at, n.first + n.total);
  }
  size_t stored = 0;
  for (const Box2& b : boxes) stored += storable(b);
  EXPECT_EQ(seen, stored);
  EXPECT_EQ(tree.items().size(), stored);
}

TEST(Quadtree, HandBuiltPointTree) {
  // Root [0, 4]² (centre (2, 2)); max_items 1:
  //   y
  //   4 .   .   .   .   1      quadrant 0 [0,2]²: points 0 (0,0) and 2 (1,1) → split at (1,1):
  //   2 .   .   +   .   .        both fit its quadrant 0 [0,1]² (a point on a line goes to the
  //   1 .   2   .   3   .        lower-numbered child) → split at (0.5, 0.5): 0 | 2.
  //   0 0   .   .   .   .      quadrant 1 [2,4]×[0,2]: point 3; quadrant 3: point 1.
  //     0   1   2   3   4  x
  const std::vector<Vec2f> points{{0, 0}, {4, 4}, {1, 1}, {3, 1}};
  const Quadtree tree = Quadtree::build(points, {1, 16}).value();
  EXPECT_EQ(tree.bounds(), (Box2{{0, 0}, {4, 4}}));
  ASSERT_EQ(tree.nodes().size(), 13u);
  const auto node = [&](uint32_t i, uint32_t child, uint32_t first, uint32_t own, uint32_t total) {
    EXPECT_EQ(tree.nodes()[i].child, child) << i;
    EXPECT_EQ(tree.nodes()[i].first, first) << i;
    EXPECT_EQ(tree.nodes()[i].own, own) << i;
    EXPECT_EQ(tree.nodes()[i].total, total) << i;
  };
  node(0, 1, 0, 0, 4);
  node(1, 5, 0, 0, 2);
  node(2, 0, 2, 1, 1);
  node(3, 0, 3, 0, 0);
  node(4, 0, 3, 1, 1);
  node(5, 9, 0, 0, 2);
  node(9, 0, 0, 1, 1);
  node(12, 0, 1, 1, 1);
  EXPECT_EQ(std::vector<uint32_t>(tree.items().begin(), tree.items().end()),
            (std::vector<uint32_t>{0, 2, 3, 1}));
  EXPECT_EQ(tree.depth(), 3u);
  EXPECT_EQ(tree.inRange({{0.5f, 0.5f}, {3, 1}}), (std::vector<uint32_t>{2, 3}));
  EXPECT_EQ(tree.nearest({2.9f, 3}),
            (QuadtreeNearest{1, distanceSquared(Box2::fromPoint({4, 4}), {2.9f, 3})}));
  EXPECT_EQ(tree.nearest({2, 1})->index, 2u);  // equidistant from 2 and 3: the smaller index
}

TEST(Quadtree, StraddlingBoxesStayInTheCellTheyStraddle) {
  // In the root [0, 4]², box 0 crosses x = 2 and stays at the root; boxes 1, 2 go down.
  const std::vector<Box2> boxes{{{1.5f, 0}, {2.5f, 1}}, {{0, 0}, {0.5f, 0.5f}}, {{3, 3}, {4, 4}}};
  const Quadtree tree = Quadtree::build(boxes, {1, 16}).value();
  EXPECT_EQ(tree.nodes()[0].own, 1u);
  EXPECT_EQ(tree.items()[0], 0u);
  expectInvariants(tree, boxes, {1, 16});
  EXPECT_EQ(tree.inRange({{2.4f, 0.9f}, {3, 3}}), (std::vector<uint32_t>{0, 2}));
  EXPECT_EQ(tree.nearest({2, 2})->index, 0u);
}

TEST(Quadtree, PointQueriesEqualBruteForce) {
  uint32_t seed = 70;
  for (const auto& [name, points] : pointSets()) {
    const std::vector<Box2> boxes = pointBoxes(points);
    for (const QuadtreeOptions& o : {QuadtreeOptions{}, QuadtreeOptions{1, kQuadtreeMaxDepth}}) {
      SCOPED_TRACE(name + " max_items " + std::to_string(o.max_items));
      const Quadtree tree = Quadtree::build(points, o).value();
      expectInvariants(tree, boxes, o);
      expectQueriesMatch(tree, boxes, ++seed, 3000);
    }
  }
}

TEST(Quadtree, BoxQueriesEqualBruteForce) {
  const std::vector<Box2> boxes = randomBoxes(80, 4000);
  for (const QuadtreeOptions& o : {QuadtreeOptions{}, QuadtreeOptions{2, 10}}) {
    const Quadtree tree = Quadtree::build(boxes, o).value();
    size_t skipped = 0;
    for (const Box2& b : boxes) skipped += !storable(b);
    EXPECT_EQ(tree.skippedCount(), skipped);
    EXPECT_GT(skipped, 70u);
    expectInvariants(tree, boxes, o);
    expectQueriesMatch(tree, boxes, 81 + o.max_items, 5000);
  }
}

TEST(Quadtree, CoincidentPointsNeverRecursePastTheDepthLimit) {
  // All at one point: the root square has no interior, one leaf.
  const Quadtree one = Quadtree::build(std::vector<Vec2f>(10000, Vec2f{1, 1})).value();
  EXPECT_EQ(one.nodes().size(), 1u);
  // A coincident cluster beside one other point: split down to max_depth, one chain.
  std::vector<Vec2f> points(1000, Vec2f{0, 0});
  points.push_back({1, 1});
  for (uint32_t depth : {0u, 5u, kQuadtreeMaxDepth}) {
    const Quadtree tree = Quadtree::build(points, {8, depth}).value();
    EXPECT_EQ(tree.depth(), depth);
    EXPECT_EQ(tree.nodes().size(), 1 + 4 * size_t(depth));
    EXPECT_EQ(tree.inRange(Box2::fromPoint({0, 0})).size(), 1000u);
    EXPECT_EQ(tree.nearest({0.1f, 0}), (QuadtreeNearest{0, 0.1f * 0.1f}));
  }
}

TEST(Quadtree, EmptyInputsAndErrors) {
  const Quadtree empty = Quadtree::build(std::span<const Vec2f>{}).value();
  EXPECT_TRUE(empty.inRange({{-kInf, -kInf}, {kInf, kInf}}).empty());
  EXPECT_FALSE(empty.nearest({0, 0}));
  const Quadtree nan = Quadtree::build(std::vector<Vec2f>{{kNan, 0}, {0, kInf}}).value();
  EXPECT_EQ(nan.skippedCount(), 2u);
  EXPECT_FALSE(nan.nearest({0, 0}));
  const std::vector<Vec2f> p{{0, 0}};
  EXPECT_EQ(Quadtree::build(p, {0, 4}).error(), "quadtree: max_items must be ≥ 1, got 0");
  EXPECT_EQ(Quadtree::build(p, {1, 25}).error(), "quadtree: max_depth 25 is above the limit 24");
}

}  // namespace
}  // namespace tessera
