// Face corners grouped by undirected edge — the shared first step of the halfedge build and of
// topology analysis (seed 000 "Mesh Data Structures": construct the neighbourhood relation).
//
// Every valid face of n vertices contributes n corners; corner c is also the directed edge from
// its vertex to the vertex of the next corner of the same face. To find, for every corner, the
// other corners on its undirected edge {u, w}, the corners are bucketed by source vertex (one
// counting sort, each bucket then sorted by target: insertion sort for the usual valence ≤ 16,
// a stable sort above), so the corners u -> w and w -> u are two short runs in the buckets of u
// and w. Each edge is settled once, at its lowest corner, in corner (face) order.
// O(C + V) time for C corners and V vertices and bounded valence (O(C log C) worst case), 8
// bytes of scratch per corner; no hashing, no maps.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace tessera::detail {

enum class FaceCheck : uint8_t {
  kValid,
  kDegenerate,  // a vertex index repeats (e.g. 0 0 1, or 0 1 0 2)
  kInvalid,     // fewer than 3 vertices, or an index ≥ the vertex count
};

// Classifies one face. O(n²) for n ≤ 16 corners, O(n log n) above.
FaceCheck checkFace(std::span<const uint32_t> face, size_t vertex_count);
inline FaceCheck checkTriangle(const uint32_t* t, size_t vertex_count) {
  if (t[0] >= vertex_count || t[1] >= vertex_count || t[2] >= vertex_count)
    return FaceCheck::kInvalid;
  if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return FaceCheck::kDegenerate;
  return FaceCheck::kValid;
}

struct CornerEdges {
  uint32_t degenerate_faces = 0;
  uint32_t invalid_faces = 0;
  // Valid faces in input order: valid face f is input face input_face[f] and owns corners
  // [face_offsets[f], face_offsets[f + 1]).
  std::vector<uint32_t> input_face;
  std::vector<uint32_t> face_offsets{0};
  // Per corner.
  std::vector<uint32_t> corner_vertex;  // the input vertex at the corner (the edge's source)
  std::vector<uint32_t> corner_next;    // next corner of the same face (the edge's target corner)
  std::vector<uint32_t> corner_face;    // valid face index
  // The other corner on the same undirected edge when the edge has exactly two faces (whichever
  // way they run), else kBoundaryEdge (one face) or kNonmanifoldEdge (more than two).
  std::vector<uint32_t> corner_mate;
  static constexpr uint32_t kBoundaryEdge = ~0u;
  static constexpr uint32_t kNonmanifoldEdge = ~0u - 1;
  // Undirected edges: their number, and the corners of those with more than two faces
  // (non-manifold edge i holds nonmanifold_corners[nonmanifold_offsets[i] .. [i + 1]), in
  // increasing corner order).
  size_t edge_count = 0;
  size_t boundary_edge_count = 0;
  std::vector<uint32_t> nonmanifold_offsets{0};
  std::vector<uint32_t> nonmanifold_corners;

  size_t faceCount() const { return input_face.size(); }
  size_t cornerCount() const { return corner_vertex.size(); }
  size_t edgeCount() const { return edge_count; }
  size_t nonmanifoldEdgeCount() const { return nonmanifold_offsets.size() - 1; }
  uint32_t source(uint32_t c) const { return corner_vertex[c]; }
  uint32_t target(uint32_t c) const { return corner_vertex[corner_next[c]]; }
  std::span<const uint32_t> nonmanifoldEdge(size_t i) const {
    return {nonmanifold_corners.data() + nonmanifold_offsets[i],
            nonmanifold_offsets[i + 1] - nonmanifold_offsets[i]};
  }
};

// `offsets` has faceCount + 1 entries (PolygonMesh layout). Invalid and degenerate faces are
// counted and left out.
CornerEdges buildCornerEdges(std::span<const uint32_t> offsets, std::span<const uint32_t> indices,
                             size_t vertex_count);

}  // namespace tessera::detail
