// 2D quadtree (MX-CIF: items in the deepest cell containing them) — seed 000 "Optimization
// structures" → "Quadtree / Octree". See quadtree.h.
#include "tessera/spatial/quadtree.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace tessera {

namespace {

constexpr size_t kMaxItems = size_t(1) << 28;  // as kMaxSpatialItems (octree.h)
// A traversal pops one entry and pushes at most four.
constexpr size_t kStackSize = 3 * kQuadtreeMaxDepth + 8;

float centre(float lo, float hi) {
  return std::clamp(0.5f * lo + 0.5f * hi, lo, hi);
}

bool splittable(const Box2& cell) {
  for (int a = 0; a < 2; ++a) {
    const float m = centre(cell.min[a], cell.max[a]);
    if (!(cell.min[a] < m && m < cell.max[a])) return false;
  }
  return true;
}

bool storable(const Box2& b) {
  return isFinite(b.min) && isFinite(b.max) && !b.isEmpty();
}

}  // namespace

Box2 Quadtree::childCell(const Box2& cell, uint32_t quadrant) {
  Box2 c;
  for (int a = 0; a < 2; ++a) {
    const float mid = centre(cell.min[a], cell.max[a]);
    const bool upper = (quadrant >> a) & 1;
    c.min[a] = upper ? mid : cell.min[a];
    c.max[a] = upper ? cell.max[a] : mid;
  }
  return c;
}

Expected<Quadtree> Quadtree::build(std::span<const Vec2f> points, const QuadtreeOptions& options) {
  if (points.size() > kMaxItems)
    return Status::errorf("quadtree: {} points, at most {} are supported", points.size(),
                          kMaxItems);
  std::vector<Box2> boxes(points.size());
  for (size_t i = 0; i < points.size(); ++i) boxes[i] = Box2::fromPoint(points[i]);
  return build(boxes, options);
}

Expected<Quadtree> Quadtree::build(std::span<const Box2> boxes, const QuadtreeOptions& o) {
  if (o.max_items == 0) return Status::errorf("quadtree: max_items must be ≥ 1, got 0");
  if (o.max_depth > kQuadtreeMaxDepth)
    return Status::errorf("quadtree: max_depth {} is above the limit {}", o.max_depth,
                          kQuadtreeMaxDepth);
  if (boxes.size() > kMaxItems)
    return Status::errorf("quadtree: {} boxes, at most {} are supported", boxes.size(), kMaxItems);

  Quadtree tree;
  tree.boxes_.assign(boxes.begin(), boxes.end());
  Box2 bounds;
  for (size_t i = 0; i < boxes.size(); ++i)
    if (storable(boxes[i])) {
      tree.items_.push_back(uint32_t(i));
      bounds.extend(boxes[i]);
    }
  tree.skipped_ = boxes.size() - tree.items_.size();
  if (tree.items_.empty()) return tree;

  // The root square at the lower corner, rounded up until it holds every box.
  const Vec2f e = bounds.extent();
  const float side = std::max(e.x, e.y);
  tree.root_.min = bounds.min;
  for (int a = 0; a < 2; ++a) {
    float hi = std::min(bounds.min[a] + side, std::numeric_limits<float>::max());
    while (hi < bounds.max[a]) hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
    tree.root_.max[a] = hi;
  }

  struct Task {
    uint32_t node, depth;
    Box2 cell;
  };
  std::vector<Task> stack{{0, 0, tree.root_}};
  tree.nodes_.push_back({0, 0, 0, uint32_t(tree.items_.size())});
  std::vector<uint8_t> group;
  std::vector<uint32_t> sorted;
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    const uint32_t first = tree.nodes_[task.node].first, total = tree.nodes_[task.node].total;
    tree.depth_ = std::max(tree.depth_, task.depth);
    tree.nodes_[task.node].own = total;  // unless split below
    if (total <= o.max_items || task.depth >= o.max_depth || !splittable(task.cell)) continue;
    // Group 4: stays (fits in no child); else the first child whose closed cell contains it.
    std::array<Box2, 4> cells;
    for (uint32_t q = 0; q < 4; ++q) cells[q] = childCell(task.cell, q);
    std::array<uint32_t, 5> count{};
    group.resize(total);
    for (uint32_t k = 0; k < total; ++k) {
      const Box2& b = tree.boxes_[tree.items_[first + k]];
      uint8_t g = 4;
      for (uint8_t q = 0; q < 4 && g == 4; ++q)
        if (cells[q].contains(b)) g = q;
      group[k] = g;
      ++count[g];
    }
    if (count[4] == total) continue;
    // Stable counting sort of the range: the stayers, then the children's items in order.
    std::array<uint32_t, 5> at{};
    at[4] = 0;
    uint32_t offset = count[4];
    for (uint32_t q = 0; q < 4; ++q) {
      at[q] = offset;
      offset += count[q];
    }
    sorted.resize(total);
    for (uint32_t k = 0; k < total; ++k) sorted[at[group[k]]++] = tree.items_[first + k];
    std::copy(sorted.begin(), sorted.end(), tree.items_.begin() + first);

    const uint32_t child = uint32_t(tree.nodes_.size());
    tree.nodes_[task.node].own = count[4];
    tree.nodes_[task.node].child = child;
    offset = first + count[4];
    for (uint32_t q = 0; q < 4; ++q) {
      tree.nodes_.push_back({0, offset, 0, count[q]});
      offset += count[q];
    }
    for (uint32_t q = 4; q-- > 0;) stack.push_back({child + q, task.depth + 1, cells[q]});
  }
  return tree;
}

void Quadtree::inRange(const Box2& range, std::vector<uint32_t>& out) const {
  out.clear();
  if (nodes_.empty() || !range.overlaps(root_)) return;
  struct Entry {
    uint32_t node;
    Box2 cell;
  };
  std::array<Entry, kStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, root_};
  while (top > 0) {
    const Entry e = stack[--top];
    const Node& n = nodes_[e.node];
    if (range.contains(e.cell)) {  // every item of the subtree lies inside the range
      out.insert(out.end(), items_.begin() + n.first, items_.begin() + n.first + n.total);
      continue;
    }
    for (uint32_t k = n.first; k < n.first + n.own; ++k)
      if (boxes_[items_[k]].overlaps(range)) out.push_back(items_[k]);
    if (n.isLeaf()) continue;
    for (uint32_t q = 0; q < 4; ++q) {
      const Box2 c = childCell(e.cell, q);
      if (nodes_[n.child + q].total > 0 && c.overlaps(range)) stack[top++] = {n.child + q, c};
    }
  }
  std::sort(out.begin(), out.end());
}

std::vector<uint32_t> Quadtree::inRange(const Box2& range) const {
  std::vector<uint32_t> out;
  inRange(range, out);
  return out;
}

std::optional<QuadtreeNearest> Quadtree::nearest(const Vec2f& query) const {
  if (nodes_.empty() || !isFinite(query)) return std::nullopt;
  struct Entry {
    uint32_t node;
    float bound;
    Box2 cell;
  };
  std::array<Entry, kStackSize> stack;
  size_t top = 0;
  stack[top++] = {0, distanceSquared(root_, query), root_};
  std::optional<QuadtreeNearest> best;
  const auto beats = [&](float d, uint32_t id) {
    return !best || d < best->distance_squared || (d == best->distance_squared && id < best->index);
  };
  while (top > 0) {
    const Entry e = stack[--top];
    if (best && e.bound > best->distance_squared) continue;
    const Node& n = nodes_[e.node];
    for (uint32_t k = n.first; k < n.first + n.own; ++k) {
      const uint32_t id = items_[k];
      const float d = distanceSquared(boxes_[id], query);
      if (beats(d, id)) best = QuadtreeNearest{id, d};
    }
    if (n.isLeaf()) continue;
    // The non-empty children, nearest first (ties by quadrant): pushed farthest first.
    Entry next[4];
    int count = 0;
    for (uint32_t q = 0; q < 4; ++q) {
      if (nodes_[n.child + q].total == 0) continue;
      const Box2 c = childCell(e.cell, q);
      const float d = distanceSquared(c, query);
      if (best && d > best->distance_squared) continue;
      int k = count++;
      for (; k > 0 && next[k - 1].bound > d; --k) next[k] = next[k - 1];
      next[k] = {n.child + q, d, c};
    }
    for (int k = count - 1; k >= 0; --k) stack[top++] = next[k];
  }
  return best;
}

}  // namespace tessera
