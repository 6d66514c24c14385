// Halfedge mesh and one-ring circulators — seed 000 "Mesh Data Structures" (halfedge based:
// vertex, face, next halfedge, opposite halfedge) and "One-Ring Neighborhood" (start at a vertex,
// take an outgoing halfedge, then opposite → next → opposite → … around it).
//
// Layout (STYLE.md "hot data as structure-of-arrays"): integer ids into parallel arrays.
//   halfedge h:  target vertex, face, next, prev; the opposite is h ^ 1 and the edge is h / 2,
//                so an edge is the pair of halfedges (2e, 2e + 1) and needs no array of its own.
//   vertex v:    one outgoing halfedge (for a boundary vertex, the boundary one, so that a
//                circulation starts and ends at the boundary), the input vertex it stands for.
//   face f:      the halfedge leaving the face's first vertex, the input face it stands for.
// A halfedge with face == kInvalid is a boundary halfedge; boundary halfedges are linked by
// next/prev into one cycle per boundary loop (hole), running opposite to the faces' direction.
//
// Non-manifold input is analysed, not rejected. The structure always holds a 2-manifold with
// boundary; the input is cut apart where it is not one:
//   - An undirected input edge with more than two faces (a "book") or with two faces that run
//     along it in the same direction (locally inconsistent orientation) cannot be two opposite
//     halfedges. The first corner on the edge (in face order) is paired with the first later
//     corner that runs the other way; every other face gets its own copy of the edge, with a
//     boundary halfedge as its opposite. Counted in nonmanifold_edges / inconsistent_edges.
//   - An input vertex whose faces, as connected by the structure's edges, form several fans
//     (two cones touching at their tips, or a vertex on a cut edge) becomes one structure vertex
//     per fan. The fan holding the vertex's lowest corner keeps the input id, the others get ids
//     ≥ the input vertex count; inputVertex() maps back. Counted in nonmanifold_vertices.
// So for a manifold, consistently oriented input, vertex ids equal input ids and
// positions[v] can be used directly. Unreferenced input vertices are isolated structure
// vertices (halfedge() == kInvalid).
//
// Degenerate faces (a repeated vertex index, e.g. 0 0 1) have no place in a halfedge structure:
// they are skipped and counted in degenerate_faces; faces with fewer than 3 vertices or an
// index out of range are skipped and counted in invalid_faces. Structure face ids therefore
// equal input face ids only when both counts are zero; inputFace() maps back.
//
// Cost: build is O(V + C) for C face corners (two counting sorts group the corners by edge,
// then every halfedge is touched a constant number of times). Circulators are O(valence).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

struct HalfedgeBuildStats {
  uint32_t degenerate_faces = 0;      // repeated vertex index: skipped
  uint32_t invalid_faces = 0;         // < 3 vertices or index out of range: skipped
  uint32_t nonmanifold_edges = 0;     // undirected input edges with > 2 faces
  uint32_t inconsistent_edges = 0;    // input edges with 2 faces running the same way
  uint32_t nonmanifold_vertices = 0;  // input vertices split into more than one fan
  uint32_t split_vertex_copies = 0;   // structure vertices added by those splits
};

class HalfedgeMesh;

// A range over one ring: h, step(h), step(step(h)), … until back at h, yielding value(h) for
// every h the policy accepts. Policies are defined below HalfedgeMesh.
template <typename Policy>
class HalfedgeRing {
 public:
  class iterator {
   public:
    using value_type = uint32_t;
    using difference_type = std::ptrdiff_t;
    using reference = uint32_t;
    using pointer = void;
    using iterator_category = std::forward_iterator_tag;
    iterator() = default;
    iterator(const HalfedgeMesh* mesh, uint32_t start, uint32_t laps)
        : mesh_(mesh), start_(start), h_(start), laps_(laps) {
      skip();
    }
    uint32_t operator*() const { return Policy::value(*mesh_, h_); }
    uint32_t halfedge() const { return h_; }
    iterator& operator++() {
      advance();
      skip();
      return *this;
    }
    iterator operator++(int) {
      iterator old = *this;
      ++*this;
      return old;
    }
    bool operator==(const iterator& o) const { return h_ == o.h_ && laps_ == o.laps_; }

   private:
    void advance() {
      h_ = Policy::step(*mesh_, h_);
      if (h_ == start_) ++laps_;
    }
    void skip() {
      while (laps_ == 0 && !Policy::accept(*mesh_, h_)) advance();
    }
    const HalfedgeMesh* mesh_ = nullptr;
    uint32_t start_ = 0, h_ = 0, laps_ = 1;
  };

  HalfedgeRing(const HalfedgeMesh& mesh, uint32_t start) : mesh_(&mesh), start_(start) {}
  iterator begin() const { return {mesh_, start_, start_ == kNone ? 1u : 0u}; }
  iterator end() const { return {mesh_, start_, 1u}; }
  // Elements in the ring (O(ring size)).
  size_t size() const { return size_t(std::distance(begin(), end())); }
  bool empty() const { return begin() == end(); }

 private:
  static constexpr uint32_t kNone = ~0u;
  const HalfedgeMesh* mesh_;
  uint32_t start_;
};

namespace ring {
struct VertexOutgoing;
struct VertexVertices;
struct VertexFaces;
struct FaceHalfedges;
struct FaceVertices;
struct FaceFaces;
}  // namespace ring

class HalfedgeMesh {
 public:
  static constexpr uint32_t kInvalid = ~0u;

  HalfedgeMesh() = default;
  // Builds from face lists (PolygonMesh layout: offsets has faceCount + 1 entries).
  static HalfedgeMesh build(std::span<const uint32_t> offsets, std::span<const uint32_t> indices,
                            size_t vertex_count);
  static HalfedgeMesh build(const PolygonMesh& mesh) {
    return build(mesh.offsets, mesh.indices, mesh.vertexCount());
  }

  size_t vertexCount() const { return vertex_halfedge_.size(); }
  size_t halfedgeCount() const { return halfedge_target_.size(); }
  size_t edgeCount() const { return halfedge_target_.size() / 2; }
  size_t faceCount() const { return face_halfedge_.size(); }
  size_t inputVertexCount() const { return input_vertex_count_; }
  const HalfedgeBuildStats& stats() const { return stats_; }

  // Halfedge queries, all O(1).
  uint32_t target(uint32_t h) const { return halfedge_target_[h]; }
  uint32_t source(uint32_t h) const { return halfedge_target_[h ^ 1u]; }
  uint32_t face(uint32_t h) const { return halfedge_face_[h]; }
  uint32_t next(uint32_t h) const { return halfedge_next_[h]; }
  uint32_t prev(uint32_t h) const { return halfedge_prev_[h]; }
  static uint32_t opposite(uint32_t h) { return h ^ 1u; }
  static uint32_t edge(uint32_t h) { return h >> 1; }
  static uint32_t edgeHalfedge(uint32_t e, int side = 0) { return 2 * e + uint32_t(side & 1); }
  bool isBoundary(uint32_t h) const { return halfedge_face_[h] == kInvalid; }
  bool isBoundaryEdge(uint32_t e) const { return isBoundary(2 * e) || isBoundary(2 * e + 1); }
  // Next outgoing halfedge around source(h): counter-clockwise when the faces are
  // counter-clockwise seen from outside (ccw), and the inverse rotation (cw).
  uint32_t rotateCcw(uint32_t h) const { return opposite(prev(h)); }
  uint32_t rotateCw(uint32_t h) const { return next(opposite(h)); }

  // Vertex and face queries.
  uint32_t halfedge(uint32_t v) const { return vertex_halfedge_[v]; }  // outgoing, or kInvalid
  uint32_t faceHalfedge(uint32_t f) const { return face_halfedge_[f]; }
  uint32_t inputVertex(uint32_t v) const { return vertex_input_[v]; }
  uint32_t inputFace(uint32_t f) const { return face_input_[f]; }
  bool isIsolated(uint32_t v) const { return vertex_halfedge_[v] == kInvalid; }
  bool isBoundaryVertex(uint32_t v) const {
    return vertex_halfedge_[v] != kInvalid && isBoundary(vertex_halfedge_[v]);
  }
  size_t valence(uint32_t v) const;   // number of neighbours (edges at v)
  size_t faceSize(uint32_t f) const;  // number of vertices of face f

  // One-ring circulators, for range-for (O(valence) each).
  // Around a vertex, in counter-clockwise order starting at halfedge(v) (so at the boundary):
  HalfedgeRing<ring::VertexOutgoing> outgoingHalfedges(uint32_t v) const;  // halfedges leaving v
  HalfedgeRing<ring::VertexVertices> vertexVertices(uint32_t v) const;     // neighbours
  HalfedgeRing<ring::VertexFaces> vertexFaces(uint32_t v) const;           // faces (no holes)
  // Around a face, in the face's order starting at its first input vertex:
  HalfedgeRing<ring::FaceHalfedges> faceHalfedges(uint32_t f) const;
  HalfedgeRing<ring::FaceVertices> faceVertices(uint32_t f) const;
  HalfedgeRing<ring::FaceFaces> faceFaces(uint32_t f) const;  // across each edge, holes skipped

  // Boundary loops: one boundary halfedge per loop, in increasing halfedge order; walk a loop
  // with next(). O(1): computed by build().
  const std::vector<uint32_t>& boundaryLoops() const { return boundary_loops_; }

  // Checks every structural invariant (next/prev inverse, faces closed, opposite halfedges run
  // between the same vertices, one fan per vertex, boundary vertex starts at the boundary, ...).
  // For tests and for callers that modify the arrays; O(H).
  Status validate() const;

 private:
  std::vector<uint32_t> halfedge_target_;
  std::vector<uint32_t> halfedge_face_;
  std::vector<uint32_t> halfedge_next_;
  std::vector<uint32_t> halfedge_prev_;
  std::vector<uint32_t> vertex_halfedge_;
  std::vector<uint32_t> vertex_input_;
  std::vector<uint32_t> face_halfedge_;
  std::vector<uint32_t> face_input_;
  std::vector<uint32_t> boundary_loops_;
  size_t input_vertex_count_ = 0;
  HalfedgeBuildStats stats_;
};

namespace ring {
struct VertexOutgoing {
  static uint32_t step(const HalfedgeMesh& m, uint32_t h) { return m.rotateCcw(h); }
  static bool accept(const HalfedgeMesh&, uint32_t) { return true; }
  static uint32_t value(const HalfedgeMesh&, uint32_t h) { return h; }
};
struct VertexVertices : VertexOutgoing {
  static uint32_t value(const HalfedgeMesh& m, uint32_t h) { return m.target(h); }
};
struct VertexFaces : VertexOutgoing {
  static bool accept(const HalfedgeMesh& m, uint32_t h) { return !m.isBoundary(h); }
  static uint32_t value(const HalfedgeMesh& m, uint32_t h) { return m.face(h); }
};
struct FaceHalfedges {
  static uint32_t step(const HalfedgeMesh& m, uint32_t h) { return m.next(h); }
  static bool accept(const HalfedgeMesh&, uint32_t) { return true; }
  static uint32_t value(const HalfedgeMesh&, uint32_t h) { return h; }
};
// Starts at the halfedge entering the first vertex, so value = target lists the face's vertices
// in input order.
struct FaceVertices : FaceHalfedges {
  static uint32_t value(const HalfedgeMesh& m, uint32_t h) { return m.target(h); }
};
struct FaceFaces : FaceHalfedges {
  static bool accept(const HalfedgeMesh& m, uint32_t h) {
    return !m.isBoundary(HalfedgeMesh::opposite(h));
  }
  static uint32_t value(const HalfedgeMesh& m, uint32_t h) {
    return m.face(HalfedgeMesh::opposite(h));
  }
};
}  // namespace ring

inline HalfedgeRing<ring::VertexOutgoing> HalfedgeMesh::outgoingHalfedges(uint32_t v) const {
  return {*this, vertex_halfedge_[v]};
}
inline HalfedgeRing<ring::VertexVertices> HalfedgeMesh::vertexVertices(uint32_t v) const {
  return {*this, vertex_halfedge_[v]};
}
inline HalfedgeRing<ring::VertexFaces> HalfedgeMesh::vertexFaces(uint32_t v) const {
  return {*this, vertex_halfedge_[v]};
}
inline HalfedgeRing<ring::FaceHalfedges> HalfedgeMesh::faceHalfedges(uint32_t f) const {
  return {*this, face_halfedge_[f]};
}
inline HalfedgeRing<ring::FaceVertices> HalfedgeMesh::faceVertices(uint32_t f) const {
  return {*this, prev(face_halfedge_[f])};
}
inline HalfedgeRing<ring::FaceFaces> HalfedgeMesh::faceFaces(uint32_t f) const {
  return {*this, face_halfedge_[f]};
}

}  // namespace tessera
