// 2D quadtree over points and over boxes — seed 000 "Optimization structures" → "Quadtree /
// Octree" ("we iteratively subdivide the space into equal sized cells until each cell contains
// at most n objects or a maximal refinement level is reached … in 2D we divide one cell into 4").
//
// Structure. The root cell is the square of side max(extent) at the items' lower corner; a cell
// splits at its centre into four children (bit 0 = upper x half, bit 1 = upper y half), stored
// contiguously at `child` in one flat node array. Unlike the octree (octree.h), an item is not
// duplicated: it stays in the deepest cell whose closed box contains it (the MX-CIF quadtree of
// Kedem). Points always reach a leaf (a point on a dividing line goes to the lower-numbered
// child); a box straddling a dividing line stays in the cell it straddles. So memory is O(n)
// for any input and range queries need no deduplication, at the price of testing the
// straddlers of every cell on the way down. Item ids are ordered so that a node's subtree owns
// the contiguous range items()[first, first + total), its own items first: a cell wholly
// inside a query range reports its subtree without a test.
//
// Invariants. Every item of a node lies inside the node's closed cell. A cell is split when it
// holds more than max_items items, is above max_depth (≤ kQuadtreeMaxDepth), has a centre
// strictly inside it, and at least one item fits in a child; so coincident points stop at
// max_depth (or at once when all items coincide: the root cell has no interior).
//
// Skip rule: points and boxes with a non-finite coordinate, and empty boxes, are not stored and
// never returned.
//
// Costs. Build O(n · depth). Range query O(cells visited + k) plus sorting the k answers.
// Nearest item: depth first, nearer children first, a cell skipped when its squared distance
// exceeds the best so far — distances are compared exactly as computed (ties: smaller index),
// and a cell's distance never exceeds that of an item inside it (monotone rounding, as in
// kdtree.h), so the answer equals a brute-force scan with distanceSquared().
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"

namespace tessera {

// An axis-aligned rectangle; empty (min = +∞, max = −∞) by default, like Aabb.
struct Box2 {
  Vec2f min{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
  Vec2f max{-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};

  static Box2 fromPoint(const Vec2f& p) { return {p, p}; }
  bool isEmpty() const { return min.x > max.x || min.y > max.y; }
  void extend(const Vec2f& p) {
    min = tessera::min(min, p);
    max = tessera::max(max, p);
  }
  void extend(const Box2& b) {
    min = tessera::min(min, b.min);
    max = tessera::max(max, b.max);
  }
  Vec2f extent() const { return max - min; }
  bool contains(const Vec2f& p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
  bool contains(const Box2& b) const {
    return b.min.x >= min.x && b.max.x <= max.x && b.min.y >= min.y && b.max.y <= max.y;
  }
  bool overlaps(const Box2& b) const {
    return min.x <= b.max.x && b.min.x <= max.x && min.y <= b.max.y && b.min.y <= max.y;
  }
  bool operator==(const Box2&) const = default;
};

// Squared distance from p to the closest point of the box (0 inside; for a point box, the
// squared distance to the point, summed x then y as lengthSquared does).
inline float distanceSquared(const Box2& b, const Vec2f& p) {
  const float dx = p.x < b.min.x ? b.min.x - p.x : (p.x > b.max.x ? p.x - b.max.x : 0.0f);
  const float dy = p.y < b.min.y ? b.min.y - p.y : (p.y > b.max.y ? p.y - b.max.y : 0.0f);
  return dx * dx + dy * dy;
}

inline constexpr uint32_t kQuadtreeMaxDepth = 24;

struct QuadtreeOptions {
  uint32_t max_items = 8;   // a cell with more items is split (the seed's n), ≥ 1
  uint32_t max_depth = 16;  // the seed's maximal refinement level, ≤ kQuadtreeMaxDepth
};

// The nearest item: its index and squared distance distanceSquared(box, query).
struct QuadtreeNearest {
  uint32_t index = 0;
  float distance_squared = 0;
  bool operator==(const QuadtreeNearest&) const = default;
};

class Quadtree {
 public:
  struct Node {
    uint32_t child = 0;  // children at child … child + 3; 0 for a leaf
    uint32_t first = 0;  // the subtree's items: items()[first, first + total)
    uint32_t own = 0;    // … of which the first `own` are this node's
    uint32_t total = 0;
    bool isLeaf() const { return child == 0; }
  };

  // Errors: options out of range, more than 2^28 items.
  static Expected<Quadtree> build(std::span<const Vec2f> points,
                                  const QuadtreeOptions& options = {});
  static Expected<Quadtree> build(std::span<const Box2> boxes, const QuadtreeOptions& options = {});

  // Items whose box overlaps the closed `range` (points: lie in it), ascending. `out` is
  // overwritten.
  void inRange(const Box2& range, std::vector<uint32_t>& out) const;
  std::vector<uint32_t> inRange(const Box2& range) const;
  // The item nearest to `query` by distanceSquared(box, query), the smaller index on ties; none
  // for an empty tree or a non-finite query.
  std::optional<QuadtreeNearest> nearest(const Vec2f& query) const;

  // The child `quadrant` (0 … 3) of a cell, split at its centre.
  static Box2 childCell(const Box2& cell, uint32_t quadrant);

  const Box2& bounds() const { return root_; }  // the root cell
  std::span<const Node> nodes() const { return nodes_; }
  std::span<const uint32_t> items() const { return items_; }
  std::span<const Box2> itemBoxes() const { return boxes_; }  // by item id
  uint32_t depth() const { return depth_; }
  size_t skippedCount() const { return skipped_; }

 private:
  std::vector<Node> nodes_;
  std::vector<uint32_t> items_;
  std::vector<Box2> boxes_;
  Box2 root_;
  uint32_t depth_ = 0;
  size_t skipped_ = 0;
};

}  // namespace tessera
