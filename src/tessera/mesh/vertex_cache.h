// Vertex cache optimisation and simulation — seed 004 "Triangle stripping" (a vertex is shared
// by about 6 triangles; keep lit, projected vertices in a cache and reuse them), after
// Tom Forsyth, "Linear-Speed Vertex Cache Optimisation", 2006
// (https://tomforsyth1000.github.io/papers/fast_vert_cache_opt.html).
//
// Forsyth's greedy: every vertex has a score — high when it sits near the front of a simulated
// LRU cache (the last triangle's three vertices get a flat score L, older positions decay as
// (1 − (pos − 3)/(size − 3))^p) plus a boost s·n^−q for n triangles still to draw around it
// (finish off lonely vertices first, so no islands are left behind); a triangle's score is the
// sum of its three (Forsyth: L = 0.75, p = 1.5, s = 2, q = 0.5, size 32; ForsythParams holds
// the tuned defaults). Each step emits the best-scoring triangle among those touching the cache
// and rescores only the vertices in the cache and their triangles, so the whole pass is linear
// in the triangle count. When no cached vertex has triangles left (a dead end) the next
// triangle is the first not yet drawn in input order, which keeps the pass linear (Forsyth
// scans for the best score instead; dead ends are rare: < 100 on the 50–75k-triangle meshes).
//
// Measures: ACMR = cache misses / triangles (3 for no reuse, about 0.5 is the limit on a regular
// mesh) and ATVR = misses / referenced vertices (1 is ideal), simulated for a FIFO cache (what
// most hardware had: a hit does not refresh an entry) or an LRU cache of a given size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

inline constexpr unsigned kMaxOptimizerCacheSize = 64;

// The constants of Forsyth's score. He gives (32, 0.75, 1.5, 2.0, 0.5) and says to tune them;
// the defaults were tuned here (random then local search) for FIFO caches of 16–32 entries on
// shuffled spheres, grids, a torus and a geodesic sphere of 0.2–0.5M triangles and on CGAL's
// camel, cow, bull, fandisk_large and refined_elephant; the benchmark's meshes were kept out.
// On those (bench/peers/vcache_peer.cpp) the FIFO-16 ACMR relative to meshoptimizer's GA-tuned
// score table went from +1.9…+7.4% with Forsyth's constants to −2.3…+4.1%. Only the shape of
// the score changed, not the algorithm.
struct ForsythParams {
  unsigned cache_size = 22;           // LRU entries the position score models, 4..64
  float last_triangle_score = 0.36f;  // flat score of the last triangle's three vertices
  float cache_decay_power = 2.25f;    // (1 − (pos − 3)/(size − 3))^power for older entries
  float valence_boost_scale = 3.85f;  // scale · (triangles left)^−power
  float valence_boost_power = 0.5f;

  static constexpr ForsythParams original() { return {32, 0.75f, 1.5f, 2.0f, 0.5f}; }
};

// Writes the triangles of `indices` to `destination` (same size; may be the same memory) in
// cache-friendly order: a permutation of the triangles, each with its corners unchanged.
// If `triangle_order` is non-empty it receives, for each output triangle, the input triangle it
// came from. O(T · cache size · valence) time, O(T + V) memory.
void optimizeVertexCacheInto(std::span<uint32_t> destination, std::span<const uint32_t> indices,
                             size_t vertex_count, const ForsythParams& params = {},
                             std::span<uint32_t> triangle_order = {});
std::vector<uint32_t> optimizeVertexCache(std::span<const uint32_t> indices, size_t vertex_count,
                                          const ForsythParams& params = {});
// Reorders a mesh's triangles in place, carrying per-triangle and per-corner attributes along;
// returns the triangle order (output triangle → input triangle).
std::vector<uint32_t> optimizeVertexCache(TriangleMesh& mesh, const ForsythParams& params = {});

enum class CachePolicy { kFifo, kLru };

struct VertexCacheStats {
  size_t triangles = 0;
  size_t vertices = 0;  // distinct vertices referenced
  size_t misses = 0;    // vertex shader invocations
  double acmr = 0;      // misses / triangles
  double atvr = 0;      // misses / vertices
};
// Plays the index buffer through a post-transform cache of `cache_size` entries.
VertexCacheStats simulateVertexCache(std::span<const uint32_t> indices, size_t vertex_count,
                                     unsigned cache_size, CachePolicy policy = CachePolicy::kFifo);

// Vertex fetch order: remap[old] = new numbers vertices in order of first use by `indices`,
// unreferenced vertices last in their old order (a permutation, so nothing is lost).
std::vector<uint32_t> vertexFetchRemap(std::span<const uint32_t> indices, size_t vertex_count);
// Renumbers a mesh's vertices in first-use order (all per-vertex arrays and the indices);
// returns the remap.
std::vector<uint32_t> optimizeVertexFetch(TriangleMesh& mesh);

}  // namespace tessera
