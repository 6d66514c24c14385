// Triangle strips and fans — seed 000 "Triangle Strips", "Triangle Fans"; seed 004 "Triangle
// stripping". See strips.h for the conventions and the algorithm.
#include "tessera/mesh/strips.h"

#include <algorithm>
#include <array>
#include <queue>
#include <utility>

#include "tessera/core/assert.h"

namespace tessera {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Non-degenerate input triangles with, per vertex, its outgoing halfedges (counts → offsets →
// records of target vertex and halfedge id 3t + k, for corner k → k+1 of triangle t), and per
// halfedge the triangle holding the reversed edge: the only neighbour a strip or fan may step
// to without flipping the orientation. Finding b→a scans b's few outgoing records, which sit
// together in memory, instead of reading the corners of every triangle around b.
struct EdgeAdjacency {
  struct Outgoing {
    uint32_t target;
    uint32_t halfedge;
  };
  // Corners and neighbours side by side: a strip step reads both of the triangle it enters.
  struct Triangle {
    uint32_t v[3];
    uint32_t across[3];  // neighbour across corner k → k+1, or kNone
  };
  std::vector<Triangle> tris;
  std::vector<uint32_t> offsets;  // vertex_count + 1
  std::vector<Outgoing> out;      // one per halfedge, grouped by source vertex

  size_t triangleCount() const { return tris.size(); }
  const uint32_t* corners(uint32_t t) const { return tris[t].v; }
  uint32_t across(uint32_t t, int k) const { return tris[t].across[k]; }
  // One record per triangle around v (a triangle has one halfedge leaving each corner).
  std::span<const Outgoing> around(uint32_t v) const {
    return {out.data() + offsets[v], offsets[v + 1] - offsets[v]};
  }
};

EdgeAdjacency buildEdgeAdjacency(std::span<const uint32_t> indices, size_t vertex_count) {
  EdgeAdjacency adj;
  adj.tris.reserve(indices.size() / 3);
  uint32_t max_index = 0;
  for (size_t i = 0; i + 2 < indices.size(); i += 3) {
    uint32_t a = indices[i], b = indices[i + 1], c = indices[i + 2];
    if (a == b || b == c || c == a) continue;
    adj.tris.push_back({{a, b, c}, {kNone, kNone, kNone}});
    max_index = std::max({max_index, a, b, c});
  }
  const size_t nv = std::max(vertex_count, adj.tris.empty() ? size_t(0) : size_t(max_index) + 1);
  const size_t nt = adj.tris.size();
  adj.offsets.assign(nv + 1, 0);
  for (const auto& t : adj.tris)
    for (uint32_t v : t.v) ++adj.offsets[v + 1];
  for (size_t v = 0; v < nv; ++v) adj.offsets[v + 1] += adj.offsets[v];
  adj.out.resize(3 * nt);
  std::vector<uint32_t> fill(adj.offsets.begin(), adj.offsets.end() - 1);
  for (uint32_t t = 0; t < nt; ++t)
    for (uint32_t k = 0; k < 3; ++k)
      adj.out[fill[adj.tris[t].v[k]]++] = {adj.tris[t].v[(k + 1) % 3], 3 * t + k};

  for (size_t a = 0; a < nv; ++a) {
    for (uint32_t i = adj.offsets[a]; i < adj.offsets[a + 1]; ++i) {
      const auto [b, h] = adj.out[i];
      for (const auto& r : adj.around(b)) {
        if (r.target == a && r.halfedge / 3 != h / 3) {
          adj.tris[h / 3].across[h % 3] = r.halfedge / 3;
          break;
        }
      }
    }
  }
  return adj;
}

int cornerOf(const uint32_t* c, uint32_t v) {
  return c[0] == v ? 0 : (c[1] == v ? 1 : 2);
}

// The corner of triangle c that is neither a nor b.
uint32_t thirdVertex(const uint32_t* c, uint32_t a, uint32_t b) {
  for (int k = 0; k < 3; ++k)
    if (c[k] != a && c[k] != b) return c[k];
  TESSERA_ASSERT(false, "thirdVertex: triangle has no third vertex");
  return c[0];
}

// Greedy strip builder; see strips.h. Calls emit(strip) once per strip.
class Stripper {
 public:
  explicit Stripper(const EdgeAdjacency& adj) : adj_(adj), state_(adj.triangleCount(), 0) {
    const uint32_t nt = uint32_t(adj.triangleCount());
    for (uint32_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) state_[t] += adj.across(t, k) != kNone;
    // Reverse order so the stacks pop the lowest (earliest) triangle first.
    for (uint32_t t = nt; t-- > 0;) bucket_[state_[t]].push_back(t);
  }

  template <typename Emit>
  void run(Emit&& emit) {
    uint32_t t;
    while ((t = nextStart()) != kNone) {
      buildFrom(t);
      emit(std::span<const uint32_t>(strip_));
    }
  }

 private:
  // One byte per triangle: the used flag and the count of unused neighbours (0..3), so a
  // neighbour costs one memory access.
  static constexpr uint8_t kUsed = 0x80;
  bool used(uint32_t t) const { return state_[t] & kUsed; }
  int degree(uint32_t t) const { return state_[t] & 3; }
  bool available(uint32_t t) const { return t != kNone && !used(t); }
  uint32_t across(uint32_t t, int k) const { return adj_.across(t, k); }

  void use(uint32_t t) {
    state_[t] |= kUsed;
    for (int k = 0; k < 3; ++k) {
      uint32_t u = across(t, k);
      if (!available(u)) continue;
      // The strip's next step enters one of these: start loading its record now.
      __builtin_prefetch(&adj_.tris[u]);
      if (degree(u) > 0) bucket_[--state_[u]].push_back(u);
    }
  }

  // The unused triangle with the fewest unused neighbours, most recently made so (LIFO keeps
  // the next strip beside the last one).
  uint32_t nextStart() {
    for (int d = 0; d < 4; ++d) {
      auto& b = bucket_[d];
      while (!b.empty()) {
        uint32_t t = b.back();
        if (state_[t] == d) return t;  // unused, d free neighbours
        b.pop_back();
      }
    }
    return kNone;
  }

  void buildFrom(uint32_t t) {
    const uint32_t* c = adj_.corners(t);
    // Leave towards the neighbour with the fewest free neighbours of its own (SGI's rule).
    int e = 0, best = 4;
    for (int k = 0; k < 3; ++k) {
      uint32_t u = across(t, k);
      if (available(u) && degree(u) < best) best = degree(u), e = k;
    }
    // s = (c[e+2], c[e], c[e+1]) is t with the edge {s1, s2} = edge e last.
    strip_.assign({c[(e + 2) % 3], c[e], c[(e + 1) % 3]});
    use(t);
    extend(t);
    // Grow the other end: reverse and extend again. Reversal maps position k to L − 3 − k, so
    // parity (and with it every orientation) survives iff L − 3 is odd, i.e. L even; for odd L
    // one repeated index at the front shifts the parity back.
    bool open = false;
    for (int k = 0; k < 3; ++k) open = open || available(across(t, k));
    if (open) {
      std::reverse(strip_.begin(), strip_.end());
      if (strip_.size() % 2 == 1) strip_.insert(strip_.begin(), strip_.front());
      extend(t);
    }
  }

  // `cur` is the triangle the last three strip indices draw.
  void extend(uint32_t cur) {
    for (;;) {
      const size_t n = strip_.size();
      const uint32_t p = strip_[n - 3], x = strip_[n - 2], y = strip_[n - 1];
      const uint32_t* c = adj_.corners(cur);
      // Natural step across {x, y}, the edge opposite p.
      uint32_t u = across(cur, (cornerOf(c, p) + 1) % 3);
      if (available(u)) {
        strip_.push_back(thirdVertex(adj_.corners(u), x, y));
        use(u);
        cur = u;
        continue;
      }
      // Swap: step across {p, y} instead, spelled (…, p, x, p, y, z): the repeated p draws the
      // degenerate (p, x, p) and moves the parity so (x, p, y) is still cur, outward.
      u = across(cur, (cornerOf(c, x) + 1) % 3);
      if (available(u)) {
        strip_.back() = p;
        strip_.push_back(y);
        strip_.push_back(thirdVertex(adj_.corners(u), p, y));
        use(u);
        cur = u;
        continue;
      }
      return;
    }
  }

  const EdgeAdjacency& adj_;
  std::vector<uint8_t> state_;
  std::array<std::vector<uint32_t>, 4> bucket_;
  std::vector<uint32_t> strip_;
};

template <typename Visit>
void forEachRun(std::span<const uint32_t> seq, uint32_t restart, Visit&& visit) {
  size_t begin = 0;
  for (size_t i = 0; i <= seq.size(); ++i) {
    if (i == seq.size() || seq[i] == restart) {
      if (i > begin) visit(seq.subspan(begin, i - begin));
      begin = i + 1;
    }
  }
}

bool degenerate(uint32_t a, uint32_t b, uint32_t c) {
  return a == b || b == c || c == a;
}

}  // namespace

size_t stripifyBound(size_t index_count) {
  // Per triangle at most: 3 + a restart (a strip of one), or 2 + 3 + 1 for a generalized join.
  return index_count / 3 * 6;
}

size_t stripifyInto(std::span<uint32_t> destination, std::span<const uint32_t> indices,
                    size_t vertex_count, uint32_t restart) {
  TESSERA_ASSERT(destination.size() >= stripifyBound(indices.size()),
                 "stripifyInto: destination smaller than stripifyBound");
  EdgeAdjacency adj = buildEdgeAdjacency(indices, vertex_count);
  size_t out = 0;
  Stripper(adj).run([&](std::span<const uint32_t> s) {
    if (out > 0) destination[out++] = restart;
    std::copy(s.begin(), s.end(), destination.begin() + out);
    out += s.size();
  });
  return out;
}

std::vector<uint32_t> stripify(std::span<const uint32_t> indices, size_t vertex_count,
                               uint32_t restart) {
  std::vector<uint32_t> out(stripifyBound(indices.size()));
  out.resize(stripifyInto(out, indices, vertex_count, restart));
  return out;
}

size_t stripifyGeneralizedInto(std::span<uint32_t> destination, std::span<const uint32_t> indices,
                               size_t vertex_count) {
  TESSERA_ASSERT(destination.size() >= stripifyBound(indices.size()),
                 "stripifyGeneralizedInto: destination smaller than stripifyBound");
  EdgeAdjacency adj = buildEdgeAdjacency(indices, vertex_count);
  size_t out = 0;
  Stripper(adj).run([&](std::span<const uint32_t> s) {
    if (out > 0) {
      // (…, l, l, f, [f,] f, …): every triangle through the join repeats an index. The strip s
      // must start at an even position to keep its parity, hence the optional extra f.
      const bool odd = out % 2 == 1;
      destination[out] = destination[out - 1];
      destination[out + 1] = s[0];
      out += 2;
      if (odd) destination[out++] = s[0];
    }
    std::copy(s.begin(), s.end(), destination.begin() + out);
    out += s.size();
  });
  return out;
}

std::vector<uint32_t> stripifyGeneralized(std::span<const uint32_t> indices, size_t vertex_count) {
  std::vector<uint32_t> out(stripifyBound(indices.size()));
  out.resize(stripifyGeneralizedInto(out, indices, vertex_count));
  return out;
}

std::vector<uint32_t> buildFans(std::span<const uint32_t> indices, size_t vertex_count,
                                uint32_t restart) {
  EdgeAdjacency adj = buildEdgeAdjacency(indices, vertex_count);
  const size_t nv = adj.offsets.size() - 1;
  std::vector<uint8_t> used(adj.triangleCount(), 0);
  std::vector<uint32_t> remaining(nv);
  std::priority_queue<std::pair<uint32_t, uint32_t>> heap;  // (unused triangles, vertex)
  for (uint32_t v = 0; v < nv; ++v) {
    remaining[v] = uint32_t(adj.around(v).size());
    if (remaining[v]) heap.push({remaining[v], v});
  }
  std::vector<uint32_t> out;
  out.reserve(adj.tris.size() * 4);

  // Around centre v, triangle (v, a, b) follows (v, ·, a) and precedes (v, b, ·): the
  // neighbours across v→a and b→v.
  auto acrossAt = [&](uint32_t t, uint32_t v, int offset) {
    return adj.across(t, (cornerOf(adj.corners(t), v) + offset) % 3);
  };
  auto free = [&](uint32_t t) { return t != kNone && !used[t]; };
  auto take = [&](uint32_t t) {
    used[t] = 1;
    for (int k = 0; k < 3; ++k) {
      uint32_t x = adj.corners(t)[k];
      heap.push({--remaining[x], x});
    }
  };

  while (!heap.empty()) {
    auto [count, v] = heap.top();
    heap.pop();
    if (count == 0 || count != remaining[v]) continue;
    for (const auto& record : adj.around(v)) {
      const uint32_t start = record.halfedge / 3;
      if (used[start]) continue;
      // Back up to the first free triangle of this run (or once around a closed fan).
      uint32_t t = start;
      for (size_t steps = adj.around(v).size(); steps > 0; --steps) {
        uint32_t prev = acrossAt(t, v, 0);  // across v→a
        if (!free(prev) || prev == start) break;
        t = prev;
      }
      const uint32_t* c = adj.corners(t);
      const int j = cornerOf(c, v);
      if (!out.empty()) out.push_back(restart);
      out.insert(out.end(), {v, c[(j + 1) % 3], c[(j + 2) % 3]});
      take(t);
      for (;;) {
        uint32_t next = acrossAt(t, v, 2);  // across b→v
        if (!free(next)) break;
        const uint32_t* d = adj.corners(next);
        out.push_back(d[(cornerOf(d, v) + 2) % 3]);
        take(next);
        t = next;
      }
    }
  }
  return out;
}

std::vector<uint32_t> decodeStrip(std::span<const uint32_t> strip, uint32_t restart) {
  std::vector<uint32_t> tris;
  forEachRun(strip, restart, [&](std::span<const uint32_t> s) {
    for (size_t k = 0; k + 2 < s.size(); ++k) {
      uint32_t a = s[k], b = s[k + 1], c = s[k + 2];
      if (k % 2 == 1) std::swap(a, b);
      if (!degenerate(a, b, c)) tris.insert(tris.end(), {a, b, c});
    }
  });
  return tris;
}

std::vector<uint32_t> decodeFans(std::span<const uint32_t> fans, uint32_t restart) {
  std::vector<uint32_t> tris;
  forEachRun(fans, restart, [&](std::span<const uint32_t> f) {
    for (size_t k = 1; k + 1 < f.size(); ++k)
      if (!degenerate(f[0], f[k], f[k + 1])) tris.insert(tris.end(), {f[0], f[k], f[k + 1]});
  });
  return tris;
}

namespace {
PrimitiveStats stats(std::span<const uint32_t> seq, uint32_t restart, bool fan) {
  PrimitiveStats s;
  s.indices = seq.size();
  for (uint32_t v : seq) s.restarts += v == restart;
  forEachRun(seq, restart, [&](std::span<const uint32_t> r) {
    ++s.primitives;
    for (size_t k = 0; k + 2 < r.size(); ++k) {
      bool deg = fan ? degenerate(r[0], r[k + 1], r[k + 2]) : degenerate(r[k], r[k + 1], r[k + 2]);
      ++(deg ? s.degenerate : s.triangles);
    }
  });
  if (s.triangles) {
    s.vertices_per_triangle = double(s.indices - s.restarts) / double(s.triangles);
    s.indices_per_triangle = double(s.indices) / double(s.triangles);
  }
  return s;
}
}  // namespace

PrimitiveStats stripStats(std::span<const uint32_t> strip, uint32_t restart) {
  return stats(strip, restart, false);
}
PrimitiveStats fanStats(std::span<const uint32_t> fans, uint32_t restart) {
  return stats(fans, restart, true);
}

}  // namespace tessera
