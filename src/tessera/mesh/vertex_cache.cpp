// Vertex cache optimisation — Tom Forsyth, "Linear-Speed Vertex Cache Optimisation", 2006;
// seed 004 "Triangle stripping" (vertex cache). See vertex_cache.h.
#include "tessera/mesh/vertex_cache.h"

#include <algorithm>
#include <cmath>

#include "tessera/core/assert.h"

namespace tessera {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;
constexpr uint32_t kValenceTableSize = 64;

// Forsyth's score as two tables: by cache position and by triangles left.
struct ScoreTables {
  float cache[kMaxOptimizerCacheSize + 1];  // [position + 1]; [0] = not in the cache
  float live[kValenceTableSize];            // [triangles left], [0] unused
  float boost_scale, boost_power;

  explicit ScoreTables(const ForsythParams& p)
      : boost_scale(p.valence_boost_scale), boost_power(p.valence_boost_power) {
    cache[0] = 0;
    for (unsigned pos = 0; pos < kMaxOptimizerCacheSize; ++pos) {
      float s = 0;
      if (pos < 3) {
        // The last triangle's vertices: one flat score, so the next triangle does not favour
        // the vertex that happened to come first.
        s = p.last_triangle_score;
      } else if (pos < p.cache_size) {
        s = std::pow(1.0f - float(pos - 3) / float(p.cache_size - 3), p.cache_decay_power);
      }
      cache[pos + 1] = s;
    }
    live[0] = 0;
    for (uint32_t n = 1; n < kValenceTableSize; ++n) live[n] = valenceBoost(n);
  }
  float valenceBoost(uint32_t n) const { return boost_scale * std::pow(float(n), -boost_power); }
  float score(int position, uint32_t live_triangles) const {
    float boost =
        live_triangles < kValenceTableSize ? live[live_triangles] : valenceBoost(live_triangles);
    return cache[position + 1] + boost;
  }
};

// One record per vertex so a rescore touches one cache line: where its triangle list starts,
// how many of its triangles are still to be drawn (the list's live prefix) and its score.
struct VertexState {
  uint32_t offset;
  uint32_t live;
  float score;
};

uint32_t maxIndexPlusOne(std::span<const uint32_t> indices, size_t vertex_count) {
  uint32_t m = 0;
  for (uint32_t v : indices) m = std::max(m, v);
  return indices.empty() ? uint32_t(vertex_count) : std::max(uint32_t(vertex_count), m + 1);
}

}  // namespace

void optimizeVertexCacheInto(std::span<uint32_t> destination, std::span<const uint32_t> indices,
                             size_t vertex_count, const ForsythParams& params_in,
                             std::span<uint32_t> triangle_order) {
  const size_t nt = indices.size() / 3;
  TESSERA_ASSERT(destination.size() >= 3 * nt, "optimizeVertexCacheInto: destination too small");
  TESSERA_ASSERT(triangle_order.empty() || triangle_order.size() >= nt,
                 "optimizeVertexCacheInto: triangle_order too small");
  if (nt == 0) return;
  ForsythParams params = params_in;
  params.cache_size = std::clamp(params.cache_size, 4u, kMaxOptimizerCacheSize);
  const size_t cache_size = params.cache_size;

  std::vector<uint32_t> copy;
  if (destination.data() < indices.data() + indices.size() &&
      indices.data() < destination.data() + destination.size()) {
    copy.assign(indices.begin(), indices.begin() + 3 * nt);  // in place: read from a copy
    indices = copy;
  }
  const uint32_t* idx = indices.data();
  const size_t nv = maxIndexPlusOne(indices.first(3 * nt), vertex_count);

  // Vertex → triangles, counts → offsets → data. Emitted triangles are swapped out of the live
  // prefix of each list, so later rescans only see triangles still to draw.
  std::vector<VertexState> vs(nv, VertexState{0, 0, 0});
  for (size_t i = 0; i < 3 * nt; ++i) ++vs[idx[i]].live;
  uint32_t offset = 0;
  for (VertexState& s : vs) {
    s.offset = offset;
    offset += s.live;
    s.live = 0;
  }
  std::vector<uint32_t> data(3 * nt);
  for (uint32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      VertexState& s = vs[idx[3 * t + k]];
      data[s.offset + s.live++] = t;
    }

  const ScoreTables tables(params);
  for (VertexState& s : vs) s.score = s.live ? tables.score(-1, s.live) : 0;
  std::vector<float> tri_score(nt);
  uint32_t current = 0;
  for (uint32_t t = 0; t < nt; ++t) {
    tri_score[t] = vs[idx[3 * t]].score + vs[idx[3 * t + 1]].score + vs[idx[3 * t + 2]].score;
    if (tri_score[t] > tri_score[current]) current = t;
  }
  std::vector<uint8_t> emitted(nt, 0);

  // The simulated LRU cache, most recent first; up to three entries past cache_size are the
  // vertices this step pushes out, kept one step so their scores drop.
  uint32_t cache_a[kMaxOptimizerCacheSize + 3], cache_b[kMaxOptimizerCacheSize + 3];
  uint32_t* cache = cache_a;
  uint32_t* cache_new = cache_b;
  size_t cache_count = 0;
  size_t cursor = 0;  // dead ends restart at the first triangle not drawn, in input order

  for (size_t out = 0; out < nt; ++out) {
    const uint32_t t = current;
    const uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
    destination[3 * out] = a;
    destination[3 * out + 1] = b;
    destination[3 * out + 2] = c;
    if (!triangle_order.empty()) triangle_order[out] = t;
    emitted[t] = 1;

    size_t w = 0;
    cache_new[w++] = a;
    if (b != a) cache_new[w++] = b;
    if (c != a && c != b) cache_new[w++] = c;
    for (size_t i = 0; i < cache_count; ++i) {
      const uint32_t v = cache[i];
      cache_new[w] = v;
      w += (v != a) & (v != b) & (v != c);
    }
    std::swap(cache, cache_new);
    cache_count = std::min(w, cache_size);

    for (uint32_t v : {a, b, c}) {
      VertexState& s = vs[v];
      uint32_t* list = data.data() + s.offset;
      for (uint32_t i = 0; i < s.live; ++i) {
        if (list[i] == t) {
          list[i] = list[--s.live];
          break;
        }
      }
    }

    // Rescore the cached vertices and, through the score change, their live triangles; the
    // best of those is next.
    uint32_t best = kNone;
    float best_score = 0;
    for (size_t i = 0; i < w; ++i) {
      VertexState& s = vs[cache[i]];
      if (s.live == 0) continue;
      const float score = tables.score(i < cache_size ? int(i) : -1, s.live);
      const float diff = score - s.score;
      s.score = score;
      const uint32_t* list = data.data() + s.offset;
      for (uint32_t j = 0; j < s.live; ++j) {
        const uint32_t u = list[j];
        const float ts = tri_score[u] + diff;
        tri_score[u] = ts;
        best = ts > best_score ? u : best;  // branch-free: the winner changes unpredictably
        best_score = ts > best_score ? ts : best_score;
      }
      // The winner's corners are read right after this loop and, in a shuffled buffer, miss
      // every cache level: start loading the leader's now (-30% time on 1M shuffled triangles).
      if (best != kNone) __builtin_prefetch(idx + 3 * size_t(best));
    }
    if (best == kNone) {
      while (cursor < nt && emitted[cursor]) ++cursor;
      best = uint32_t(cursor);
    }
    current = best;
  }
}

std::vector<uint32_t> optimizeVertexCache(std::span<const uint32_t> indices, size_t vertex_count,
                                          const ForsythParams& params) {
  std::vector<uint32_t> out(indices.size() / 3 * 3);
  optimizeVertexCacheInto(out, indices, vertex_count, params);
  return out;
}

std::vector<uint32_t> optimizeVertexCache(TriangleMesh& mesh, const ForsythParams& params) {
  const size_t nt = mesh.triangleCount();
  std::vector<uint32_t> order(nt);
  std::vector<uint32_t> out(3 * nt);
  optimizeVertexCacheInto(out, std::span<const uint32_t>(mesh.indices).first(3 * nt),
                          mesh.vertexCount(), params, order);
  mesh.indices = std::move(out);
  auto permute = [&](auto& values, size_t per_triangle) {
    if (values.size() != per_triangle * nt) return;
    auto old = values;
    for (size_t t = 0; t < nt; ++t)
      for (size_t k = 0; k < per_triangle; ++k)
        values[per_triangle * t + k] = old[per_triangle * order[t] + k];
  };
  permute(mesh.face_colors, 1);
  permute(mesh.corner_normals, 3);
  permute(mesh.corner_uvs, 3);
  return order;
}

VertexCacheStats simulateVertexCache(std::span<const uint32_t> indices, size_t vertex_count,
                                     unsigned cache_size, CachePolicy policy) {
  VertexCacheStats st;
  const size_t n = indices.size() / 3 * 3;
  st.triangles = n / 3;
  const size_t nv = maxIndexPlusOne(indices.first(n), vertex_count);
  std::vector<uint8_t> seen(nv, 0);
  for (size_t i = 0; i < n; ++i) {
    st.vertices += !seen[indices[i]];
    seen[indices[i]] = 1;
  }
  if (cache_size == 0) {
    st.misses = n;
  } else if (policy == CachePolicy::kFifo) {
    // Entry v is in the cache iff it was inserted within the last cache_size misses: with time
    // counting misses, time − stamp[v] ≤ cache_size. A hit does not refresh the stamp.
    std::vector<uint64_t> stamp(nv, 0);
    uint64_t time = uint64_t(cache_size) + 1;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t v = indices[i];
      if (time - stamp[v] > cache_size) {
        stamp[v] = time++;
        ++st.misses;
      }
    }
  } else {
    // LRU: most recent first; a hit moves the entry to the front. O(cache_size) per index.
    std::vector<uint32_t> lru;
    lru.reserve(cache_size + 1);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t v = indices[i];
      auto it = std::find(lru.begin(), lru.end(), v);
      if (it == lru.end()) {
        ++st.misses;
        if (lru.size() == cache_size) lru.pop_back();
        lru.insert(lru.begin(), v);
      } else {
        std::rotate(lru.begin(), it, it + 1);
      }
    }
  }
  st.acmr = st.triangles ? double(st.misses) / double(st.triangles) : 0;
  st.atvr = st.vertices ? double(st.misses) / double(st.vertices) : 0;
  return st;
}

std::vector<uint32_t> vertexFetchRemap(std::span<const uint32_t> indices, size_t vertex_count) {
  const size_t nv = maxIndexPlusOne(indices, vertex_count);
  std::vector<uint32_t> remap(nv, kNone);
  uint32_t next = 0;
  for (uint32_t v : indices)
    if (remap[v] == kNone) remap[v] = next++;
  for (uint32_t& r : remap)
    if (r == kNone) r = next++;
  return remap;
}

std::vector<uint32_t> optimizeVertexFetch(TriangleMesh& mesh) {
  const size_t nv = mesh.vertexCount();
  for ([[maybe_unused]] uint32_t v : mesh.indices)
    TESSERA_ASSERT(v < nv, "optimizeVertexFetch: index past the vertex arrays");
  std::vector<uint32_t> remap = vertexFetchRemap(mesh.indices, nv);
  auto apply = [&](auto& values) {
    if (values.size() != nv) return;
    auto old = values;
    for (size_t v = 0; v < nv; ++v) values[remap[v]] = old[v];
  };
  apply(mesh.positions);
  apply(mesh.normals);
  apply(mesh.uvs);
  apply(mesh.colors);
  for (uint32_t& v : mesh.indices) v = remap[v];
  return remap;
}

}  // namespace tessera
