// Draw-list sorting by state cost — seed 000 "State Sorting", seed 002 §4.
#include "tessera/scene/state_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace tessera {
namespace {

DrawItem item(uint32_t shader, uint32_t texture, uint32_t material, uint32_t mesh, uint32_t payload,
              float depth = 0, bool transparent = false) {
  DrawItem d;
  d.shader = shader;
  d.texture = texture;
  d.material = material;
  d.mesh = mesh;
  d.payload = payload;
  d.depth = depth;
  d.transparent = transparent;
  return d;
}

std::vector<uint32_t> payloads(const std::vector<DrawItem>& items) {
  std::vector<uint32_t> p;
  for (const DrawItem& d : items) p.push_back(d.payload);
  return p;
}

TEST(StateSort, HandExampleCountsBeforeAndAfter) {
  //            shader texture material mesh
  std::vector<DrawItem> items = {item(1, 2, 1, 5, 0), item(0, 1, 1, 5, 1), item(1, 1, 2, 6, 2),
                                 item(0, 2, 1, 5, 3), item(1, 2, 1, 6, 4)};
  StateChangeCount before = countStateChanges(items);
  EXPECT_EQ(before.changes, (std::array<uint32_t, 4>{5, 3, 3, 4}));
  EXPECT_DOUBLE_EQ(before.weighted, 5 * 8 + 3 * 4 + 3 * 2 + 4 * 1);
  sortByState(items);
  EXPECT_EQ(payloads(items), (std::vector<uint32_t>{1, 3, 2, 0, 4}));
  StateChangeCount after = countStateChanges(items);
  EXPECT_EQ(after.changes, (std::array<uint32_t, 4>{2, 4, 3, 4}));
  EXPECT_DOUBLE_EQ(after.weighted, 2 * 8 + 4 * 4 + 3 * 2 + 4 * 1);
  // Mesh most expensive instead: grouped by mesh first.
  StateCosts mesh_first;
  mesh_first.order = {RenderStateKind::kMesh, RenderStateKind::kShader, RenderStateKind::kTexture,
                      RenderStateKind::kMaterial};
  sortByState(items, mesh_first);
  EXPECT_EQ(payloads(items), (std::vector<uint32_t>{1, 3, 0, 2, 4}));
  EXPECT_EQ(countStateChanges(items, mesh_first).changes[int(RenderStateKind::kMesh)], 2u);
}

TEST(StateSort, NoOrderingHasFewerPrimaryChangesBruteForce) {
  std::mt19937 rng(12111);
  double sum_sorted = 0, sum_input = 0;
  for (int trial = 0; trial < 200; ++trial) {
    int n = 2 + static_cast<int>(rng() % 6);  // up to 7 items: 5040 orders
    std::vector<DrawItem> items;
    for (int i = 0; i < n; ++i)
      items.push_back(item(rng() % 3, rng() % 3, rng() % 2, rng() % 4, static_cast<uint32_t>(i)));
    StateCosts costs;
    if (trial % 2) {
      costs.order = {RenderStateKind::kTexture, RenderStateKind::kMesh, RenderStateKind::kShader,
                     RenderStateKind::kMaterial};
      costs.weight = {2, 8, 1, 4};  // by kind: shader, texture, material, mesh
    }
    int primary = static_cast<int>(costs.order[0]);
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    uint32_t best = ~0u;
    do {
      std::vector<DrawItem> order;
      for (int i : perm) order.push_back(items[i]);
      best = std::min(best, countStateChanges(order, costs).changes[primary]);
    } while (std::next_permutation(perm.begin(), perm.end()));
    std::vector<DrawItem> sorted = items;
    sortByState(sorted, costs);
    EXPECT_EQ(countStateChanges(sorted, costs).changes[primary], best) << "trial " << trial;
    // The weighted cost is not minimised exactly (lexicographic grouping is a heuristic below
    // the primary state), but it drops overall.
    sum_sorted += countStateChanges(sorted, costs).weighted;
    sum_input += countStateChanges(items, costs).weighted;
  }
  EXPECT_LT(sum_sorted, 0.9 * sum_input);
}

TEST(StateSort, WideIdsSortLikeNarrowOnes) {
  std::mt19937 rng(5);
  std::vector<DrawItem> narrow, wide;
  for (uint32_t i = 0; i < 500; ++i) {
    DrawItem d = item(rng() % 5, rng() % 7, rng() % 3, rng() % 11, i);
    narrow.push_back(d);
    d.shader = d.shader * 1000003u + 7;  // same order, far beyond 15 bits
    d.mesh = 0xffffffffu - (10 - d.mesh);
    wide.push_back(d);
  }
  sortByState(narrow);
  sortByState(wide);
  EXPECT_EQ(payloads(narrow), payloads(wide));
  EXPECT_EQ(countStateChanges(narrow).changes, countStateChanges(wide).changes);
}

TEST(StateSort, DepthOrdersAreCorrectAndStable) {
  std::vector<DrawItem> items;
  const float depth[] = {5, 1, 3, 1, -2, 3, 0, -0.0f, 8, 1};
  for (uint32_t i = 0; i < 10; ++i) items.push_back(item(0, 0, 0, 0, i, depth[i]));
  std::vector<DrawItem> f = items, b = items;
  sortFrontToBack(f);
  // Ties keep their input order (1, 3, 9 at depth 1; 2, 5 at 3; 6, 7 at ±0).
  EXPECT_EQ(payloads(f), (std::vector<uint32_t>{4, 6, 7, 1, 3, 9, 2, 5, 0, 8}));
  sortBackToFront(b);
  EXPECT_EQ(payloads(b), (std::vector<uint32_t>{8, 0, 2, 5, 1, 3, 9, 6, 7, 4}));
}

TEST(StateSort, OpaqueByStateThenTransparentBackToFront) {
  std::vector<DrawItem> items = {item(2, 0, 0, 0, 0, 4.0f, true), item(1, 0, 0, 0, 1, 9.0f),
                                 item(0, 0, 0, 0, 2, 1.0f),       item(0, 1, 0, 0, 3, 7.0f, true),
                                 item(2, 0, 0, 0, 4, 6.0f, true), item(1, 0, 0, 0, 5, 2.0f),
                                 item(0, 0, 0, 0, 6, 6.0f, true)};
  sortForRendering(items);
  // Opaque 2 (shader 0), 1, 5 (shader 1, stable); transparent far → near: 3 (7), 4 and 6 (6, tie
  // broken by state: shader 0 before 2), 0 (4).
  EXPECT_EQ(payloads(items), (std::vector<uint32_t>{2, 1, 5, 3, 6, 4, 0}));
  EXPECT_LT(stateSortKey(item(7, 0, 0, 0, 0)), stateSortKey(item(0, 0, 0, 0, 0, 1, true)));
  EXPECT_LT(stateSortKey(item(0, 0, 0, 0, 0, 9, true)), stateSortKey(item(0, 0, 0, 0, 0, 1, true)));
}

}  // namespace
}  // namespace tessera
