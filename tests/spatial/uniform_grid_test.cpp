// Uniform grid (src/tessera/spatial/uniform_grid.cpp): the resolution follows the density
// target with near-cubic cells and stays within the cell and reference caps for any input; the
// compressed cell lists hold exactly the items whose grown boxes reach each cell; box queries,
// closest and any hit (3D-DDA) equal the brute force over every item exactly (triangle, t, u, v)
// on thousands of random boxes and rays over the scenes of octree_test.cpp (random soups,
// generated meshes, a lattice on cell boundaries, coincident, zero-area, duplicated and
// non-finite triangles, one triangle over everything; axis-parallel rays, rays inside cells and
// on the surface); errors.
#include "tessera/spatial/uniform_grid.h"

#include <gtest/gtest.h>

#include "spatial_fixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

// The scenes and random queries below are those of octree_test.cpp (one copy per test program
// unit, as tests/spatial has no shared fixture header yet).

using namespace spatial_test;  // tests/spatial/spatial_fixtures.h

std::vector<Aabb> smallBoxes(uint32_t seed, int n, const Vec3f& scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Aabb> boxes;
  for (int i = 0; i < n; ++i) {
    const Vec3f c = Vec3f{u(rng), u(rng), u(rng)} * scale;
    boxes.push_back({c, c + Vec3f{1e-3f, 1e-3f, 1e-3f} * scale});
  }
  return boxes;
}

uint64_t cells(const UniformGrid& g) {
  const Vec3i d = g.resolution();
  return uint64_t(d.x) * uint64_t(d.y) * uint64_t(d.z);
}

// The compressed rows: offsets ascend, every list ascends, and item i is in exactly the cells
// of its grown box's index range.
void expectCellsExact(const UniformGrid& g) {
  const Vec3i d = g.resolution();
  ASSERT_EQ(g.cellOffsets().size(), cells(g) + 1);
  ASSERT_EQ(g.cellOffsets().back(), g.cellItems().size());
  std::vector<std::vector<uint32_t>> expected(cells(g));
  for (size_t id = 0; id < g.itemBoxes().size(); ++id) {
    const Aabb& b = g.itemBoxes()[id];
    if (!isStorable(b)) continue;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = g.cellCoordinate(b.min[a] - g.buildPad(), a);
      hi[a] = g.cellCoordinate(b.max[a] + g.buildPad(), a);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x)
          expected[size_t(x) + size_t(d.x) * (size_t(y) + size_t(d.y) * size_t(z))].push_back(
              uint32_t(id));
  }
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        const std::span<const uint32_t> c = g.cell(x, y, z);
        ASSERT_EQ(std::vector<uint32_t>(c.begin(), c.end()),
                  expected[size_t(x) + size_t(d.x) * (size_t(y) + size_t(d.y) * size_t(z))]);
      }
}

TEST(UniformGrid, ResolutionFollowsTheDensityWithNearCubicCells) {
  // 1000 items in the unit cube, 2 per cell: 500 cells of side ∛(1/500) → 8 × 8 × 8.
  const UniformGrid cube = UniformGrid::build(smallBoxes(1, 1000, {1, 1, 1})).value();
  EXPECT_EQ(cube.resolution(), (Vec3i{8, 8, 8}));
  // Elongated 100 × 1 × 1: side ∛(100/500) ≈ 0.585 → 171 × 2 × 2 (the box is 100.1 long).
  const UniformGrid rod = UniformGrid::build(smallBoxes(2, 1000, {100, 1, 1})).value();
  EXPECT_EQ(rod.resolution().y, 2);
  EXPECT_EQ(rod.resolution().z, 2);
  EXPECT_NEAR(rod.resolution().x, 171, 1);
  // Flat (z = 0): the target is shared by x and y; a line: all on one axis.
  std::vector<Aabb> flat = smallBoxes(3, 1000, {1, 1, 1}), line = flat;
  for (Aabb& b : flat) b.min.z = b.max.z = 0;
  for (Aabb& b : line) b.min.y = b.max.y = b.min.z = b.max.z = 0;
  const UniformGrid f = UniformGrid::build(flat).value(), l = UniformGrid::build(line).value();
  EXPECT_EQ(f.resolution(), (Vec3i{22, 22, 1}));
  EXPECT_EQ(l.resolution(), (Vec3i{500, 1, 1}));
  // Coincident items: one cell.
  const UniformGrid one = UniformGrid::build(coincident(300)).value();
  EXPECT_EQ(one.resolution(), (Vec3i{1, 1, 1}));
  EXPECT_EQ(one.cell(0, 0, 0).size(), 300u);
  for (const UniformGrid* g : {&cube, &rod, &f, &l, &one}) expectCellsExact(*g);
}

TEST(UniformGrid, CellAndReferenceCapsHoldForAnyInput) {
  // A cell cap below the density target.
  UniformGridOptions capped;
  capped.max_cells = 64;
  const UniformGrid g = UniformGrid::build(smallBoxes(4, 5000, {1, 1, 1}), capped).value();
  EXPECT_LE(cells(g), 64u);
  expectCellsExact(g);
  // Big boxes over everything: each would be in every cell of a fine grid; the reference cap
  // coarsens the grid instead.
  std::vector<Aabb> boxes = smallBoxes(5, 4000, {1, 1, 1});
  for (int i = 0; i < 400; ++i) boxes.push_back({{0, 0, 0}, {1, 1, 1}});
  for (float dup : {1.0f, 2.0f, 8.0f}) {
    UniformGridOptions o;
    o.max_duplication = dup;
    const UniformGrid big = UniformGrid::build(boxes, o).value();
    EXPECT_LE(double(big.cellItems().size()), dup * double(boxes.size()) + 0.5) << dup;
    expectCellsExact(big);
  }
}

TEST(UniformGrid, CellListsHoldExactlyTheItemsReachingThem) {
  for (const auto& [name, mesh] : scenes()) {
    const UniformGrid g = UniformGrid::build(mesh).value();
    SCOPED_TRACE(name);
    expectCellsExact(g);
    const MeshItems items = itemsOf(mesh);
    size_t stored = 0;
    for (const Aabb& b : items.boxes) stored += isStorable(b);
    EXPECT_EQ(g.skippedCount(), items.boxes.size() - stored);
    EXPECT_LE(double(g.cellItems().size()), 8.0 * double(stored) + 0.5);
  }
}

TEST(UniformGrid, BoxQueriesEqualBruteForce) {
  uint32_t seed = 500;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (float density : {2.0f, 0.25f}) {
      UniformGridOptions o;
      o.items_per_cell = density;
      const UniformGrid g = UniformGrid::build(mesh, o).value();
      expectBoxesMatch(g, items.boxes, items, name, ++seed, 2000);
    }
  }
}

TEST(UniformGrid, ClosestAndAnyHitEqualBruteForce) {
  uint32_t seed = 600;
  for (const auto& [name, mesh] : scenes()) {
    const MeshItems items = itemsOf(mesh);
    for (float density : {2.0f, 0.25f, 16.0f}) {
      UniformGridOptions o;
      o.items_per_cell = density;
      const UniformGrid g = UniformGrid::build(mesh, o).value();
      const int hits = expectRaysMatch(g, items, name, ++seed, 3000);
      if (name != "coincident" && name != "nonfinite") {
        EXPECT_GT(hits, 300) << name;
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(UniformGrid, HugeCoordinatesKeepTheBuildFiniteAndTheAnswersExact) {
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
  const UniformGrid s = UniformGrid::build(m).value();
  expectBoxesMatch(s, items.boxes, items, "huge", 94, 1000);
  expectRaysMatch(s, items, "huge", 95, 1000);
}

TEST(UniformGrid, BoxesOfAnyKindEqualBruteForce) {
  std::mt19937 rng(71);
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
  const UniformGrid g = UniformGrid::build(boxes).value();
  EXPECT_FALSE(g.hasTriangles());
  EXPECT_GT(g.skippedCount(), 90u);
  expectCellsExact(g);
  MeshItems items;  // randomBox draws item boxes from here
  items.boxes = boxes;
  expectBoxesMatch(g, boxes, items, "generic", 72, 5000);
}

TEST(UniformGrid, LongAxisParallelWalksThroughAFineGrid) {
  // 200 × 200 × 1 lattice-aligned cells, rays along the rows and diagonals through cell corners:
  // the DDA steps one axis at a time at ties and never stops early.
  TriangleMesh m;
  const int n = 200;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if ((i * 31 + j * 17) % 23 != 0) continue;
      const uint32_t b = uint32_t(m.positions.size());
      const float x = float(i), y = float(j);
      m.positions.push_back({x, y, 0});
      m.positions.push_back({x + 1, y, 0.5f});
      m.positions.push_back({x, y + 1, 1});
      m.addTriangle(b, b + 1, b + 2);
    }
  UniformGridOptions o;
  o.items_per_cell = 0.05f;
  const UniformGrid g = UniformGrid::build(m, o).value();
  EXPECT_GE(g.resolution().x, 100);
  const MeshItems items = itemsOf(m);
  for (int k = 0; k < 2000; ++k) {
    const float c = float(k % n) + (k % 3 == 0 ? 0.0f : 0.5f), z = float(k % 5) / 4;
    const Ray ray = k % 4 == 0   ? Ray{{-1, c, z}, {1, 0, 0}}
                    : k % 4 == 1 ? Ray{{c, float(n) + 1, z}, {0, -1, 0}}
                    : k % 4 == 2 ? Ray{{-1, c - 1, z}, {1, 1, 0}}
                                 : Ray{{c, -1, -1}, {0.25f, 1, 0.01f}};
    ASSERT_EQ(g.closestHit(ray), closestHitBruteForce(items.triangles, ray)) << k;
    ASSERT_EQ(g.anyHit(ray), anyHitBruteForce(items.triangles, ray)) << k;
  }
}

TEST(UniformGrid, EmptyInputsDegenerateRaysAndErrors) {
  const Ray ray{{0, 0, -5}, {0, 0, 1}};
  const UniformGrid empty = UniformGrid::build(TriangleMesh{}).value();
  EXPECT_EQ(empty.cellCount(), 0u);
  EXPECT_FALSE(empty.closestHit(ray));
  EXPECT_FALSE(empty.anyHit(ray));
  EXPECT_TRUE(empty.overlapping({{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}}).empty());

  const UniformGrid g = UniformGrid::build(*sphere(1, 16, 8)).value();
  const Vec3f o{0, 0, -3};
  EXPECT_TRUE(g.closestHit({o, {0, 0, 1}}));
  EXPECT_FALSE(g.closestHit({o, {0, 0, 0}}));
  EXPECT_FALSE(g.closestHit({{kNan, 0, -3}, {0, 0, 1}}));
  EXPECT_FALSE(g.closestHit({o, {0, 0, 1}}, -1));
  EXPECT_FALSE(g.closestHit({o, {0, 0, 1}}, kNan));
  EXPECT_FALSE(g.closestHit({o, {0, 0, 1}}, 1.9f));
  EXPECT_TRUE(g.anyHit({o, {0, 0, 1}}, 2.1f));
  EXPECT_TRUE(g.overlapping(Aabb{}).empty());
  EXPECT_TRUE(g.overlapping({{kNan, 0, 0}, {1, 1, 1}}).empty());

  TriangleMesh bad;
  bad.positions = {{0, 0, 0}};
  bad.addTriangle(0, 0, 1);
  EXPECT_EQ(UniformGrid::build(bad).error(),
            "uniform grid: triangle 0 uses vertex 1, the mesh has 1 vertices");
  const std::vector<Aabb> boxes{{{0, 0, 0}, {1, 1, 1}}};
  UniformGridOptions opt;
  opt.items_per_cell = 0;
  EXPECT_EQ(UniformGrid::build(boxes, opt).error(),
            "uniform grid: items_per_cell must be positive and finite, got 0");
  opt = {};
  opt.max_cells = 0;
  EXPECT_EQ(UniformGrid::build(boxes, opt).error(), "uniform grid: max_cells must be ≥ 1, got 0");
  opt = {};
  opt.max_duplication = 0.5f;
  EXPECT_EQ(UniformGrid::build(boxes, opt).error(),
            "uniform grid: max_duplication must be ≥ 1, got 0.5");
}

}  // namespace
}  // namespace tessera
