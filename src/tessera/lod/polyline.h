// Line mesh decimation — seed 002 §18 ("Line Mesh Decimation", the "Even Better" heap algorithm
// with the HeapRecord {V, H, W, L, R}, "Dynamic change in LOD" and "Vertex Reordering"), for open
// and closed polylines and for general line meshes (edge lists), in 2D or 3D.
//
// Weight. For a vertex X with neighbours P and N, w(X) = d(X, ⟨P, N⟩) / |N − P|: the distance
// from X to the segment joining its neighbours over that segment's length. Removing X replaces
// the edges P–X and X–N by P–N, so a small weight means X barely bends the line. Degenerate
// cases: P = N = X gives 0 (nothing to lose), P = N ≠ X (a spike folded back on itself) gives
// DBL_MAX, finite so that the spike can still go but after every regular vertex.
//
// Candidates and topology. Only vertices with exactly two edges are ever removed. Ends (one
// edge) and junctions (three or more edges) have infinite weight — the seed's rule for open
// polylines and for line meshes — and so do isolated points. The degree of a vertex never changes
// (P–X–N becomes P–N), so ends and junctions stay what they are. A candidate whose neighbours
// are already joined by an edge is not removable either: removing it would make a double edge
// (it is the last triangle of a closed polyline, or of any cycle). Closed polylines therefore stop
// at 3 vertices, open ones at 2, and every cycle of a line mesh keeps at least 3.
//
// Order and ties. The removal sequence is the one of the seed's O(N²) "simple algorithm": at
// every step the removable vertex of least (weight, input index) goes. The heap gets the same
// sequence in O(N log N): each vertex record keeps its heap index, so the two neighbours whose
// weights change are re-sifted in O(log N). A vertex that reaches the top while its neighbours
// are joined gets weight ∞ until one of its neighbours changes (only that can undo the blocking).
//
// Dynamic LOD. The reduction is stored so that moving one vertex up or down costs O(1):
//  - vertex reordering: positions[] is permuted so that the first vertex removed is the last, so
//    the level with K vertices uses positions[0, K) and removes vertex K − 1 next;
//  - edge connectivity: one array of index pairs, m = edge count at full detail; each removal
//    kills one edge and redirects the other, and the pairs are ordered so that the edge the first
//    removal kills is the last pair. The level with K vertices uses the first m − (n − K) pairs.
//    For a single polyline of n vertices the array has 2n − 2 entries when open and 2n when
//    closed (n edges; the seed's "2n − 1" miscounts the pair of the closing edge).
//  - decrease (K → K − 1): drop the last active pair and write the removed vertex's neighbour
//    into the slot of the redirected edge that held K − 1; increase writes K back and re-activates
//    the pair. Both use one record {slot, neighbour} computed at decimation time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"

namespace tessera {

// An edge of a line mesh: two distinct vertex indices.
using LineEdge = std::array<uint32_t, 2>;

// The seed's weight of X between its neighbours `prev` and `next` (see the header comment).
// O(1); symmetric in prev and next bit for bit; never NaN.
double polylineVertexWeight(const Vec3d& prev, const Vec3d& x, const Vec3d& next);

// One vertex removal, in removal order. Removal j (0-based) of a reduction of n vertices removes
// vertex n − 1 − j (reordered numbering): edges[slot] changes from that vertex to `neighbour`.
struct LineCollapse {
  uint32_t slot = 0;       // index into LineMeshReduction::edges (2 · pair + 0 or 1)
  uint32_t neighbour = 0;  // the removed vertex's other neighbour, written into the slot
  double weight = 0;       // the vertex's weight when it was removed
};

// The full removal sequence of a line mesh, stored for dynamic LOD (see the header comment).
struct LineMeshReduction {
  // Reordered vertices: positions[i] = input[original_index[i]]. Vertices that are never removed
  // come first in input order, then the removed ones, the first removed last.
  std::vector<Vec3d> positions;
  std::vector<uint32_t> original_index;
  // Edge pairs at full detail in the reordered numbering: pair e is (edges[2e], edges[2e + 1]).
  std::vector<uint32_t> edges;
  std::vector<LineCollapse> collapses;

  size_t vertexCount() const { return positions.size(); }
  // The fewest vertices the reduction reaches (every remaining vertex has infinite weight).
  size_t minVertexCount() const { return positions.size() - collapses.size(); }
  size_t fullEdgeCount() const { return edges.size() / 2; }
  // Edges of the level with `vertex_count` vertices (minVertexCount() ≤ vertex_count ≤ n).
  size_t edgeCount(size_t vertex_count) const {
    return fullEdgeCount() - (vertexCount() - vertex_count);
  }
};

// O(N log N + M log M). Reduces a line mesh of `points` and undirected `edges` as far as the
// rules allow and records the sequence. Errors: a non-finite point, an edge index out of range,
// an edge from a vertex to itself, the same edge twice, more than 2^32 − 1 vertices or edges.
Expected<LineMeshReduction> reduceLineMesh(std::span<const Vec3d> points,
                                           std::span<const LineEdge> edges);
// A polyline: edges (i, i + 1), and (n − 1, 0) when closed. A closed polyline needs at least 3
// points; an open one of fewer than 3 has nothing to remove.
Expected<LineMeshReduction> reducePolyline(std::span<const Vec3d> points, bool closed);
// 2D points, as 3D points with z = 0.
Expected<LineMeshReduction> reducePolyline(std::span<const Vec2d> points, bool closed);

// Input indices of the vertices of the level with `vertex_count` vertices (clamped to
// [minVertexCount(), vertexCount()]), sorted increasingly; for a polyline that is the order
// along it.
std::vector<uint32_t> keptVertices(const LineMeshReduction& reduction, size_t vertex_count);

// The runtime side: the current level of a LineMeshReduction, moved one vertex at a time in
// O(1). It keeps its own copy of the edge array and refers to the reduction's collapses, which
// must outlive it.
class DynamicLineMesh {
 public:
  explicit DynamicLineMesh(const LineMeshReduction& reduction);

  size_t vertexCount() const { return vertex_count_; }
  size_t edgeCount() const { return reduction_->edgeCount(vertex_count_); }
  // The active vertices and edge pairs: positions()[0, vertexCount()), 2 · edgeCount() indices,
  // all < vertexCount().
  std::span<const Vec3d> positions() const { return {reduction_->positions.data(), vertex_count_}; }
  std::span<const uint32_t> edges() const { return {edges_.data(), 2 * edgeCount()}; }

  // O(1). Remove / restore one vertex; false (and no change) at the coarsest / finest level.
  bool decrease();
  bool increase();
  // O(|change|). Moves to `vertex_count`, clamped to the levels the reduction has.
  void setVertexCount(size_t vertex_count);

 private:
  const LineMeshReduction* reduction_;
  std::vector<uint32_t> edges_;
  size_t vertex_count_;
};

// ---------------------------------------------------------------------------------------------
// Polyline text files, for `tessera lod polyline IN.txt --keep N`.
//
//     # comment lines, blank lines and trailing "# ..." comments are ignored
//     closed          optional first line: "closed" or "open" (the default), any case
//     0 0             one point per line: "x y" (2D) or "x y z" (3D)
//     1 0.5           every point has the same number of coordinates as the first
//     2 0
//
// A closed polyline joins its last point to its first; do not repeat the first point (it would
// be a zero-length edge, whose vertex is removed first). Numbers are decimal (from_chars, an
// optional leading '+'); NaN, infinities and values beyond the double range are errors.
// An open polyline needs 2 points, a closed one 3.
struct PolylineText {
  std::vector<Vec3d> points;  // z = 0 in 2D files
  bool closed = false;
  int dimension = 2;  // coordinates per point line: 2 or 3
};

// Parses `data`; errors read "NAME:LINE: what is wrong" (or "NAME: ..." for the whole file).
// Memory is bounded by the input: one point per line of at least two characters.
Expected<PolylineText> parsePolylineText(std::span<const uint8_t> data, const std::string& name);
Expected<PolylineText> readPolylineFile(const std::string& path);
// The file format again, shortest round-trip numbers: parsePolylineText(writePolylineText(p))
// gives p back bit for bit.
std::string writePolylineText(const PolylineText& polyline);

struct PolylineReductionResult {
  PolylineText polyline;       // the kept points, in order along the polyline
  std::vector<uint32_t> kept;  // their indices in the input file's point list
  size_t input_points = 0;
};

// Reduces a polyline to `keep` points (all of them when it has fewer). Errors: `keep` below the
// minimum (2 open, 3 closed).
Expected<PolylineReductionResult> reducePolylineText(const PolylineText& polyline, size_t keep);
// What the CLI calls: readPolylineFile, then reducePolylineText.
Expected<PolylineReductionResult> reducePolylineFile(const std::string& path, size_t keep);

}  // namespace tessera
