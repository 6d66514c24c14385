// BSP tree of convex polygons in 3D — seed 004 slides 32–35 ("Binary Space Partitioning": the
// key observation that polygons are painted in the right order if, for each polygon P, those on
// the far side of P go first, then P, then those in front; makeBSP; "choose five candidates,
// keep the one that splits the fewest polygons"; showBSP) and seed 000 "Optimization
// structures" (BSP: arbitrary splitting planes, as balanced as possible; "BSP in Painter's
// Algorithm": at every plane visit first the half-space the camera is not in, so a frame's sort
// becomes an O(n) traversal).
//
// Build. Every node's plane is the plane of one input polygon, the splitter, chosen among
// `candidates` polygons of the node's list, evenly spaced in it, as the one minimising
//   score = split_weight · (polygons it would split) + balance_weight · |front − back|
// (a polygon it would split counted on both sides).
// Each polygon of the list is classified against the splitter by the exact orientation
// predicate orient3d(a, b, c, v) of its vertices v against the splitter's reference triangle
// (a, b, c: three vertices of the splitter's input polygon), so front, back, on-plane and
// spanning are exact decisions on the input numbers. A polygon whose input plane is the
// splitter's (its own reference triangle is exactly coplanar with it) is "coplanar" and joins
// the node's own list, whichever way it faces; a spanning polygon is cut in two, the new
// vertices computed in double on the edges whose endpoints have strictly opposite signs
// (vertices exactly on the plane go to both pieces, so a plane through a vertex cuts there and
// makes no extra piece). The intersection on an edge is computed from its lexicographically
// smaller endpoint, so two polygons sharing an edge get the same new vertex.
//
// Slivers. Rounding can make a cut whose one side is (nearly) nothing: a vertex a hair off the
// plane gives a piece of almost zero area. Such a split (smaller piece below `sliver_area` times
// the polygon's area) is not made: the whole polygon goes to the side of its larger piece, so no
// zero-area fragment is ever kept and no area is lost; the part on the wrong side is below the
// tolerance.
//
// Input rules. Polygons are convex and planar (vertices in order around the boundary, either
// winding). A polygon with fewer than three vertices, or whose vertices are all collinear
// (exactly: no three of them span a plane), is degenerate: it is skipped — it gets no
// fragment — and counted in BspStats::degenerate_skipped. A vertex that is not finite, or a
// coordinate outside the range where the exact predicates are exact (0 or 2^−300 ≤ |x| ≤
// 2^300), is an error naming the polygon, the vertex and the value; so are inconsistent offsets
// or ids.
//
// Output. Flat arrays: nodes (children by index), the fragments each node holds (contiguous per
// node), their vertices, and each fragment's split history (the chain of cuts that made it from
// its input polygon: which node's plane, which side), which lets a caller re-derive exactly
// which part of the input polygon a fragment is — the hidden-surface BSP method uses it to
// share out the input triangle's pixels among its fragments with no gap and no overlap.
//
// Traversal. Back to front or front to back from a point (perspective) or from infinity along
// a direction (orthographic), in O(nodes + fragments), every fragment exactly once, with an
// explicit stack (its size is bounded by twice the tree depth, the depth by the input count).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/plane.h"

namespace tessera {

inline constexpr uint32_t kBspNone = UINT32_MAX;

struct BspOptions {
  int candidates = 5;          // splitter candidates per node (seed 004: "choose five")
  double split_weight = 8;     // weight of each polygon the splitter would cut
  double balance_weight = 1;   // weight of |front − back|
  double sliver_area = 1e-10;  // a cut leaving a piece below this fraction of the area is not made
};

struct BspNode {
  Planed plane;                 // unit normal: the positive side is the front
  uint32_t polygon = kBspNone;  // the input polygon whose plane this is (BspTree::reference)
  uint32_t front = kBspNone;    // child nodes, kBspNone if empty
  uint32_t back = kBspNone;
  uint32_t first_fragment = 0;  // its coplanar fragments: fragments[first, first + count)
  uint32_t fragment_count = 0;
};

struct BspFragment {
  uint32_t id = 0;            // the input polygon's payload
  uint32_t polygon = 0;       // the input polygon's index
  uint32_t first_vertex = 0;  // BspTree::vertices[first_vertex, first_vertex + vertex_count)
  uint32_t vertex_count = 0;
  uint32_t node = 0;        // the node that holds it
  uint32_t cut = kBspNone;  // the last cut of its split history (BspTree::cuts), or none
};

// One step of a fragment's split history: the input polygon (or the piece `parent` made of it)
// was cut by `node`'s plane and this is the side (+1 front, −1 back) the fragment is on.
struct BspCut {
  uint32_t parent = kBspNone;  // the earlier cut of the same polygon, or kBspNone
  uint32_t node = 0;
  int32_t side = 1;
};

struct BspStats {
  uint64_t input_polygons = 0;
  uint64_t degenerate_skipped = 0;  // fewer than 3 vertices or all collinear: no fragment
  uint64_t nodes = 0;
  uint64_t fragments = 0;        // = input polygons − degenerate + splits
  uint64_t splits = 0;           // polygons cut in two
  uint64_t slivers_avoided = 0;  // cuts not made because one piece would have had ~zero area
  uint32_t depth = 0;            // nodes on the longest root-to-leaf path
};

struct BspTree {
  std::vector<BspNode> nodes;  // nodes[root] is the root
  uint32_t root = kBspNone;    // kBspNone: no polygons
  std::vector<BspFragment> fragments;
  std::vector<Vec3d> vertices;
  std::vector<BspCut> cuts;
  // Per input polygon: the three vertices whose exact orientation defines its plane (zero for a
  // degenerate polygon).
  std::vector<std::array<Vec3d, 3>> reference;
  BspStats stats;

  std::span<const Vec3d> fragmentVertices(const BspFragment& f) const {
    return {vertices.data() + f.first_vertex, f.vertex_count};
  }
};

// Builds the tree of polygons i = 0 … offsets.size() − 2, polygon i being
// vertices[offsets[i], offsets[i + 1]) (counts → offsets → data); ids is empty (payload = the
// polygon's index) or holds one payload per polygon. Cost: O(candidates · n · depth) orient3d
// evaluations (the exact path only runs for (nearly) coplanar vertices).
Expected<BspTree> buildBsp(std::span<const Vec3d> vertices, std::span<const uint32_t> offsets,
                           std::span<const uint32_t> ids = {}, const BspOptions& options = {});
Expected<BspTree> buildBsp(std::span<const Vec3f> vertices, std::span<const uint32_t> offsets,
                           std::span<const uint32_t> ids = {}, const BspOptions& options = {});

// Where the viewer is: at a point (perspective), or at infinity behind a view direction
// (orthographic: every ray runs along `direction`).
struct BspViewer {
  Vec3d point{0, 0, 0};
  Vec3d direction{0, 0, 0};  // non-zero: the viewer is at infinity
  static BspViewer at(const Vec3d& p) { return {p, {0, 0, 0}}; }
  static BspViewer along(const Vec3d& d) { return {{0, 0, 0}, d}; }
};

enum class BspOrder { kBackToFront, kFrontToBack };

// The side of node's plane the viewer is on: +1 front, −1 back, 0 on the plane (exact for a
// point viewer: orient3d against the node's reference triangle).
int bspViewerSide(const BspTree& tree, const BspNode& node, const BspViewer& viewer);

// Writes the index of every fragment once, in the order (back to front: at each node first the
// subtree on the far side of the viewer, then the node's own fragments, then the near subtree;
// a viewer on the plane takes the back subtree as the far one). Returns the count written
// (tree.fragments.size()); out must hold that many.
size_t bspTraverse(const BspTree& tree, const BspViewer& viewer, BspOrder order,
                   std::span<uint32_t> out);
std::vector<uint32_t> bspTraverse(const BspTree& tree, const BspViewer& viewer, BspOrder order);

}  // namespace tessera
