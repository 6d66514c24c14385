// Tests for the vertex cache optimizer (Forsyth 2006) and simulator, seed 004 "Triangle
// stripping" (tessera/mesh/vertex_cache.h).
#include "tessera/mesh/vertex_cache.h"

#include <gtest/gtest.h>

#include "index_fixtures.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <vector>

#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

using Tri = std::array<uint32_t, 3>;

std::vector<Tri> exactTriangles(std::span<const uint32_t> idx) {
  std::vector<Tri> t;
  for (size_t i = 0; i + 2 < idx.size(); i += 3) t.push_back({idx[i], idx[i + 1], idx[i + 2]});
  std::sort(t.begin(), t.end());
  return t;
}

std::vector<uint32_t> grid(uint32_t w, uint32_t h) {
  return testing::gridTriangles(w, h);
}

std::vector<uint32_t> shuffledTriangles(std::vector<uint32_t> idx, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Tri> tris;
  for (size_t i = 0; i < idx.size(); i += 3) tris.push_back({idx[i], idx[i + 1], idx[i + 2]});
  std::shuffle(tris.begin(), tris.end(), rng);
  idx.clear();
  for (const Tri& t : tris) idx.insert(idx.end(), t.begin(), t.end());
  return idx;
}

TEST(CacheSimulation, MatchesHandCountedFifoAndLruMisses) {
  // Cache of 3. (0,1,2): three misses. (0,3,4): 0 hits; 3 and 4 miss — FIFO evicts 0 and 1
  // (the oldest inserted, though 0 was just used), LRU evicts 1 and 2. (0,2,5): FIFO (cache
  // 2,3,4) misses all three; LRU (cache 4,3,0) hits 0 and misses 2 and 5.
  std::vector<uint32_t> idx{0, 1, 2, 0, 3, 4, 0, 2, 5};
  VertexCacheStats fifo = simulateVertexCache(idx, 6, 3, CachePolicy::kFifo);
  EXPECT_EQ(fifo.misses, 8u);
  EXPECT_EQ(fifo.triangles, 3u);
  EXPECT_EQ(fifo.vertices, 6u);
  EXPECT_DOUBLE_EQ(fifo.acmr, 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(fifo.atvr, 8.0 / 6.0);
  VertexCacheStats lru = simulateVertexCache(idx, 6, 3, CachePolicy::kLru);
  EXPECT_EQ(lru.misses, 7u);
  EXPECT_DOUBLE_EQ(lru.acmr, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(lru.atvr, 7.0 / 6.0);

  // Two triangles over a shared edge reuse two vertices; without a cache all six miss.
  std::vector<uint32_t> quad{0, 1, 2, 2, 1, 3};
  EXPECT_EQ(simulateVertexCache(quad, 4, 3).misses, 4u);
  EXPECT_EQ(simulateVertexCache(quad, 4, 0).misses, 6u);
  EXPECT_DOUBLE_EQ(simulateVertexCache(quad, 4, 16).atvr, 1.0);
}

TEST(VertexCache, OutputIsAPermutationOfTheInputTriangles) {
  std::mt19937 rng(4242);
  for (int round = 0; round < 10; ++round) {
    // Shuffled grids and soups with repeated, degenerate and non-manifold triangles.
    std::vector<uint32_t> idx;
    size_t nv;
    if (round % 2 == 0) {
      idx = shuffledTriangles(grid(8 + round, 5), round);
      nv = size_t(9 + round) * 6;
    } else {
      nv = 5 + round;
      for (int i = 0; i < 30 * round; ++i) idx.push_back(rng() % nv);
    }
    std::vector<uint32_t> out(idx.size()), order(idx.size() / 3);
    optimizeVertexCacheInto(out, idx, nv, {}, order);
    EXPECT_EQ(exactTriangles(out), exactTriangles(idx));  // same corners, same winding
    std::vector<uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<uint32_t> iota(order.size());
    std::iota(iota.begin(), iota.end(), 0u);
    EXPECT_EQ(sorted, iota);
    for (size_t t = 0; t < order.size(); ++t)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(out[3 * t + k], idx[3 * order[t] + k]);
  }
}

TEST(VertexCache, InPlaceGivesTheSameOrder) {
  auto idx = shuffledTriangles(grid(20, 20), 3);
  auto expected = optimizeVertexCache(idx, 441);
  optimizeVertexCacheInto(idx, idx, 441);
  EXPECT_EQ(idx, expected);
}

TEST(VertexCache, NeverWorseThanTheInputOrder) {
  auto s = sphere(1, 64, 32);
  auto t = torus(3, 1, 64, 24);
  auto g = geodesicSphere(1, 4);
  std::vector<std::pair<std::vector<uint32_t>, size_t>> meshes = {
      {shuffledTriangles(grid(60, 40), 1), 61 * 41},
      {grid(60, 40), 61 * 41},
      {shuffledTriangles(s->indices, 2), s->vertexCount()},
      {shuffledTriangles(t->indices, 3), t->vertexCount()},
      {g->indices, g->vertexCount()},
  };
  for (const auto& [idx, nv] : meshes) {
    for (const ForsythParams& params : {ForsythParams{}, ForsythParams::original()}) {
      auto out = optimizeVertexCache(idx, nv, params);
      for (unsigned size : {16u, 32u}) {
        for (CachePolicy policy : {CachePolicy::kFifo, CachePolicy::kLru}) {
          double before = simulateVertexCache(idx, nv, size, policy).acmr;
          double after = simulateVertexCache(out, nv, size, policy).acmr;
          EXPECT_LE(after, before) << "cache " << size;
        }
      }
    }
  }
}

TEST(VertexCache, ShuffledGridAcmrDropsWellBelowOne) {
  auto idx = shuffledTriangles(grid(100, 100), 99);
  const size_t nv = 101 * 101;
  VertexCacheStats before = simulateVertexCache(idx, nv, 16);
  auto out = optimizeVertexCache(idx, nv);
  VertexCacheStats fifo16 = simulateVertexCache(out, nv, 16);
  VertexCacheStats fifo32 = simulateVertexCache(out, nv, 32);
  VertexCacheStats lru32 = simulateVertexCache(out, nv, 32, CachePolicy::kLru);
  std::printf(
      "100x100 grid, shuffled: ACMR %.3f -> FIFO16 %.3f (ATVR %.3f), FIFO32 %.3f, "
      "LRU32 %.3f\n",
      before.acmr, fifo16.acmr, fifo16.atvr, fifo32.acmr, lru32.acmr);
  RecordProperty("acmr_fifo16", std::to_string(fifo16.acmr));
  EXPECT_GT(before.acmr, 2.5);
  EXPECT_LT(fifo16.acmr, 0.75);
  EXPECT_LT(fifo32.acmr, 0.7);
  EXPECT_LT(lru32.acmr, 0.7);
  EXPECT_LT(fifo16.atvr, 1.5);
}

TEST(VertexCache, MeshOverloadCarriesCornerAttributesAlong) {
  auto m = sphere(1, 16, 8);
  ASSERT_TRUE(m);
  TriangleMesh original = *m;
  TriangleMesh mesh = *m;
  mesh.face_colors.resize(mesh.triangleCount());
  for (size_t t = 0; t < mesh.triangleCount(); ++t) mesh.face_colors[t] = {float(t), 0, 0, 1};
  auto order = optimizeVertexCache(mesh);
  ASSERT_EQ(order.size(), mesh.triangleCount());
  for (size_t t = 0; t < order.size(); ++t) {
    EXPECT_EQ(mesh.face_colors[t].x, float(order[t]));
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(mesh.indices[3 * t + k], original.indices[3 * order[t] + k]);
      EXPECT_EQ(mesh.corner_uvs[3 * t + k], original.corner_uvs[3 * order[t] + k]);
    }
  }
}

TEST(VertexFetch, RemapNumbersVerticesInFirstUseOrder) {
  std::vector<uint32_t> idx{5, 2, 7, 2, 7, 0};
  auto remap = vertexFetchRemap(idx, 8);
  EXPECT_EQ(remap, (std::vector<uint32_t>{3, 4, 1, 5, 6, 0, 7, 2}));

  auto g = geodesicSphere(1, 2);
  TriangleMesh mesh = *g;
  mesh.indices = shuffledTriangles(mesh.indices, 5);
  TriangleMesh before = mesh;
  auto r = optimizeVertexFetch(mesh);
  uint32_t next = 0;
  for (uint32_t v : mesh.indices) {
    EXPECT_LE(v, next);
    next = std::max(next, v + 1);
  }
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    EXPECT_EQ(mesh.positions[mesh.indices[i]], before.positions[before.indices[i]]);
    EXPECT_EQ(mesh.normals[mesh.indices[i]], before.normals[before.indices[i]]);
    EXPECT_EQ(r[before.indices[i]], mesh.indices[i]);
  }
}

TEST(VertexCache, EmptyInputIsANoOp) {
  EXPECT_TRUE(optimizeVertexCache(std::span<const uint32_t>{}, 0).empty());
  VertexCacheStats st = simulateVertexCache({}, 0, 16);
  EXPECT_EQ(st.misses, 0u);
  EXPECT_EQ(st.acmr, 0.0);
}

}  // namespace
}  // namespace tessera
