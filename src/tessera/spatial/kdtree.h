// kd-trees: over items with bounding boxes (the triangles of a mesh, or any boxes), and over
// points — seed 000 "Optimization structures" → "KD Trees" ("alternate splits along the
// dimensions … the splitting plane is usually chosen in a way that splits the set of objects
// into two subsets of (nearly) the same size") and "Comparison" (kd-tree: better balancing than
// octrees, fast traversal, tree construction more complex).
//
// Item tree (KdTree). A binary tree of axis-aligned splitting planes over the items' bounding
// box. Three ways to place a node's plane (KdSplit):
//   kSpatialMedian  the seed's alternating axes (x, y, z by depth; an axis the cell is flat on,
//                   or whose plane every item straddles, is passed over for the next one), at
//                   the middle of the cell;
//   kObjectMedian   the same axes, at the median of the items' box centres: the seed's balanced
//                   subsets (the middle of the cell when the median is not strictly inside);
//   kSah            the surface area heuristic (Goldsmith–Salmon, MacDonald–Booth; as in pbrt's
//                   kd-tree): over `sah_bins` − 1 planes per axis, the one minimising
//                     C(split) = C_trav + C_isect · (A_below · N_below + A_above · N_above) / A
//                   (A the cells' surface areas, N their item counts estimated by binning the
//                   items' box ends); a leaf when no split costs less than C_isect · N.
// An item is stored in the child below when its box reaches x[axis] ≤ split and in the child
// above when it reaches x[axis] ≥ split, so straddling items are in both (touching counts) and
// all items live in leaves (octree.h explains the choice).
//
// Layout. One flat node array (axis, split, child, item range), built breadth first and stored
// depth first (a child pair near its parent); the two children of an inner node are adjacent
// (below at child, above at child + 1), a leaf owns items()[first, first + count). Cell boxes
// are not stored: the traversals split parameter intervals (rays) or test against the planes
// (boxes).
//
// Invariants and bounds. Depth ≤ max_depth ≤ kKdMaxDepth (default 8 + 1.3 log2 n, pbrt-v4's
// rule). A split is made only when its plane lies strictly inside the cell and it does not send
// every item to both sides; as in the octree, cells are split breadth first within a budget of
// max_duplication × (stored items) references. So identical items stop splitting at once (they
// all straddle the plane through their point), and memory is bounded for any input.
//
// Costs. Build O(R · depth) for R stored references (SAH: the binning is O(items) per cell per
// axis). Box query: the cells whose slabs the box reaches, O(cells + k log k). Ray: the ordered
// front/back walk — at each plane the ray's parameter interval [t0, t1] is cut at the plane's
// t into a near and a far part, the far part waits on a stack (≤ depth entries) — that stops at
// the first leaf holding a hit inside its interval (octree.h "Conservative traversal": the
// plane is padded like the cells there, so the answer equals the brute force, with the one
// ill-conditioned exception named there); in a leaf, a triangle is tested only when the ray
// enters its box before the best hit.
//
// Point tree (KdPointTree). A kd-tree over points, split at the median point of the axis of
// largest extent (so a node of n points has children of ⌊n/2⌋ and ⌈n/2⌉ points, and the depth
// is at most ⌈log2 n⌉ whatever the points; a node whose points all coincide is a leaf), leaves of
// ≤ leaf_points points (more only when they coincide) stored contiguously in tree order. k-nearest
// and radius queries walk the nearer child first and skip a subtree whose cell lies farther than
// the current k-th distance (or the radius). Distances are compared as computed squared distances,
// ties broken by the smaller point index; the cell bound is the squared distance to the cell box
// summed in the same order as a point's (x, y, z), which by monotonicity of rounding never exceeds
// the computed distance of a point in the cell — so the answers equal a brute-force scan exactly.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/ray.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/spatial/octree.h"  // MeshHit, MeshItems, the skip rule, padded rays

namespace tessera {

enum class KdSplit : uint8_t { kSpatialMedian, kObjectMedian, kSah };

inline constexpr uint32_t kKdMaxDepth = 48;

struct KdTreeOptions {
  KdSplit split = KdSplit::kSah;
  uint32_t max_items = 2;     // a cell with at most this many items is a leaf (≥ 1)
  uint32_t max_depth = 0;     // 0: 8 + 1.3 log2 n; at most kKdMaxDepth
  float max_duplication = 4;  // stored references ≤ this × stored items (≥ 1)
  // SAH only.
  uint32_t sah_bins = 32;       // candidate planes per axis + 1 (2 … 256)
  float traversal_cost = 1;     // C_trav, > 0
  float intersection_cost = 2;  // C_isect, > 0 (in the same unit)
};

class KdTree {
 public:
  struct Node {
    float split = 0;                // inner: the plane x[axis] = split
    uint8_t axis = kLeaf;           // 0, 1, 2, or kLeaf
    uint32_t child = 0;             // inner: below at child, above at child + 1
    uint32_t first = 0, count = 0;  // leaf: items()[first, first + count)
    static constexpr uint8_t kLeaf = 3;
    bool isLeaf() const { return axis == kLeaf; }
  };

  // Over the triangles of a mesh (ray queries available). Errors: see meshItems(), options
  // out of range.
  static Expected<KdTree> build(const TriangleMesh& mesh, const KdTreeOptions& options = {});
  // Over boxes (box queries only). Errors: options out of range, too many boxes.
  static Expected<KdTree> build(std::span<const Aabb> boxes, const KdTreeOptions& options = {});

  // Items whose box overlaps `query` (closed), ascending, each once. `out` is overwritten.
  void overlapping(const Aabb& query, std::vector<uint32_t>& out) const;
  std::vector<uint32_t> overlapping(const Aabb& query) const;
  // Closest triangle hit with t in [0, t_max] (equal to closestHitBruteForce); mesh trees only.
  std::optional<MeshHit> closestHit(const Ray& ray,
                                    float t_max = std::numeric_limits<float>::infinity()) const;
  bool anyHit(const Ray& ray, float t_max = std::numeric_limits<float>::infinity()) const;

  const Aabb& bounds() const { return bounds_; }          // of the stored items (empty if none)
  std::span<const Node> nodes() const { return nodes_; }  // empty for an empty tree
  std::span<const uint32_t> items() const { return items_; }
  uint32_t depth() const { return depth_; }
  size_t itemCount() const { return item_count_; }
  size_t skippedCount() const { return skipped_; }
  bool hasTriangles() const { return !triangles_.empty(); }
  std::span<const Aabb> itemBoxes() const { return boxes_; }
  std::span<const Triangle3> triangles() const { return triangles_; }

 private:
  static Expected<KdTree> make(std::vector<Aabb> boxes, std::vector<Triangle3> triangles,
                               const KdTreeOptions& options);

  std::vector<Node> nodes_;
  std::vector<uint32_t> items_;
  std::vector<Aabb> boxes_;
  std::vector<Triangle3> triangles_;
  Aabb bounds_;
  float scene_abs_ = 0;
  uint32_t depth_ = 0;
  size_t item_count_ = 0, skipped_ = 0;
};

// ---- Points -----------------------------------------------------------------------------------

struct KdPointTreeOptions {
  uint32_t leaf_points = 8;  // ≥ 1
};

// A neighbour: the point's index and its squared distance lengthSquared(point − query).
struct PointNeighbour {
  uint32_t index = 0;
  float distance_squared = 0;
  bool operator==(const PointNeighbour&) const = default;
};

// The order of neighbours: smaller squared distance, then smaller index.
constexpr bool isNearer(const PointNeighbour& a, const PointNeighbour& b) {
  return a.distance_squared < b.distance_squared ||
         (a.distance_squared == b.distance_squared && a.index < b.index);
}

class KdPointTree {
 public:
  struct Node {
    float split = 0;
    uint8_t axis = kLeaf;
    uint32_t child = 0;  // inner: below (x[axis] ≤ split) at child, above (≥ split) at child + 1
    uint32_t first = 0, count = 0;  // every node: its points are points()[first, first + count)
    static constexpr uint8_t kLeaf = 3;
    bool isLeaf() const { return axis == kLeaf; }
  };

  // Points with a non-finite coordinate are skipped (never returned). Errors: leaf_points 0,
  // more than kMaxSpatialItems points.
  static Expected<KdPointTree> build(std::span<const Vec3f> points,
                                     const KdPointTreeOptions& options = {});

  // The k nearest points (fewer if the tree has fewer), nearest first (isNearer order). A
  // non-finite query gives none.
  void nearest(const Vec3f& query, uint32_t k, std::vector<PointNeighbour>& out) const;
  std::vector<PointNeighbour> nearest(const Vec3f& query, uint32_t k) const;
  // Indices of the points with lengthSquared(point − query) ≤ radius · radius, ascending. A
  // negative or NaN radius, or a non-finite query, gives none.
  void withinRadius(const Vec3f& query, float radius, std::vector<uint32_t>& out) const;
  std::vector<uint32_t> withinRadius(const Vec3f& query, float radius) const;

  std::span<const Node> nodes() const { return nodes_; }
  std::span<const Vec3f> points() const { return points_; }  // in tree order
  uint32_t pointIndex(uint32_t i) const { return ids_[i]; }  // input index of points()[i]
  const Aabb& bounds() const { return bounds_; }
  uint32_t depth() const { return depth_; }
  size_t skippedCount() const { return skipped_; }

 private:
  std::vector<Node> nodes_;
  std::vector<Vec3f> points_;
  std::vector<uint32_t> ids_;
  Aabb bounds_;
  uint32_t depth_ = 0;
  size_t skipped_ = 0;
};

}  // namespace tessera
