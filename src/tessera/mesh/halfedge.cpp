// Halfedge mesh construction — seed 000 "Mesh Data Structures" and "One-Ring Neighborhood".
//
// Build in four linear passes (no maps, no hashing):
//  1. group the face corners by undirected edge (detail::buildCornerEdges: one counting sort of
//     the corners by source vertex, then each edge's corners found in two short buckets);
//  2. per edge, pair the first corner with the first later corner running the other way into
//     halfedges (2e, 2e + 1); every unpaired corner gets an edge of its own whose other half is
//     a boundary halfedge;
//  3. link next/prev inside each face, then walk every vertex's fans with the one-ring rotation
//     (cw to find the fan's start, then ccw across it), giving each fan its own structure vertex
//     and setting the target of every halfedge that enters it;
//  4. link the boundary halfedges: the one entering vertex v continues with v's boundary
//     outgoing halfedge, which is unique because every structure vertex has exactly one fan.
#include "tessera/mesh/halfedge.h"

#include <numeric>

#include "tessera/mesh/detail/corner_edges.h"

namespace tessera {

HalfedgeMesh HalfedgeMesh::build(std::span<const uint32_t> offsets,
                                 std::span<const uint32_t> indices, size_t vertex_count) {
  detail::CornerEdges ce = detail::buildCornerEdges(offsets, indices, vertex_count);
  HalfedgeMesh m;
  m.input_vertex_count_ = vertex_count;
  m.stats_.degenerate_faces = ce.degenerate_faces;
  m.stats_.invalid_faces = ce.invalid_faces;
  const uint32_t corners = uint32_t(ce.cornerCount());

  // 2. Pair corners into edges. A non-manifold edge's first corner is paired with the first
  // later corner running the other way; the rest are left unpaired. Then edge ids are handed
  // out in corner order, so that a face's halfedges lie near each other in memory whatever the
  // vertex numbering, which keeps the fan walk below cache-friendly.
  using detail::CornerEdges;
  std::vector<uint32_t>& mate = ce.corner_mate;
  m.stats_.nonmanifold_edges = uint32_t(ce.nonmanifoldEdgeCount());
  for (size_t e = 0; e < ce.nonmanifoldEdgeCount(); ++e) {
    std::span<const uint32_t> group = ce.nonmanifoldEdge(e);
    for (uint32_t c : group) mate[c] = CornerEdges::kBoundaryEdge;
    for (size_t j = 1; j < group.size(); ++j)
      if (ce.source(group[j]) == ce.target(group[0])) {
        mate[group[0]] = group[j];
        mate[group[j]] = group[0];
        break;
      }
  }
  std::vector<uint32_t> corner_he(corners);
  uint32_t edges = 0;
  for (uint32_t c = 0; c < corners; ++c) {
    uint32_t o = mate[c];
    if (o == CornerEdges::kBoundaryEdge) {
      corner_he[c] = 2 * edges++;
    } else if (o > c) {
      if (ce.source(o) == ce.target(c)) {
        corner_he[c] = 2 * edges;
        corner_he[o] = 2 * edges + 1;
        ++edges;
      } else {  // both faces run a -> b: each keeps its own edge
        ++m.stats_.inconsistent_edges;
        corner_he[c] = 2 * edges++;
        corner_he[o] = 2 * edges++;
      }
    }
  }

  // 3a. Faces and their next/prev cycles.
  const size_t halfedges = 2 * size_t(edges);
  m.halfedge_target_.assign(halfedges, kInvalid);
  m.halfedge_face_.assign(halfedges, kInvalid);
  m.halfedge_next_.assign(halfedges, kInvalid);
  m.halfedge_prev_.assign(halfedges, kInvalid);
  for (uint32_t c = 0; c < corners; ++c) {
    uint32_t h = corner_he[c], n = corner_he[ce.corner_next[c]];
    m.halfedge_face_[h] = ce.corner_face[c];
    m.halfedge_next_[h] = n;
    m.halfedge_prev_[n] = h;
  }
  m.face_halfedge_.resize(ce.faceCount());
  for (size_t f = 0; f < ce.faceCount(); ++f) m.face_halfedge_[f] = corner_he[ce.face_offsets[f]];
  m.face_input_ = std::move(ce.input_face);

  // 3b. Fans. Visiting corners in order makes the fan with a vertex's lowest corner its first.
  m.vertex_halfedge_.assign(vertex_count, kInvalid);
  m.vertex_input_.resize(vertex_count);
  std::iota(m.vertex_input_.begin(), m.vertex_input_.end(), 0u);
  std::vector<uint8_t> fans(vertex_count, 0);
  std::vector<uint8_t> visited(halfedges, 0);
  auto& face = m.halfedge_face_;
  auto& next = m.halfedge_next_;
  auto& prev = m.halfedge_prev_;
  auto& target = m.halfedge_target_;
  for (uint32_t c = 0; c < corners; ++c) {
    const uint32_t h = corner_he[c];
    if (visited[h]) continue;
    const uint32_t u = ce.corner_vertex[c];
    // Rewind clockwise to the fan's first outgoing halfedge (or stay at h if the fan closes).
    uint32_t s = h;
    bool closed = false;
    for (;;) {
      uint32_t o = s ^ 1u;
      if (face[o] == kInvalid) break;
      uint32_t n = next[o];
      if (n == h) {
        closed = true;
        s = h;
        break;
      }
      s = n;
    }
    uint32_t id = u;
    if (fans[u] != 0) {
      id = uint32_t(m.vertex_halfedge_.size());
      m.vertex_halfedge_.push_back(kInvalid);
      m.vertex_input_.push_back(u);
      ++m.stats_.split_vertex_copies;
      if (fans[u] == 1) ++m.stats_.nonmanifold_vertices;
    }
    if (fans[u] < 2) ++fans[u];
    if (!closed) target[s ^ 1u] = id;  // the boundary halfedge entering at the fan's start
    uint32_t boundary_out = kInvalid;
    for (uint32_t x = s;;) {
      visited[x] = 1;
      uint32_t p = prev[x];  // enters u inside face(x)
      target[p] = id;
      uint32_t g = p ^ 1u;
      if (face[g] == kInvalid) {
        boundary_out = g;
        break;
      }
      x = g;
      if (x == s) break;
    }
    m.vertex_halfedge_[id] = boundary_out != kInvalid ? boundary_out : s;
  }

  // 4. Boundary cycles.
  for (uint32_t b = 0; b < halfedges; ++b) {
    if (face[b] != kInvalid) continue;
    uint32_t out = m.vertex_halfedge_[target[b]];
    next[b] = out;
    prev[out] = b;
  }
  std::fill(visited.begin(), visited.end(), 0);
  for (uint32_t b = 0; b < halfedges; ++b) {
    if (face[b] != kInvalid || visited[b]) continue;
    m.boundary_loops_.push_back(b);
    for (uint32_t x = b; !visited[x]; x = next[x]) visited[x] = 1;
  }
  return m;
}

size_t HalfedgeMesh::valence(uint32_t v) const {
  return outgoingHalfedges(v).size();
}
size_t HalfedgeMesh::faceSize(uint32_t f) const {
  return faceHalfedges(f).size();
}

Status HalfedgeMesh::validate() const {
  const size_t H = halfedgeCount(), V = vertexCount(), F = faceCount();
  if (halfedge_face_.size() != H || halfedge_next_.size() != H || halfedge_prev_.size() != H ||
      H % 2 != 0)
    return Status::error("halfedge arrays have different sizes");
  if (vertex_input_.size() != V || face_input_.size() != F)
    return Status::error("vertex or face arrays have different sizes");
  for (uint32_t h = 0; h < H; ++h) {
    uint32_t n = halfedge_next_[h], p = halfedge_prev_[h], t = halfedge_target_[h];
    if (n >= H || p >= H || t >= V) return Status::errorf("halfedge {}: id out of range", h);
    if (halfedge_prev_[n] != h) return Status::errorf("halfedge {}: prev(next) != h", h);
    if (halfedge_face_[n] != halfedge_face_[h])
      return Status::errorf("halfedge {}: next lies in another face", h);
    if (source(n) != t) return Status::errorf("halfedge {}: next does not start at target", h);
    if (source(h) == t) return Status::errorf("halfedge {}: loop at vertex {}", h, t);
    if (halfedge_face_[h] != kInvalid && halfedge_face_[h] >= F)
      return Status::errorf("halfedge {}: face out of range", h);
    if (isBoundary(h) && isBoundary(h ^ 1u))
      return Status::errorf("edge {}: both halves are boundary", h / 2);
  }
  size_t face_halfedges = 0;
  for (uint32_t f = 0; f < F; ++f) {
    uint32_t h = face_halfedge_[f];
    if (h >= H || halfedge_face_[h] != f) return Status::errorf("face {}: bad halfedge", f);
    size_t n = 0;
    for (uint32_t x = h;; x = halfedge_next_[x]) {
      if (halfedge_face_[x] != f || ++n > H) return Status::errorf("face {}: cycle leaks", f);
      if (halfedge_next_[x] == h) break;
    }
    if (n < 3) return Status::errorf("face {}: {} sides", f, n);
    face_halfedges += n;
  }
  size_t interior = 0;
  for (uint32_t h = 0; h < H; ++h) interior += !isBoundary(h);
  if (interior != face_halfedges) return Status::error("halfedges outside every face cycle");
  // One fan per vertex: the rotation around every vertex covers all its outgoing halfedges,
  // so the ring sizes sum to H; at most one boundary halfedge per ring, and it comes first.
  size_t ring_total = 0;
  for (uint32_t v = 0; v < V; ++v) {
    if (vertex_input_[v] >= input_vertex_count_)
      return Status::errorf("vertex {}: input vertex out of range", v);
    uint32_t h0 = vertex_halfedge_[v];
    if (h0 == kInvalid) continue;
    if (h0 >= H) return Status::errorf("vertex {}: halfedge out of range", v);
    size_t n = 0, boundary = 0;
    for (uint32_t h = h0;;) {
      if (source(h) != v) return Status::errorf("vertex {}: ring leaves the vertex", v);
      boundary += isBoundary(h);
      if (++n > H) return Status::errorf("vertex {}: ring does not close", v);
      h = rotateCcw(h);
      if (h == h0) break;
    }
    if (boundary > 1)
      return Status::errorf("vertex {}: {} boundary halfedges (two fans)", v, boundary);
    if (boundary == 1 && !isBoundary(h0))
      return Status::errorf("vertex {}: boundary vertex does not start at the boundary", v);
    ring_total += n;
  }
  if (ring_total != H)
    return Status::errorf("vertex rings cover {} of {} halfedges", ring_total, H);
  size_t loop_total = 0;
  for (uint32_t b : boundary_loops_) {
    for (uint32_t x = b;;) {
      if (!isBoundary(x)) return Status::errorf("boundary loop at {} enters a face", b);
      ++loop_total;
      x = halfedge_next_[x];
      if (x == b) break;
      if (loop_total > H) return Status::error("boundary loop does not close");
    }
  }
  if (loop_total != H - interior) return Status::error("boundary loops miss boundary halfedges");
  return Status::ok();
}

}  // namespace tessera
