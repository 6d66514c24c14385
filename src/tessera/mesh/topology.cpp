// Topology analysis — seed 000 "Polygonal Meshes" (manifold rules, Euler V − E + F + H = 2(1 − g)).
//
// Everything is read off the corners grouped by edge (detail::CornerEdges):
//  - edges with 1 face are boundary, with > 2 faces non-manifold;
//  - fans: at every vertex, union the corners of two faces that share an edge with exactly two
//    faces there; a vertex is manifold iff its corners form one fan and no incident edge is
//    non-manifold (a connected link of degree ≤ 2 is a path or a cycle: a half-disk or a disk);
//  - boundary loops: on the cut surface (one vertex per fan, one edge copy per face of a
//    non-manifold edge) every boundary vertex has exactly two boundary sides, so the sides form
//    disjoint cycles; union the two fans at the ends of each side and count the sets;
//  - orientation: each edge with two faces says "same flip" (opposite directions) or "different
//    flip" (same direction); a parity union-find over faces finds a contradiction iff the
//    component is non-orientable (the Möbius strip's one twisted edge);
//  - genus, for a manifold orientable mesh: Σ_c (2 − χ_c − b_c)/2 = (2·components − χ − b)/2,
//    since χ and b add over components.
#include "tessera/mesh/topology.h"

#include <utility>
#include <vector>

#include "tessera/core/assert.h"
#include "tessera/mesh/detail/corner_edges.h"
#include "tessera/mesh/detail/union_find.h"

namespace tessera {
namespace {

// Union-find that also keeps, per element, the parity of its flip relative to its root, and
// marks a set as contradictory when a relation closes an odd cycle.
class ParityUnionFind {
 public:
  explicit ParityUnionFind(size_t n) : parent_(n), parity_(n, 0), odd_(n, 0) {
    for (size_t i = 0; i < n; ++i) parent_[i] = uint32_t(i);
  }
  uint32_t find(uint32_t x, uint8_t& parity) {
    uint32_t r = x;
    uint8_t acc = 0;
    while (parent_[r] != r) {
      acc ^= parity_[r];
      r = parent_[r];
    }
    parity = acc;
    for (uint8_t cur = acc; x != r;) {  // path compression, keeping parities to the root
      uint32_t up = parent_[x];
      uint8_t up_parity = cur ^ parity_[x];
      parent_[x] = r;
      parity_[x] = cur;
      x = up;
      cur = up_parity;
    }
    return r;
  }
  // Requires flip(a) xor flip(b) == rel.
  void relate(uint32_t a, uint32_t b, uint8_t rel) {
    uint8_t pa, pb;
    uint32_t ra = find(a, pa), rb = find(b, pb);
    if (ra == rb) {
      if ((pa ^ pb) != rel) odd_[ra] = 1;
      return;
    }
    if (rb < ra) std::swap(ra, rb);
    parent_[rb] = ra;
    parity_[rb] = pa ^ pb ^ rel;
    odd_[ra] |= odd_[rb];
  }
  bool anyContradiction() const {
    for (size_t i = 0; i < parent_.size(); ++i)
      if (parent_[i] == i && odd_[i]) return true;
    return false;
  }

 private:
  std::vector<uint32_t> parent_;
  std::vector<uint8_t> parity_;
  std::vector<uint8_t> odd_;
};

}  // namespace

TopologyReport analyzeTopology(const PolygonMesh& mesh) {
  const size_t V = mesh.vertexCount();
  detail::CornerEdges ce = detail::buildCornerEdges(mesh.offsets, mesh.indices, V);
  const uint32_t C = uint32_t(ce.cornerCount());
  const size_t F = ce.faceCount();

  TopologyReport r;
  r.vertices = V;
  r.faces = mesh.faceCount();
  for (size_t f = 0; f < mesh.faceCount(); ++f) {
    uint32_t n = mesh.offsets[f + 1] > mesh.offsets[f] ? mesh.offsets[f + 1] - mesh.offsets[f] : 0;
    r.triangles += n >= 3 ? n - 2 : 0;
  }
  r.degenerate_faces = ce.degenerate_faces;
  r.invalid_faces = ce.invalid_faces;
  r.edges = ce.edgeCount();

  using detail::CornerEdges;
  r.boundary_edges = ce.boundary_edge_count;
  r.nonmanifold_edges = ce.nonmanifoldEdgeCount();
  std::vector<uint8_t> on_nonmanifold_edge(V, 0);
  for (size_t e = 0; e < ce.nonmanifoldEdgeCount(); ++e) {
    uint32_t c = ce.nonmanifoldEdge(e)[0];
    on_nonmanifold_edge[ce.source(c)] = 1;
    on_nonmanifold_edge[ce.target(c)] = 1;
  }
  // Corners in face order: the union-find accesses stay near each other when the faces do.
  detail::UnionFind fans(C);
  ParityUnionFind orientation(F);
  for (uint32_t c1 = 0; c1 < C; ++c1) {
    uint32_t c2 = ce.corner_mate[c1];
    if (c2 >= CornerEdges::kNonmanifoldEdge || c2 < c1) continue;
    bool same = ce.source(c1) == ce.source(c2);
    if (same) ++r.inconsistent_edges;
    // c1 runs a → b. The corner of c2's face at a is c2 itself if c2 also starts at a.
    fans.unite(c1, same ? c2 : ce.corner_next[c2]);
    fans.unite(ce.corner_next[c1], same ? ce.corner_next[c2] : c2);
    orientation.relate(ce.corner_face[c1], ce.corner_face[c2], same ? 1 : 0);
  }

  // Fans per vertex: every union joins corners of one vertex, so each root is a corner there.
  std::vector<uint32_t> fan_count(V, 0);
  for (uint32_t c = 0; c < C; ++c)
    if (fans.find(c) == c) ++fan_count[ce.corner_vertex[c]];
  uint64_t referenced = 0;
  for (size_t v = 0; v < V; ++v) {
    referenced += fan_count[v] > 0;
    r.nonmanifold_vertices += fan_count[v] > 1 || on_nonmanifold_edge[v];
  }
  r.unreferenced_vertices = V - referenced;

  // Boundary loops on the cut surface: sides are the corners of 1-face edges and every corner of
  // a non-manifold edge; a side joins the fans at its two ends.
  {
    detail::UnionFind loops = fans;
    auto forEachSide = [&](auto&& fn) {
      for (uint32_t c = 0; c < C; ++c)
        if (ce.corner_mate[c] >= CornerEdges::kNonmanifoldEdge) fn(c);
    };
    forEachSide([&](uint32_t c) { loops.unite(c, ce.corner_next[c]); });
    std::vector<uint8_t> counted(C, 0);
    forEachSide([&](uint32_t c) {
      uint32_t root = loops.find(c);
      if (!counted[root]) {
        counted[root] = 1;
        ++r.boundary_loops;
      }
    });
  }

  // Components through shared vertices.
  {
    detail::UnionFind comp(V);
    for (size_t f = 0; f < F; ++f)
      for (uint32_t c = ce.face_offsets[f] + 1; c < ce.face_offsets[f + 1]; ++c)
        comp.unite(ce.corner_vertex[ce.face_offsets[f]], ce.corner_vertex[c]);
    for (size_t v = 0; v < V; ++v) r.components += fan_count[v] > 0 && comp.find(uint32_t(v)) == v;
  }

  r.orientable = !orientation.anyContradiction();
  r.oriented = r.orientable && r.inconsistent_edges == 0;
  r.manifold = r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0;
  r.closed = r.manifold && r.boundary_edges == 0;
  r.euler = int64_t(referenced) - int64_t(r.edges) + int64_t(F);
  if (r.manifold && r.orientable) {
    int64_t twice = 2 * int64_t(r.components) - r.euler - int64_t(r.boundary_loops);
    TESSERA_ASSERT(twice >= 0 && twice % 2 == 0,
                   "genus of a manifold orientable mesh must be a non-negative integer");
    r.genus = twice / 2;
  } else {
    r.genus = -1;
  }
  return r;
}

}  // namespace tessera
