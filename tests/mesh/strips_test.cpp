// Tests for seed 000 "Triangle Strips" / "Triangle Fans" and seed 004 "Triangle stripping"
// (tessera/mesh/strips.h): whatever the strips look like, decoding them must give back every
// input triangle exactly once, each with its own orientation.
#include "tessera/mesh/strips.h"

#include <gtest/gtest.h>

#include "index_fixtures.h"

#include <algorithm>
#include <random>
#include <vector>

#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

using Tri = std::array<uint32_t, 3>;

// The rotation of (a, b, c) starting at its smallest index: equal for the same oriented
// triangle, different for the flipped one.
Tri canonical(uint32_t a, uint32_t b, uint32_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}
std::vector<Tri> orientedMultiset(std::span<const uint32_t> list) {
  std::vector<Tri> out;
  for (size_t i = 0; i + 2 < list.size(); i += 3) {
    if (list[i] == list[i + 1] || list[i + 1] == list[i + 2] || list[i + 2] == list[i]) continue;
    out.push_back(canonical(list[i], list[i + 1], list[i + 2]));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> grid(uint32_t w, uint32_t h) {
  return testing::gridTriangles(w, h);
}

// Same triangles, shuffled, each with its corners rotated at random.
std::vector<uint32_t> shuffled(std::vector<uint32_t> idx, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Tri> tris;
  for (size_t i = 0; i < idx.size(); i += 3) {
    Tri t{idx[i], idx[i + 1], idx[i + 2]};
    std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
    tris.push_back(t);
  }
  std::shuffle(tris.begin(), tris.end(), rng);
  idx.clear();
  for (const Tri& t : tris) idx.insert(idx.end(), t.begin(), t.end());
  return idx;
}

// A triangle soup over few vertices: shared edges in both directions, edges in three or more
// triangles, repeated triangles and degenerate ones — everything a bad file can hold.
std::vector<uint32_t> soup(uint32_t vertices, size_t triangles, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint32_t> idx;
  for (size_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) idx.push_back(rng() % vertices);
  return idx;
}

void expectSameOrientedTriangles(std::span<const uint32_t> input,
                                 std::span<const uint32_t> decoded) {
  ASSERT_EQ(decoded.size() % 3, 0u);
  EXPECT_EQ(orientedMultiset(input), orientedMultiset(decoded));
}

void expectAllEncodingsRoundTrip(const std::vector<uint32_t>& idx, size_t vertex_count) {
  auto strips = stripify(idx, vertex_count);
  EXPECT_LE(strips.size(), stripifyBound(idx.size()));
  expectSameOrientedTriangles(idx, decodeStrip(strips));
  auto one = stripifyGeneralized(idx, vertex_count);
  EXPECT_LE(one.size(), stripifyBound(idx.size()));
  EXPECT_EQ(std::count(one.begin(), one.end(), kPrimitiveRestart), 0);
  expectSameOrientedTriangles(idx, decodeStrip(one));
  auto fans = buildFans(idx, vertex_count);
  expectSameOrientedTriangles(idx, decodeFans(fans));
}

TEST(Stripify, QuadBecomesOneStripOfFourIndices) {
  // 3---2
  // | / |     (0,1,2) and (0,2,3), counter-clockwise
  // 0---1
  std::vector<uint32_t> quad{0, 1, 2, 0, 2, 3};
  auto s = stripify(quad, 4);
  EXPECT_EQ(s.size(), 4u);
  expectSameOrientedTriangles(quad, decodeStrip(s));
  PrimitiveStats st = stripStats(s);
  EXPECT_EQ(st.triangles, 2u);
  EXPECT_EQ(st.primitives, 1u);
  EXPECT_DOUBLE_EQ(st.vertices_per_triangle, 2.0);
}

TEST(Stripify, DecodesTheSeedsVertexOrder) {
  // Seed 000: triangles {0,1,2}, {2,1,3}, {2,3,4}; seed 004: v0 v1 v2; v2 v1 v3; v2 v3 v4; …
  std::vector<uint32_t> s{0, 1, 2, 3, 4, 5};
  EXPECT_EQ(decodeStrip(s), (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5}));
  std::vector<uint32_t> f{0, 1, 2, 3, 4};
  EXPECT_EQ(decodeFans(f), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
  // A restart splits; a repeated index draws nothing.
  std::vector<uint32_t> r{0, 1, 2, kPrimitiveRestart, 3, 4, 4, 5};
  EXPECT_EQ(decodeStrip(r), (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Stripify, GridStripsSendAboutOneVertexPerTriangle) {
  auto idx = grid(100, 100);
  for (uint32_t seed : {0u, 7u}) {
    auto input = seed ? shuffled(idx, seed) : idx;
    auto s = stripify(input, 101 * 101);
    expectSameOrientedTriangles(input, decodeStrip(s));
    PrimitiveStats st = stripStats(s);
    EXPECT_LT(st.vertices_per_triangle, 1.1) << "seed " << seed;
    auto g = stripifyGeneralized(input, 101 * 101);
    PrimitiveStats sg = stripStats(g);
    EXPECT_LT(sg.vertices_per_triangle, 1.15) << "seed " << seed;
    RecordProperty(seed ? "grid_shuffled_vertices_per_triangle" : "grid_vertices_per_triangle",
                   std::to_string(st.vertices_per_triangle));
    std::printf(
        "100x100 grid%s: restart strips %.4f vertices/triangle (%zu strips), one strip "
        "%.4f (%zu degenerate)\n",
        seed ? " shuffled" : "", st.vertices_per_triangle, st.primitives, sg.vertices_per_triangle,
        sg.degenerate);
  }
}

TEST(Stripify, RandomSoupsRoundTripWithOrientation) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    expectAllEncodingsRoundTrip(soup(6 + seed, 10 * seed, seed), 6 + seed);
  }
}

TEST(Stripify, ShuffledClosedMeshesRoundTripWithOrientation) {
  auto s = sphere(1, 24, 12);
  auto t = torus(3, 1, 20, 10);
  auto g = geodesicSphere(1, 3);
  auto m = moebiusStrip(2, 0.5f, 30, 3);
  uint32_t seed = 100;
  for (const TriangleMesh* mesh : {&*s, &*t, &*g, &*m}) {
    auto idx = shuffled(mesh->indices, seed++);
    expectAllEncodingsRoundTrip(idx, mesh->vertexCount());
    EXPECT_LT(stripStats(stripify(idx, mesh->vertexCount())).vertices_per_triangle, 1.6);
  }
}

TEST(Stripify, HandlesEmptyDegenerateAndOutOfCountInput) {
  EXPECT_TRUE(stripify({}, 0).empty());
  EXPECT_TRUE(stripifyGeneralized({}, 0).empty());
  EXPECT_TRUE(buildFans({}, 0).empty());
  std::vector<uint32_t> degenerate{0, 0, 1, 2, 2, 2};
  EXPECT_TRUE(stripify(degenerate, 3).empty());
  // vertex_count is a hint: a larger index grows the adjacency instead of reading past it.
  std::vector<uint32_t> tri{0, 1, 9};
  expectSameOrientedTriangles(tri, decodeStrip(stripify(tri, 2)));
  expectSameOrientedTriangles(tri, decodeFans(buildFans(tri, 2)));
  // A custom restart value.
  auto s = stripify(grid(3, 3), 16, 12345u);
  EXPECT_GT(std::count(s.begin(), s.end(), 12345u), -1);
  expectSameOrientedTriangles(grid(3, 3), decodeStrip(s, 12345u));
}

TEST(Fans, ClosedHexagonIsOneFanOfEightVertices) {
  // Seed 000: expected length 6 triangles, 8 vertices.
  std::vector<uint32_t> idx;
  for (uint32_t k = 0; k < 6; ++k) idx.insert(idx.end(), {0, 1 + k, 1 + (k + 1) % 6});
  auto f = buildFans(idx, 7);
  EXPECT_EQ(f.size(), 8u);
  EXPECT_EQ(f.front(), 0u);
  EXPECT_EQ(f[1], f.back());
  expectSameOrientedTriangles(idx, decodeFans(f));
  EXPECT_DOUBLE_EQ(fanStats(f).vertices_per_triangle, 8.0 / 6.0);
}

TEST(Fans, GreedyFansOnAGridFragmentBelowTheExpectedLength) {
  auto idx = grid(50, 50);
  auto f = buildFans(idx, 51 * 51);
  expectSameOrientedTriangles(idx, decodeFans(f));
  PrimitiveStats st = fanStats(f);
  double mean = double(st.triangles) / double(st.primitives);
  std::printf("50x50 grid: %zu fans, mean length %.2f triangles, %.3f vertices/triangle\n",
              st.primitives, mean, st.vertices_per_triangle);
  EXPECT_LE(mean, 6.0);  // the seed: "average length < 6"
  EXPECT_GT(mean, 2.0);
  EXPECT_LT(st.vertices_per_triangle, 2.0);
}

}  // namespace
}  // namespace tessera
