// Octree over items with bounding boxes (the triangles of a mesh, or any boxes) — seed 000
// "Optimization structures" → "Quadtree / Octree" ("we iteratively subdivide the space into
// equal sized cells until each cell contains at most n objects or a maximal refinement level is
// reached; in the leaf cells we then store indices to the enclosed objects") and "Comparison"
// (octree: easy and fast subdivision, no balancing, so slower traversal than a kd-tree).
//
// Structure. The root cell is the cube of side max(extent) at the items' lower corner (scene
// independent subdivision, as the seed says); a cell splits at its centre into eight equal
// children. Nodes are one flat array, built breadth first and stored depth first (a child group
// near its parent): an inner node's eight children are contiguous at `child` (octant bit 0 =
// upper x half, bit 1 = upper y, bit 2 = upper z), a leaf owns the range items()[first, first +
// count). Cell boxes are not stored: a child's box is computed from its parent's by childCell(),
// bit for bit the same in build and queries.
//
// Straddling items. An item whose box overlaps several children (closed boxes: touching counts)
// is stored in every one of them. The alternative — keeping it in the inner node — makes rays
// test the big items of every cell they pass through and gives no leaf-local answer; duplication
// keeps all items in leaves, so a ray's front-to-back walk over leaves can stop at the first
// leaf that holds a hit. The cost is memory and duplicate answers: box queries deduplicate
// (sort + unique); a ray may meet a duplicated triangle in several leaves, where its box test
// (detail::offerStoredTriangle) usually rejects it as entered beyond the best hit.
//
// Invariants. Every item in a leaf overlaps the leaf's cell (closed); every item overlapping a
// leaf's cell is in that leaf, unless it was skipped (below). Depth ≤ options.max_depth ≤
// kOctreeMaxDepth. A cell is split only when it holds more than max_items items, is not at
// max_depth, has a positive side whose centre is representable strictly inside it, and the split
// keeps the stored references within the budget: cells are split breadth first, and a split that
// would raise the total number of stored references past max_duplication × (stored items) is
// not made. So memory is bounded for any input — identical items, which straddle every split of
// the point they sit on, or one huge item over everything — and the tree is never deeper than
// max_depth however many items coincide.
//
// Costs. Build O(R · depth) for R stored references (R ≤ max_duplication · n). A box query
// visits the cells overlapping the box, then sorts its k answers: O(cells + k log k). A ray
// visits the cells it passes through front to back and stops once the next cell starts beyond
// the best hit; in a leaf, a triangle is tested only when the ray enters its box before the best
// hit.
//
// The first half of this header is shared by the octree, the kd-tree (kdtree.h) and the uniform
// grid (uniform_grid.h): the hit record, the items of a mesh, the skip rule, the brute-force
// references all three equal exactly, and the conservative ray/box clipping they traverse with.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/intersect_linear.h"
#include "tessera/geometry/ray.h"
#include "tessera/geometry/triangle.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

// ---- Shared by the octree, kd-tree and uniform grid -------------------------------------------

// Item ids are uint32 and reference counts stay below 2^32: at most this many items per structure.
inline constexpr size_t kMaxSpatialItems = size_t(1) << 28;

// A ray's hit on a mesh triangle: the ray parameter t, the triangle number and the barycentrics
// of geometry/intersect_linear.h's TriangleHit (the point is triangles[triangle].at(u, v)).
struct MeshHit {
  float t = 0;
  uint32_t triangle = 0;
  float u = 0, v = 0;
  bool operator==(const MeshHit&) const = default;
};

// The order in which hits compete: smaller t, then the smaller triangle number. The closest hit
// of every structure is the minimum in this order over all triangles the watertight test
// (findIntersection(LinearT, TriangleT)) hits on [0, t_max], so it is the brute force's answer
// bit for bit, whatever order the traversal tests triangles in.
constexpr bool isCloser(const MeshHit& a, const MeshHit& b) {
  return a.t < b.t || (a.t == b.t && a.triangle < b.triangle);
}

// The skip rule of every structure in this module: an item whose box is empty or has a
// non-finite coordinate (NaN, ±∞ — such as a triangle with a NaN vertex) is not stored, and no
// query returns it. (The watertight test never hits a triangle with a non-finite vertex, so for
// ray queries skipping changes nothing; for box queries it is the rule the references follow.)
inline bool isStorable(const Aabb& box) {
  return isFinite(box.min) && isFinite(box.max) && !box.isEmpty();
}

// A mesh as items: triangle t and its bounding box at index t (an empty box when a vertex is not
// finite, so the triangle is skipped). Errors: an index count that is not a multiple of 3, an
// index outside the vertices, more than kMaxSpatialItems triangles.
struct MeshItems {
  std::vector<Triangle3> triangles;
  std::vector<Aabb> boxes;
};
Expected<MeshItems> meshItems(const TriangleMesh& mesh, const char* what);

// The references the structures are tested against: every triangle (or box) in index order.
std::optional<MeshHit> closestHitBruteForce(std::span<const Triangle3> triangles, const Ray& ray,
                                            float t_max = std::numeric_limits<float>::infinity());
bool anyHitBruteForce(std::span<const Triangle3> triangles, const Ray& ray,
                      float t_max = std::numeric_limits<float>::infinity());
// Ids of the storable boxes that overlap `query` (closed), ascending.
std::vector<uint32_t> overlappingBruteForce(std::span<const Aabb> boxes, const Aabb& query);

namespace detail {

// Conservative traversal. The watertight test decides a hit on the ray after rounding its
// shear transform, so a hit it reports may lie a few ulps of max(|vertex − origin|) outside the
// triangle, and hence outside every cell holding the triangle, and its t may differ from the
// exact one by a few ulps of that distance over |direction|∞. For the structures to return
// exactly the brute force's answer, every cell test of a traversal uses the cell grown by
//   pad = kTraversalPadUlps · ε · (max |scene coordinate| + |origin|∞)
// (plus a floor against underflow). Growing a box by pad moves the ray's entry parameter at
// least pad / |direction|∞ earlier, which covers the rounding of the hit's t and of the slab
// parameters with a wide margin (those errors are ≲ 16 ε · the same distance); so a cell
// holding a triangle that the watertight test hits at t is entered at or before t, and skipping
// cells whose (grown) entry is beyond the best hit never loses a better or tied hit. The same
// holds for each stored triangle's own grown box, which the queries test before the triangle.
// One case escapes any such bound: a triangle seen almost exactly edge-on (its projection along
// the ray thinner than ~ε of its size), where the edge functions cancel and the reported t may
// lie anywhere in the triangle's depth range along the ray; there a traversal may keep a hit
// the brute force ranks behind the ill-conditioned one. (The watertight test rejects exactly
// edge-on triangles; the randomized tests, axis-parallel lattice rays included, never met the
// near case.)
inline constexpr float kTraversalPadUlps = 128;

struct PaddedRay {
  Vec3f origin, direction, inv_direction;  // inv_direction[i] = 1 / direction[i] (0 when 0)
  float t_max = 0;
  float pad = 0;
};

// Prepares a ray for traversal; false when no triangle can be hit: a non-finite origin or
// direction, a zero direction, t_max < 0 or NaN (the watertight test's own "no" cases).
bool padRay(const Ray& ray, float t_max, float scene_abs, PaddedRay& out);

// The largest |coordinate| of a box (the scene's scale for the pad).
float maxAbsCoordinate(const Aabb& box);

// The ray's parameter interval inside the box [lo − pad, hi + pad], clipped to [0, t_max];
// false when empty. Slabs by reciprocal multiplication (the pad covers its extra rounding); an
// axis the ray does not move along is inside or not as the origin is.
inline bool clipPadded(const PaddedRay& r, const Vec3f& lo, const Vec3f& hi, float& t0, float& t1) {
  float a0 = 0, a1 = r.t_max;
  for (int i = 0; i < 3; ++i) {
    const float l = lo[i] - r.pad, h = hi[i] + r.pad;
    if (r.direction[i] == 0) {
      if (r.origin[i] < l || r.origin[i] > h) return false;
      continue;
    }
    float u = (l - r.origin[i]) * r.inv_direction[i];
    float v = (h - r.origin[i]) * r.inv_direction[i];
    if (u > v) std::swap(u, v);
    a0 = std::max(a0, u);
    a1 = std::min(a1, v);
  }
  if (!(a0 <= a1)) return false;
  t0 = a0;
  t1 = a1;
  return true;
}

// Tests one triangle and keeps the closer hit (isCloser).
inline void offerTriangle(const LinearT<float>& line, const Triangle3& tri, uint32_t id,
                          std::optional<MeshHit>& best) {
  if (const auto h = findIntersection(line, tri)) {
    const MeshHit m{h->t, id, h->u, h->v};
    if (!best || isCloser(m, *best)) best = m;
  }
}

// Tests a stored triangle unless the ray misses its box grown by the pad, or enters that box
// beyond the best hit: the same conservative argument as for cells, so nothing the watertight
// test would report as better or tied is skipped, and a box test (a few dozen instructions)
// replaces most triangle tests (a few hundred).
inline void offerStoredTriangle(const PaddedRay& r, const LinearT<float>& line,
                                const Triangle3& tri, const Aabb& box, uint32_t id,
                                std::optional<MeshHit>& best) {
  float t0, t1;
  if (!clipPadded(r, box.min, box.max, t0, t1) || (best && t0 > best->t)) return;
  offerTriangle(line, tri, id, best);
}
inline bool testStoredTriangle(const PaddedRay& r, const LinearT<float>& line, const Triangle3& tri,
                               const Aabb& box) {
  float t0, t1;
  return clipPadded(r, box.min, box.max, t0, t1) && testIntersection(line, tri);
}

inline LinearT<float> rayLinear(const Ray& ray, float t_max) {
  return {ray.origin, ray.direction, 0.0f, t_max};
}

// Renumbers a tree built breadth first (inner nodes with K consecutive children at `child`,
// leaves owning items[first, first + count), the root at 0) into depth-first order: child
// groups are numbered in the order a preorder walk meets their parents, so a descent through
// first children reads adjacent memory, and the leaves' items are rewritten in the new leaf
// order. The tree's shape and every leaf's item list are unchanged. O(nodes + items).
template <uint32_t K, typename Node>
void toDepthFirstOrder(std::vector<Node>& nodes, std::vector<uint32_t>& items) {
  if (nodes.empty()) return;
  std::vector<Node> out;
  out.reserve(nodes.size());
  std::vector<uint32_t> out_items;
  out_items.reserve(items.size());
  out.push_back(nodes[0]);
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0, 0}};  // (old, new) index
  while (!stack.empty()) {
    const auto [old_index, new_index] = stack.back();
    stack.pop_back();
    Node& n = out[new_index];
    if (n.isLeaf()) {
      const uint32_t first = uint32_t(out_items.size());
      out_items.insert(out_items.end(), items.begin() + n.first, items.begin() + n.first + n.count);
      n.first = first;
      continue;
    }
    const uint32_t old_child = nodes[old_index].child, child = uint32_t(out.size());
    out[new_index].child = child;  // (n may dangle after the insert below)
    out.insert(out.end(), nodes.begin() + old_child, nodes.begin() + old_child + K);
    for (uint32_t k = K; k-- > 0;) stack.push_back({old_child + k, child + k});
  }
  nodes = std::move(out);
  items = std::move(out_items);
}

}  // namespace detail

// ---- Octree -----------------------------------------------------------------------------------

inline constexpr uint32_t kOctreeMaxDepth = 20;

struct OctreeOptions {
  uint32_t max_items = 8;   // a cell with more items is split (the seed's n), ≥ 1
  uint32_t max_depth = 10;  // the seed's maximal refinement level, ≤ kOctreeMaxDepth
  // Stored references ≤ max_duplication × stored items (≥ 1): the memory bound.
  float max_duplication = 4;
};

class Octree {
 public:
  struct Node {
    uint32_t child = 0;  // inner: children at child … child + 7; 0 for a leaf (0 is the root)
    uint32_t first = 0, count = 0;  // leaf: items()[first, first + count)
    bool isLeaf() const { return child == 0; }
  };

  // Over the triangles of a mesh (item i = triangle i; ray queries available). Errors: see
  // meshItems(), and options out of range.
  static Expected<Octree> build(const TriangleMesh& mesh, const OctreeOptions& options = {});
  // Over boxes (item i = boxes[i]; box queries only). Errors: options out of range, too many
  // boxes.
  static Expected<Octree> build(std::span<const Aabb> boxes, const OctreeOptions& options = {});

  // Items whose box overlaps `query` (closed), ascending, each once. `out` is overwritten.
  void overlapping(const Aabb& query, std::vector<uint32_t>& out) const;
  std::vector<uint32_t> overlapping(const Aabb& query) const;

  // The closest triangle hit with t in [0, t_max] (isCloser order: equal to
  // closestHitBruteForce). Needs a tree built from a mesh.
  std::optional<MeshHit> closestHit(const Ray& ray,
                                    float t_max = std::numeric_limits<float>::infinity()) const;
  // Whether any triangle is hit with t in [0, t_max]; stops at the first.
  bool anyHit(const Ray& ray, float t_max = std::numeric_limits<float>::infinity()) const;

  // The child `octant` (0 … 7) of a cell: split at the centre, (lo + hi)/2 rounded into [lo, hi].
  static Aabb childCell(const Aabb& cell, uint32_t octant);

  const Aabb& bounds() const { return root_; }            // the root cell (empty for an empty tree)
  std::span<const Node> nodes() const { return nodes_; }  // empty for an empty tree
  std::span<const uint32_t> items() const { return items_; }
  uint32_t depth() const { return depth_; }         // of the deepest leaf (root = 0)
  size_t itemCount() const { return item_count_; }  // given to build(), skipped ones included
  size_t skippedCount() const { return skipped_; }
  bool hasTriangles() const { return !triangles_.empty(); }
  std::span<const Aabb> itemBoxes() const { return boxes_; }
  std::span<const Triangle3> triangles() const { return triangles_; }

 private:
  static Expected<Octree> make(std::vector<Aabb> boxes, std::vector<Triangle3> triangles,
                               const OctreeOptions& options);

  std::vector<Node> nodes_;
  std::vector<uint32_t> items_;
  std::vector<Aabb> boxes_;           // by item id
  std::vector<Triangle3> triangles_;  // by item id (mesh trees only)
  Aabb root_;
  float scene_abs_ = 0;  // max |coordinate| of the root cell
  uint32_t depth_ = 0;
  size_t item_count_ = 0, skipped_ = 0;
};

}  // namespace tessera
