// View-dependent refinement over a P-quadtree — seed 001 (Ji, Wu, Li, Liu) §3.2 (P-quadtree and
// LOD atlas), §4.2 (P-quadtree construction: node error, bounding sphere, normal cone; the
// restricted quadtree across nephews and chart borders), §4.3 (LOD atlas: every level stacked in
// one flat array, the index map of parents), §5.1 (LOD selection per node, in parallel: the
// parent's test, the node's own test, normal-cone back-face culling α + β + θ < π/2), §5.2 (node
// triangulation: a 9-vertex fan per node, an edge vertex moved onto its corner when the adjacent
// nephews are not selected), and §6's baseline "tree traversing on CPU". All on the CPU: the
// fragment-program pass is a parallel loop over the node array, the vertex-program pass a
// parallel fill of a TriangleMesh.
//
// Nodes. A chart of side n = 2^m + 1 has levels 0 … m−1; node (l, i, j), 0 ≤ i, j < 2^l, covers
// the square of side s = 2^(m−l) cells at (u0, v0) = (i·s, j·s) and is the 3 × 3 block of samples
// u0 + {0, s/2, s} × v0 + {0, s/2, s}. Fan numbering (seed Fig. 5/9): 0 the centre, then
// counter-clockwise in (u, v) 1 bottom midpoint, 2 bottom-right corner, 3 right midpoint, 4
// top-right, 5 top midpoint, 6 top-left, 7 left midpoint, 8 bottom-left; midpoint 2k+1 lies on
// side k (ChartSide) and, when inactive, is moved onto corner 2k+2 (the seed's "vertex 1 to
// corner 2, 3 to 4"). Level m−1 nodes (3 × 3 samples) are the leaves.
//
// LOD atlas. Nodes are stored level-major: all charts' level 0, then all level 1, …; inside a
// level a chart's 4^l nodes in Morton order (index = offset(l, chart) + interleave(i, j), i in the
// even bits). So level 0 sits at the origin as in the seed's Fig. 7, a parent always precedes its
// children, the four children of a node are contiguous (child (a, b) at first + a + 2b), and the
// index map (parents()) is one uint32 per node (kNoNode for roots). The first nephew across each
// side (across chart borders too) is tabulated per node; the second is a fixed step from it.
//
// Node data (in object units):
//  - error: the largest distance from a covered full-resolution sample to the node's fan at the
//    same (u, v), over every fan the triangulation can make (each side's midpoint active or
//    not); on a height field this is the vertical deviation. Then restricted, bottom-up: error ≥
//    the children's and ≥ the adjacent nephews' (the children of the same-level neighbour that
//    touch the shared side, found in the neighbouring chart across a chart border). A node whose
//    nine samples are not nine distinct surface points (the root of a chart linked to itself)
//    gets error +∞: it is always refined.
//  - bounding sphere: centre = the centre sample; radius ≥ the distance to every covered sample,
//    and ≥ |c − c_k| + r_k + δ for children and adjacent nephews k (nested, with a margin δ).
//  - normal cone: axis and half-angle α holding the face normals of all twelve triangles the fan
//    can make (8 small, 4 with a midpoint collapsed), so a culled node's triangles all face away.
//
// Selection. With κ = P · 2 tan(fovy/2) / H (object error that projects to P pixels per unit of
// distance) and d = clamp(|eye − c| − r, 0, D) the distance from the eye to the node's sphere, a
// node passes when error ≤ κ·d. The cut: node selected ⇔ its parent does not pass (or it is a
// root) and it passes or is a leaf. The test is evaluated in double without a square root as
//   error = 0  or  ( error ≤ κ·D  and  ( |eye − c|² ≥ 4D²  or  (error/κ + r)² ≤ |eye − c|² ) ),
// the same predicate in exact arithmetic (for |eye − c| ≥ 2D the last clause follows from the
// one before, as D ≫ r), with D = 2^20·R (R the atlas radius). Why this is a cut and restricted,
// exactly, in floating point — the lemma: if X's sphere holds Y's with margin δ = 2^−24·R
// (r_X ≥ |c_X − c_Y| + r_Y + δ) and error_X ≥ error_Y, then pass(X) ⇒ pass(Y) as computed.
// Every rounded step is monotone except the two squares, whose relative errors (≤ 3u each, u =
// 2^−53) move the comparison by ≤ 9u·|eye − c| < 18u·D ≈ 2^−29·R ≪ δ while |eye − c| < 2D; beyond
// that the clause is true for X and, as |eye − c_Y| > 2D − 2R ≫ error_Y/κ + r_Y ≤ D + R, for Y.
//  - pass(parent) ⇒ pass(child) (the lemma: children's spheres and errors are nested), so every
//    root-to-leaf path meets the cut exactly once, and the per-node parallel test gives the
//    recursive traversal's cut bit for bit.
//  - adjacent selected nodes differ by ≤ 1 level: if A (level l) and B (level ≥ l+2) were
//    adjacent, B's ancestor B1 at level l+1 is a nephew of A and does not pass; A's sphere holds
//    B1's and error_A ≥ error_B1, so by the lemma A does not pass either: contradiction.
// Back-face culling (cone_cull): a selected node is culled when α + β + θ < π/2, β = asin(r/|v|)
// the half-angle of the cone from the eye around its sphere and θ the angle between the normal
// cone's axis and v = c − eye; evaluated without trigonometry as
// cos θ > sin(α + β) with α + β < π/2.
//
// Triangulation. A midpoint of a selected node is active when a nephew across that side is in
// the cut (selected or culled); by the restriction both nephews are, or neither. Each selected,
// not culled node gives 4 + (active midpoints) triangles; the degenerate ones of the seed's
// moved vertices are dropped. Shared samples are shared vertices (one per surface point, also
// across chart borders), so the mesh is watertight: without culling, only the atlas border is
// boundary, and a closed atlas gives a closed mesh.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/lod/geometry_image.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

inline constexpr uint32_t kNoNode = std::numeric_limits<uint32_t>::max();

struct NodeCoord {
  uint16_t chart = 0;
  uint8_t level = 0;
  uint8_t unused = 0;
  uint16_t i = 0, j = 0;  // column (along u) and row (along v) at that level
  friend bool operator==(const NodeCoord&, const NodeCoord&) = default;
};

// Per-node selection result (one byte per node, the seed's LOD buffer).
enum NodeState : uint8_t {
  kNodeOff = 0,       // not in the cut
  kNodeSelected = 1,  // in the cut and drawn
  kNodeCulled = 2,    // in the cut, culled by its normal cone
};

// The view a selection is made for.
struct LodView {
  Vec3d eye;         // object space of the atlas
  double kappa = 0;  // allowed object-space error per unit of distance, P · 2 tan(fovy/2) / H
  bool cone_cull = true;
};
// κ from a pixel error P, the vertical field of view and the image height. Error for a
// non-finite eye, P ≤ 0, fovy outside (0, π) or H < 1.
Expected<LodView> makeLodView(const Vec3d& eye, double fov_y_radians, int image_height,
                              double pixel_error, bool cone_cull = true);
// (The lod module sits above scene in the module DAG, so a caller with a Camera passes its eye
// and fovy = 2 atan((top − bottom) / (2 near)), as apps/tessera/render.cpp does.)

class PQuadtree {
 public:
  PQuadtree() = default;
  // Builds the tree over a geometry image (validated: validateGeometryImage). Samples shared by
  // linked sides are unified (positions of the lowest-numbered copy, normals averaged); normals
  // are computed when a chart has none. O(samples · levels), parallel per level.
  static Expected<PQuadtree> build(GeometryImage image);

  size_t nodeCount() const { return parent_.size(); }
  size_t chartCount() const { return charts_.size(); }
  int chartSize(int chart) const { return charts_[size_t(chart)].size; }
  int chartLevels(int chart) const { return charts_[size_t(chart)].levels; }
  ChartLink chartLink(int chart, int side) const {
    return charts_[size_t(chart)].links[size_t(side)];
  }
  int levelCount() const { return levels_; }  // the most levels of any chart
  // Nodes of `level` (all charts) are [levelBegin(level), levelBegin(level + 1)).
  uint32_t levelBegin(int level) const { return level_begin_[size_t(level)]; }

  // The LOD atlas maps, one entry per node.
  std::span<const Vec4f> spheres() const { return sphere_; }  // centre xyz, radius w
  std::span<const float> errors() const { return error_; }
  std::span<const Vec4f> cones() const { return cone_; }  // unit axis xyz, half-angle α w (π: none)
  std::span<const uint32_t> parents() const { return parent_; }  // the index map; kNoNode: root
  std::span<const NodeCoord> coords() const { return coord_; }

  uint32_t node(int chart, int level, int i, int j) const;  // kNoNode when out of range
  uint32_t root(int chart) const { return node(chart, 0, 0, 0); }
  bool isLeaf(uint32_t node) const { return leaf_[node] != 0; }
  // Child (2i + a, 2j + b) of a node, kNoNode for a leaf.
  uint32_t child(uint32_t node, int a, int b) const {
    return first_child_[node] == kNoNode ? kNoNode : first_child_[node] + uint32_t(a + 2 * b);
  }
  // The same-level node across `side`, in the neighbouring chart across a linked chart border;
  // kNoNode on the atlas border. `facing` gets that node's side which touches this one.
  uint32_t neighbour(uint32_t node, int side, int* facing = nullptr) const;
  // The two children of neighbour(node, side) that touch the shared side (kNoNode when there is
  // no neighbour or it is a leaf).
  std::array<uint32_t, 2> nephews(uint32_t node, int side) const;

  // Samples: global ids over all charts (chart by chart, v·n + u inside one), and the id of the
  // surface point a sample is (the same for every copy of a sample on linked sides).
  size_t sampleCount() const { return samples_.size(); }
  uint32_t sample(int chart, int u, int v) const {
    return charts_[size_t(chart)].base + uint32_t(v) * uint32_t(charts_[size_t(chart)].size) +
           uint32_t(u);
  }
  uint32_t canonicalSample(uint32_t sample) const { return canonical_[sample]; }
  const Vec3f& position(uint32_t sample) const { return samples_[sample].position; }
  const Vec3f& normal(uint32_t sample) const { return samples_[sample].normal; }
  // The surface points of a node's fan, in fan order (0 centre, 1 … 8 around).
  std::array<uint32_t, 9> fanSamples(uint32_t node) const {
    const NodeCoord& c = coord_[node];
    const int32_t* offset = fan_offset_[size_t(c.level) * charts_.size() + c.chart].data();
    std::array<uint32_t, 9> out;
    for (int r = 0; r < 9; ++r) out[size_t(r)] = uint32_t(int64_t(centre_[node]) + offset[r]);
    // Only samples on a chart border can be copies of another chart's (or side's) samples.
    if (border_[node] != 0)
      for (uint32_t& id : out) id = canonical_[id];
    return out;
  }

  // The selection test of a node for a view (shared by both selections; see the header).
  bool passes(uint32_t node, const LodView& view) const;
  // The object-space error a node may have for `view`: κ · d.
  double allowedError(uint32_t node, const LodView& view) const;
  // Whether the normal cone of a node faces away from the eye entirely (α + β + θ < π/2).
  bool backFacing(uint32_t node, const Vec3d& eye) const;
  double distanceLimit() const { return distance_limit_; }  // D

 private:
  struct ChartInfo {
    int size = 0;
    int levels = 0;
    uint32_t base = 0;  // first sample id
    std::array<ChartLink, 4> links{};
  };
  friend class LodTriangulator;
  friend void selectNodes(const PQuadtree&, const LodView&, std::span<uint8_t>);

  std::vector<ChartInfo> charts_;
  int levels_ = 0;
  std::vector<uint32_t> level_begin_;   // levels_ + 1 entries
  std::vector<uint32_t> level_offset_;  // [level · charts + chart], kNoNode when none
  struct SampleData {  // interleaved: a vertex the triangulation copies is one cache line
    Vec3f position;
    Vec3f normal;
  };
  std::vector<SampleData> samples_;
  std::vector<uint32_t> canonical_;
  std::vector<Vec4f> sphere_;
  std::vector<float> error_;
  std::vector<Vec4f> cone_;
  std::vector<Vec2f> cone_sin_cos_;  // sin α, cos α
  std::vector<uint32_t> parent_;
  std::vector<NodeCoord> coord_;
  std::vector<uint8_t> leaf_;
  std::vector<uint32_t> first_child_;  // kNoNode for leaves
  std::vector<uint32_t> nephew_;       // 4 per node, by side: the first nephew there, or kNoNode
  std::vector<uint8_t> facing_;        // the neighbour's side facing this node, 2 bits per side
  std::vector<uint8_t> border_;        // the chart sides the node touches, bit = ChartSide
  std::vector<uint32_t> centre_;       // the centre sample
  std::vector<std::array<int32_t, 9>> fan_offset_;  // [level · charts + chart]: ring − centre
  double distance_limit_ = 0;

  uint32_t computeNeighbour(uint32_t node, int side, int* facing) const;
};

// The seed's fragment-program pass: every node tested on its own, in parallel — discarded when
// its parent passes, else selected when it passes (or is a leaf), then culled by its normal cone
// when view.cone_cull. Writes a NodeState per node into `state` (nodeCount() bytes). The same
// bytes for any thread count. The four siblings of a family share one evaluation of their
// parent's test (they are contiguous), which is the seed's per-fragment parent test computed
// once instead of four times; a node's own test runs only when its parent fails.
void selectNodes(const PQuadtree& tree, const LodView& view, std::span<uint8_t> state);

// The baseline: the recursive top-down traversal from every chart's root, stopping at the first
// node that passes (or at a leaf). Single-threaded; the same bytes as selectNodes.
void selectNodesRecursive(const PQuadtree& tree, const LodView& view, std::span<uint8_t> state);

struct TriangulateStats {
  size_t nodes = 0;  // selected and not culled
  size_t vertices = 0;
  size_t triangles = 0;
};

// The seed's vertex-program pass, on the CPU: the selected nodes' fans into one TriangleMesh with
// positions and normals. Keeps its scratch memory between calls (one object per thread of the
// caller).
// Passes, each a parallel loop over fixed chunks (so the output is the same for any thread
// count): compact the nodes of the cut (counts per chunk, prefix sums, fill); every node finds
// its active midpoints (the state of the nephews across each side) and the vertices it owns,
// counts them and its triangles; prefix sums give every node its output ranges; every node
// writes its owned vertices; every drawn node writes its fan.
//
// Ownership, without atomics or per-sample marks (unless nodes are culled): the cut's half-open
// squares [u0, u0 + s) × [v0, v0 + s) (closed on the chart's top and right border) partition the
// chart, and by the restriction every surface point the cut uses inside a node's half-open square
// is one of that node's own fan points; so a node owns its centre, its bottom-left corner, its
// bottom and left midpoints when active, and on the chart's right/top border the corners and
// midpoints there. A point shared by several charts (or sides of one chart) is owned in the copy
// that represents it (the lowest sample id). Culled nodes own points too but emit only those a
// drawn node uses (marked per sample), so no vertex is unreferenced. Vertices come in node order.
class LodTriangulator {
 public:
  // `state` from selectNodes or selectNodesRecursive (any restricted cut works). With
  // `triangle_nodes` set, it gets the node of every triangle.
  TriangulateStats triangulate(const PQuadtree& tree, std::span<const uint8_t> state,
                               TriangleMesh& out, std::vector<uint32_t>* triangle_nodes = nullptr);

 private:
  std::vector<uint32_t> vertex_;  // per sample: its output vertex, valid for owned samples
  std::vector<uint8_t> needed_;   // per sample: used by a drawn node that does not own it (all 0
                                  // between calls; only written when some node is culled)
  std::vector<uint32_t> list_;    // selected nodes
  std::vector<uint16_t> masks_;   // per listed node: ring r used (bit r − 1), owned (bit r + 7)
  std::vector<uint32_t> vertex_offset_, triangle_offset_;
  std::vector<uint32_t> chunk_counts_, chunk_vertices_, chunk_triangles_;
};

// Convenience: a fresh triangulator.
TriangleMesh triangulateSelection(const PQuadtree& tree, std::span<const uint8_t> state,
                                  std::vector<uint32_t>* triangle_nodes = nullptr);

}  // namespace tessera
