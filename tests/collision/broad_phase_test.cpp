// Sweep and prune (src/tessera/collision/broad_phase.cpp) against the all-pairs box test on
// random scenes (clustered, spread, touching, degenerate and empty boxes), with collision
// filters.
#include "tessera/collision/broad_phase.h"

#include <gtest/gtest.h>

#include <random>

namespace tessera {
namespace {

std::vector<std::pair<uint32_t, uint32_t>> allPairs(std::span<const Aabb> boxes,
                                                    std::span<const CollisionFilter> filters) {
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (uint32_t i = 0; i < boxes.size(); ++i)
    for (uint32_t j = i + 1; j < boxes.size(); ++j) {
      if (boxes[i].isEmpty() || boxes[j].isEmpty() || !boxes[i].overlaps(boxes[j])) continue;
      if (!filters.empty() &&
          !((filters[i].group & filters[j].mask) && (filters[j].group & filters[i].mask)))
        continue;
      out.emplace_back(i, j);
    }
  return out;
}

TEST(SweepAndPrune, EqualsAllPairsOnRandomScenes) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> u(0, 1);
  size_t total = 0;
  for (int scene = 0; scene < 60; ++scene) {
    const int n = 50 + scene * 20;
    const float spread = scene % 3 == 0 ? 5.0f : 30.0f;
    std::vector<Aabb> boxes(n);
    std::vector<CollisionFilter> filters(n);
    for (int i = 0; i < n; ++i) {
      const Vec3f c{spread * u(rng), spread * u(rng), (scene % 4 == 1 ? 0.1f : spread) * u(rng)};
      const Vec3f h{u(rng), u(rng), u(rng)};
      boxes[i] = Aabb{c - h, c + h};
      if (i % 17 == 0) boxes[i] = Aabb{c, c};  // a point
      if (i % 29 == 0) boxes[i] = Aabb{};      // empty
      // Integer corners on a few: exact touching faces.
      if (scene % 5 == 2) {
        const Vec3f q{float(int(c.x)), float(int(c.y)), float(int(c.z))};
        boxes[i] = Aabb{q, q + Vec3f{1, 1, 1}};
      }
      filters[i] = {1u << (i % 3), i % 4 == 0 ? 0x1u : 0xffffffffu};
    }
    ASSERT_EQ(sweepAndPrune(boxes), allPairs(boxes, {})) << "scene " << scene;
    const auto filtered = sweepAndPrune(boxes, filters);
    ASSERT_EQ(filtered, allPairs(boxes, filters)) << "scene " << scene;
    total += filtered.size();
  }
  EXPECT_GT(total, 10000u);
}

TEST(SweepAndPrune, TouchingBoxesPairAndEmptyOnesDoNot) {
  const std::vector<Aabb> boxes{Aabb{{0, 0, 0}, {1, 1, 1}}, Aabb{{1, 0, 0}, {2, 1, 1}},
                                Aabb{{2.5f, 0, 0}, {3, 1, 1}}, Aabb{}};
  const std::vector<std::pair<uint32_t, uint32_t>> want{{0, 1}};
  EXPECT_EQ(sweepAndPrune(boxes), want);
  EXPECT_TRUE(sweepAndPrune({}).empty());
  const std::vector<CollisionFilter> apart{{1, 2}, {1, 2}, {1, 2}, {1, 2}};
  EXPECT_TRUE(sweepAndPrune(boxes, apart).empty());  // group 1 does not collide with 1
}

}  // namespace
}  // namespace tessera
